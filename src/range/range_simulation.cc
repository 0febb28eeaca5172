#include "rtcal/range/range_simulation.h"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/site_frame.h"

#include "range/sample_steps.h"
#include "range/station_model.h"

namespace rtcal::range {
namespace {

// Sample times of a station: offset + k / rate inside [0, duration].
std::vector<double> SampleTimes(double rate_hz, double offset_s, double duration_s) {
  // A scenario built in memory has not been through the reader's bound (the int k would overflow).
  if (!(SampleSteps(rate_hz, offset_s, duration_s) <= kMaxSimulatedSamples)) {
    throw InvalidArgumentError("sample rate × (duration − time offset)",
                               fmt::format("at most {:.0f} samples", kMaxSimulatedSamples),
                               fmt::format("{} Hz × ({} s − {} s)", rate_hz, duration_s, offset_s));
  }
  std::vector<double> times;
  for (int k = 0;; ++k) {
    const double t = offset_s + k / rate_hz;
    if (t > duration_s + 1e-9) break;
    if (t >= -1e-9) times.push_back(t);
  }
  return times;
}

bool InsideSensor(const camera::DigitalSensor& sensor, const Eigen::Vector2d& point_in_image) {
  const Eigen::Vector2d px = sensor.PixelFromImage(point_in_image);
  return px.x() >= 0.0 && px.y() >= 0.0 && px.x() <= sensor.width_px() - 1.0 &&
         px.y() <= sensor.height_px() - 1.0;
}

SurveyedPosition Surveyed(const geo::SiteFrame& site, const Eigen::Vector3d& point_in_site,
                          const std::string& system) {
  if (system == "utm") {
    double height = 0.0;
    const geo::UtmUps grid = site.UtmUpsFromPointInSite(point_in_site, -1, &height);
    return SurveyedPosition::UtmUps(grid, height);
  }
  if (system == "ecef") return SurveyedPosition::Ecef(site.EcefFromPointInSite(point_in_site));
  return SurveyedPosition::Geodetic(site.GeodeticFromPointInSite(point_in_site));
}

TheodoliteStation SimulateTheodolite(const RangeScenario& scenario, const SimulatedStation& s,
                                     const geo::SiteFrame& site, SeededRandom& random) {
  TheodoliteStation t;
  t.id = s.id;
  const Eigen::Vector3d surveyed = s.position_in_site + s.position_sigma_m * random.Gaussian3();
  t.position = Surveyed(site, surveyed, s.position_system);
  t.position_sigma_m = s.position_sigma_m;
  t.sigma_azimuth_rad = s.sigma_rad;
  t.sigma_elevation_rad = s.sigma_rad;
  t.azimuth_zero_sigma_rad = s.azimuth_zero_sigma_rad;
  t.level_sigma_rad = s.level_sigma_rad;
  const double azimuth_zero = s.azimuth_zero_sigma_rad * random.Gaussian();
  // Draws in named steps: the order of a call's arguments is unspecified in C++ (GCC and clang
  // differ), and the bundled range must be the same whichever compiled it. The y draw comes first,
  // as GCC's order made the committed files.
  const double tilt_y = s.level_sigma_rad * random.Gaussian();
  const double tilt_x = s.level_sigma_rad * random.Gaussian();
  const Eigen::Vector3d tilt(tilt_x, tilt_y, 0.0);
  // The instrument reads directions in its tilted frame: d_instrument = exp([tilt]×)ᵀ · d.
  const Eigen::Matrix3d instrument_from_local =
      tilt.norm() > 0.0 ? Eigen::AngleAxisd(tilt.norm(), tilt.normalized()).inverse().matrix()
                        : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d local_from_site = LocalFromSite(site, s.position_in_site);
  for (const double time : SampleTimes(s.rate_hz, s.time_offset_s, scenario.duration_s)) {
    const Eigen::Vector3d d = instrument_from_local * local_from_site *
                              (TruePosition(scenario, time) - s.position_in_site);
    const Eigen::Vector2d azel = AzimuthElevationOf(d) + s.sigma_rad * random.Gaussian2();
    t.samples.push_back({time, WrappedAngle(azel.x() + azimuth_zero), azel.y()});
  }
  return t;
}

CameraStationInput SimulateCamera(const RangeScenario& scenario, const SimulatedStation& s,
                                  SeededRandom& random) {
  if (!s.calibration.sensor) {
    throw InvalidArgumentError(fmt::format("station '{}' camera", s.id), "a digital camera",
                               s.calibration.source);
  }
  const camera::DigitalSensor& sensor = *s.calibration.sensor;
  const camera::CollinearityModel& model = s.calibration.model;
  CameraStationInput input;
  CameraStation& c = input.station;
  c.id = s.id;
  c.camera = model;
  c.image_sigma_m = s.image_sigma_px * sensor.mean_pitch_m();
  const Eigen::Matrix3d cam_from_site =
      CamFromWorldLookingAt(s.position_in_site, TruePosition(scenario, 0.5 * scenario.duration_s));
  auto image_of = [&](const Eigen::Vector3d& point_in_site) -> std::optional<Eigen::Vector2d> {
    const std::optional<Eigen::Vector2d> xy =
        model.ImageFromCam(cam_from_site * (point_in_site - s.position_in_site));
    if (!xy || !InsideSensor(sensor, *xy)) return std::nullopt;
    return *xy;
  };
  // Control points spread over the frame at the stated distances.
  for (int k = 0; input.control.size() < static_cast<std::size_t>(s.control_points); ++k) {
    if (k > 100 * s.control_points) {
      throw InvalidArgumentError(fmt::format("station '{}' control points", s.id),
                                 "points that can be placed inside the frame", "none found");
    }
    const Eigen::Vector2d half(0.45 * sensor.width_m(), 0.45 * sensor.height_m());
    const double v = 2.0 * random.Uniform() - 1.0;  // y before x: see the tilt above
    const double u = 2.0 * random.Uniform() - 1.0;
    const Eigen::Vector3d ray(u * half.x() / model.c_m(), v * half.y() / model.c_m(), 1.0);
    const double distance =
        s.control_min_distance_m +
        random.Uniform() * (s.control_max_distance_m - s.control_min_distance_m);
    const Eigen::Vector3d point =
        s.position_in_site + distance * (cam_from_site.transpose() * ray.normalized());
    const std::optional<Eigen::Vector2d> xy = image_of(point);
    if (!xy) continue;
    orient::ResectionPoint p;
    p.id = fmt::format("{}-{}", s.id, input.control.size() + 1);
    p.point_in_world = point;
    p.image.point_in_image_m = *xy + c.image_sigma_m * random.Gaussian2();
    p.image.sigma_m = c.image_sigma_m;
    input.control.push_back(p);
  }
  for (const double time : SampleTimes(s.rate_hz, s.time_offset_s, scenario.duration_s)) {
    if (const std::optional<Eigen::Vector2d> xy = image_of(TruePosition(scenario, time))) {
      c.samples.push_back({time, *xy + c.image_sigma_m * random.Gaussian2()});
    }
  }
  if (c.samples.empty()) {
    throw InvalidArgumentError(fmt::format("station '{}' view", s.id), "the target in the frame",
                               "never in it");
  }
  return input;
}

InstrumentTrack SimulateInstrument(const RangeScenario& scenario, const SimulatedInstrument& r,
                                   const geo::SiteFrame& site, SeededRandom& random) {
  InstrumentTrack track;
  track.id = r.id;
  track.measurement = InstrumentMeasurement::kAzimuthElevationRange;
  track.site = Surveyed(site, r.position_in_site, "geodetic");
  track.sigma = r.sigma;
  const Eigen::Matrix3d local_from_site = LocalFromSite(site, r.position_in_site);
  for (const double time : SampleTimes(r.rate_hz, r.time_offset_s, scenario.duration_s)) {
    const Eigen::Vector3d d = local_from_site * (TruePosition(scenario, time) - r.position_in_site);
    Eigen::Vector3d value;
    value << AzimuthElevationOf(d), d.norm();
    value += r.bias + r.sigma.cwiseProduct(random.Gaussian3());
    value.x() = WrappedAngle(value.x());
    track.samples.push_back({time, value});
  }
  return track;
}

}  // namespace

Eigen::Vector3d TruePosition(const RangeScenario& scenario, double time_s) {
  return scenario.start_in_site + scenario.start_velocity * time_s +
         Eigen::Vector3d(0.0, 0.0, -0.5 * scenario.gravity_m_s2 * time_s * time_s);
}

SimulatedRange SimulateRange(const RangeScenario& scenario, std::uint64_t seed) {
  SeededRandom random(seed);
  const geo::SiteFrame site(scenario.site_origin);
  SimulatedRange simulated;
  RangeJob& job = simulated.job;
  job.source = scenario.source;
  job.site_origin = scenario.site_origin;
  for (const SimulatedStation& s : scenario.stations) {
    if (s.camera) {
      job.cameras.push_back(SimulateCamera(scenario, s, random));
    } else {
      job.theodolites.push_back(SimulateTheodolite(scenario, s, site, random));
    }
  }
  if (scenario.instrument) {
    job.instruments.push_back(SimulateInstrument(scenario, *scenario.instrument, site, random));
  }
  job.track = scenario.track;
  job.smoothing = scenario.smoothing;
  for (const double time : SampleTimes(scenario.truth_rate_hz, 0.0, scenario.duration_s)) {
    job.truth.push_back(
        {time, TruePosition(scenario, time),
         scenario.start_velocity + Eigen::Vector3d(0.0, 0.0, -scenario.gravity_m_s2 * time)});
  }
  return simulated;
}

}  // namespace rtcal::range
