// The scenario file of the simulated range and the files a simulation writes.

#include <filesystem>

#include <fmt/format.h>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/range/range_simulation.h"

#include "range/range_fields.h"
#include "range/sample_steps.h"

namespace rtcal::range {
namespace {

namespace fs = std::filesystem;
using io::Field;

// Refuses a rate that would sample more than kMaxSimulatedSamples times: SampleTimes steps from
// the time offset to the end of the target's duration.
void CheckSampleCount(const Field& rate, double rate_hz, double offset_s, double duration_s) {
  const double samples = SampleSteps(rate_hz, offset_s, duration_s);
  if (!(samples <= kMaxSimulatedSamples)) {
    rate.Fail(
        fmt::format("gives {:.4g} samples over the target's {} s (from a time offset of {} "
                    "s); at most {:.0f}",
                    samples, duration_s, offset_s, kMaxSimulatedSamples));
  }
}

SimulatedStation ReadStation(const Field& f, const fs::path& file, double duration_s) {
  SimulatedStation s;
  s.id = f["id"].String();
  s.camera = f["kind"].Choice({"theodolite", "camera"}) == "camera";
  s.position_in_site = f["position_m"].Vector3();
  s.rate_hz = f["rate_hz"].Positive();
  s.time_offset_s = f.NumberOr("time_offset_s", 0.0);
  CheckSampleCount(f["rate_hz"], s.rate_hz, s.time_offset_s, duration_s);
  if (s.camera) {
    f.OnlyKeys({"id", "kind", "position_m", "rate_hz", "time_offset_s", "camera", "image_sigma_px",
                "control_points", "control_distance_m", "exposure_log"});
    s.camera_file = f["camera"].String();
    s.calibration = camera::LoadCameraCalibration((file.parent_path() / s.camera_file).string());
    s.image_sigma_px = f["image_sigma_px"].Positive();
    s.control_points = f["control_points"].Int();
    if (s.control_points < 4) f["control_points"].Fail("must be >= 4 (a resection needs 4)");
    if (s.control_points > kMaxSimulatedControlPoints) {
      f["control_points"].Fail(fmt::format("must be at most {}", kMaxSimulatedControlPoints));
    }
    const Field range = f["control_distance_m"];
    if (!range.IsSequence() || range.size() != 2) range.Fail("must be [min, max] in m");
    s.control_min_distance_m = range[0].Positive();
    s.control_max_distance_m = range[1].Positive();
    if (s.control_max_distance_m < s.control_min_distance_m) range.Fail("must be [min, max]");
    s.exposure_log = f.BoolOr("exposure_log", false);
  } else {
    f.OnlyKeys({"id", "kind", "position_m", "position_system", "rate_hz", "time_offset_s",
                "sigma_arcsec", "azimuth_zero_sigma_arcsec", "level_sigma_arcsec",
                "position_sigma_m"});
    if (f.Has("position_system")) {
      s.position_system = f["position_system"].Choice({"geodetic", "utm", "ecef"});
    }
    s.sigma_rad = f["sigma_arcsec"].Positive() * kArcSecond;
    s.azimuth_zero_sigma_rad = f.NumberOr("azimuth_zero_sigma_arcsec", 0.0) * kArcSecond;
    s.level_sigma_rad = f.NumberOr("level_sigma_arcsec", 0.0) * kArcSecond;
    s.position_sigma_m = f.NumberOr("position_sigma_m", 0.0);
  }
  return s;
}

// A cell of a simulated CSV, with enough digits for the simulated precision.
io::TableCell Digits(double value) { return io::TableCell::Digits(value, 12); }

// An azimuth in degrees from 0 to 360, as the observation files give it.
double AzimuthDegrees(double rad) { return rad < 0.0 ? rad / kDegree + 360.0 : rad / kDegree; }

std::string PositionYaml(const SurveyedPosition& p) {
  switch (p.system) {
    case SurveyedPosition::System::kUtmUps:
      return fmt::format(
          "{{utm_zone: {}, hemisphere: {}, easting_m: {:.4f}, northing_m: {:.4f}, height_m: "
          "{:.4f}}}",
          p.grid.zone, p.grid.northern_hemisphere ? "north" : "south", p.grid.easting_m,
          p.grid.northing_m, p.grid_height_m);
    case SurveyedPosition::System::kEcef:
      return fmt::format("{{ecef_m: [{:.4f}, {:.4f}, {:.4f}]}}", p.point_in_ecef.x(),
                         p.point_in_ecef.y(), p.point_in_ecef.z());
    case SurveyedPosition::System::kGeodetic:
      break;
  }
  return fmt::format("{{latitude_deg: {:.10f}, longitude_deg: {:.10f}, height_m: {:.4f}}}",
                     p.geodetic.latitude_rad / kDegree, p.geodetic.longitude_rad / kDegree,
                     p.geodetic.height_m);
}

// Writes an exposure log of `station`'s images (replacing any earlier one) through
// capture::ExposureLog, so that the range file reads its time tags the way a field log gives
// them: one record per image, mid-exposure instant on the log's clock.
fs::path WriteExposureLog(const CameraStation& station, std::int64_t origin_ns,
                          const fs::path& directory) {
  const fs::path path = directory / (station.id + "-exposures.tsv");
  const fs::path temporary = directory / (station.id + "-exposures.tsv.tmp");
  fs::remove(temporary);
  {
    capture::ExposureLog log = capture::ExposureLog::Open(temporary.string());
    for (std::size_t k = 0; k < station.samples.size(); ++k) {
      capture::ExposureRecord record;
      record.counter = log.next_counter();
      record.image_id = fmt::format("{}-{:05d}", station.id, k + 1);
      const std::int64_t mid =
          origin_ns + static_cast<std::int64_t>(std::llround(station.samples[k].time_s * 1e9));
      record.event.camera = station.id;
      record.event.device_id = "SIMUL";
      record.event.channel = 1;
      record.event.submit_ns = mid;
      record.event.complete_ns = mid;
      record.event.realtime_ns = mid;
      record.event.release_ns = mid;
      record.event.readback = capture::ReadBack::kOk;
      record.event.readback_mask = 1;
      record.instant = {mid, mid, mid, true};
      log.Append(record);
    }
  }
  fs::rename(temporary, path);
  return path;
}

}  // namespace

RangeScenario ReadRangeScenario(const fs::path& path) {
  const Field root = Field::LoadFile(path, "range scenario");
  root.OnlyKeys({"rtcal_range_scenario", "units", "seed", "site", "target", "truth_rate_hz",
                 "stations", "instrument", "track", "smoothing"});
  CheckVersionAndUnits(root, "rtcal_range_scenario");
  RangeScenario scenario;
  scenario.source = path.string();
  if (root.Has("seed")) scenario.seed = root["seed"].UInt64("a whole number");
  scenario.site_origin = ReadSite(root["site"]);
  const Field target = root["target"];
  target.OnlyKeys({"start_m", "velocity_m_s", "duration_s", "gravity_m_s2"});
  scenario.start_in_site = target["start_m"].Vector3();
  scenario.start_velocity = target["velocity_m_s"].Vector3();
  scenario.duration_s = target["duration_s"].Positive();
  if (scenario.duration_s > kMaxSimulatedDurationS) {
    target["duration_s"].Fail(fmt::format("must be at most {} s", kMaxSimulatedDurationS));
  }
  scenario.gravity_m_s2 = target.NumberOr("gravity_m_s2", scenario.gravity_m_s2);
  scenario.truth_rate_hz = root.PositiveOr("truth_rate_hz", 100.0);
  CheckSampleCount(root.Has("truth_rate_hz") ? root["truth_rate_hz"] : target["duration_s"],
                   scenario.truth_rate_hz, 0.0, scenario.duration_s);
  const Field stations = root["stations"];
  if (!stations.IsSequence() || stations.size() < 2) stations.Fail("must list >= 2 stations");
  for (std::size_t k = 0; k < stations.size(); ++k) {
    scenario.stations.push_back(ReadStation(stations[k], path, scenario.duration_s));
  }
  if (root.Has("instrument")) {
    const Field f = root["instrument"];
    f.OnlyKeys({"id", "position_m", "rate_hz", "time_offset_s", "sigma", "bias"});
    SimulatedInstrument r;
    r.id = f["id"].String();
    r.position_in_site = f["position_m"].Vector3();
    r.rate_hz = f["rate_hz"].Positive();
    r.time_offset_s = f.NumberOr("time_offset_s", 0.0);
    CheckSampleCount(f["rate_hz"], r.rate_hz, r.time_offset_s, scenario.duration_s);
    const Field sigma = f["sigma"];
    sigma.OnlyKeys({"azimuth_arcsec", "elevation_arcsec", "range_m"});
    r.sigma << sigma["azimuth_arcsec"].Positive() * kArcSecond,
        sigma["elevation_arcsec"].Positive() * kArcSecond, sigma["range_m"].Positive();
    const Field bias = f["bias"];
    bias.OnlyKeys({"azimuth_arcsec", "elevation_arcsec", "range_m"});
    r.bias << bias["azimuth_arcsec"].Number() * kArcSecond,
        bias["elevation_arcsec"].Number() * kArcSecond, bias["range_m"].Number();
    scenario.instrument = r;
  }
  if (root.Has("track")) {
    const Field t = root["track"];
    t.OnlyKeys({"epoch_station", "skip_underdetermined_epochs"});
    scenario.track.epoch_station = t.StringOr("epoch_station", scenario.track.epoch_station);
    scenario.track.skip_underdetermined_epochs =
        t.BoolOr("skip_underdetermined_epochs", scenario.track.skip_underdetermined_epochs);
  }
  if (root.Has("smoothing")) {
    const Field s = root["smoothing"];
    s.OnlyKeys({"model", "process_noise"});
    scenario.smoothing.model =
        s["model"].Choice({"constant-velocity", "constant-acceleration"}) == "constant-velocity"
            ? MotionModel::kConstantVelocity
            : MotionModel::kConstantAcceleration;
    scenario.smoothing.process_noise =
        s.PositiveOr("process_noise", scenario.smoothing.process_noise);
  }
  return scenario;
}

std::vector<fs::path> WriteSimulatedRange(const RangeScenario& scenario,
                                          const SimulatedRange& simulated,
                                          const fs::path& directory) {
  fs::create_directories(directory);
  std::vector<fs::path> written;
  auto write = [&](const std::string& name, const std::string& content) {
    WriteFileAtomically(directory / name, content);
    written.push_back(directory / name);
  };
  const RangeJob& job = simulated.job;
  const fs::path scenario_dir = fs::absolute(fs::path(scenario.source)).parent_path();
  std::string yaml = fmt::format(
      "# The simulated range, written by `rtcal_ba range-sim {}` (seed {}): do not edit, "
      "regenerate.\n# Schema: docs/range.md. Site frame: east-north-up at `site`, metres, "
      "right-handed.\nrtcal_range: 1\nunits: {{length: m, angle: deg, time: s}}\nframe: "
      "east-north-up\nsite: {}\nstations:\n",
      scenario.source, scenario.seed, PositionYaml(SurveyedPosition::Geodetic(job.site_origin)));
  std::size_t theodolite = 0, camera = 0;
  for (const SimulatedStation& s : scenario.stations) {
    if (!s.camera) {
      const TheodoliteStation& t = job.theodolites[theodolite++];
      yaml += fmt::format(
          "  - id: {}\n    kind: theodolite\n    position: {}\n    position_sigma_m: {}\n"
          "    sigma_azimuth_arcsec: {}\n    sigma_elevation_arcsec: {}\n"
          "    azimuth_zero_sigma_arcsec: {}\n    level_sigma_arcsec: {}\n"
          "    observations: {}.csv\n",
          t.id, PositionYaml(t.position), t.position_sigma_m, t.sigma_azimuth_rad / kArcSecond,
          t.sigma_elevation_rad / kArcSecond, t.azimuth_zero_sigma_rad / kArcSecond,
          t.level_sigma_rad / kArcSecond, t.id);
      io::TableWriter csv({"time_s", "azimuth_deg", "elevation_deg"});
      for (const DirectionSample& d : t.samples) {
        csv.Row({Digits(d.time_s), Digits(AzimuthDegrees(d.azimuth_rad)),
                 Digits(d.elevation_rad / kDegree)});
      }
      write(t.id + ".csv", csv.text());
      continue;
    }
    const CameraStationInput& c = job.cameras[camera++];
    const camera::DigitalSensor& sensor = *s.calibration.sensor;
    const fs::path camera_file = fs::relative(fs::weakly_canonical(scenario_dir / s.camera_file),
                                              fs::weakly_canonical(fs::absolute(directory)));
    yaml += fmt::format(
        "  - id: {}\n    kind: camera\n    camera: {}\n    image_sigma_px: {}\n"
        "    control: {}-control.csv\n    observations: {}.csv\n",
        c.station.id, camera_file.generic_string(), s.image_sigma_px, c.station.id, c.station.id);
    io::TableWriter control({"id", "east_m", "north_m", "up_m", "u_px", "v_px"});
    for (const orient::ResectionPoint& p : c.control) {
      const Eigen::Vector2d px = sensor.PixelFromImage(p.image.point_in_image_m);
      control.Row({p.id, Digits(p.point_in_world.x()), Digits(p.point_in_world.y()),
                   Digits(p.point_in_world.z()), Digits(px.x()), Digits(px.y())});
    }
    write(c.station.id + "-control.csv", control.text());
    io::TableWriter csv({s.exposure_log ? "image_id" : "time_s", "u_px", "v_px"});
    for (std::size_t k = 0; k < c.station.samples.size(); ++k) {
      const ImageSample& sample = c.station.samples[k];
      const Eigen::Vector2d px = sensor.PixelFromImage(sample.point_in_image_m);
      csv.Row({s.exposure_log ? io::TableCell(fmt::format("{}-{:05d}", c.station.id, k + 1))
                              : Digits(sample.time_s),
               Digits(px.x()), Digits(px.y())});
    }
    write(c.station.id + ".csv", csv.text());
    if (s.exposure_log) {
      written.push_back(WriteExposureLog(c.station, simulated.exposure_clock_origin_ns, directory));
      yaml += fmt::format("    exposure_log: {}-exposures.tsv\n    exposure_log_origin_ns: {}\n",
                          c.station.id, simulated.exposure_clock_origin_ns);
    }
  }
  if (!job.instruments.empty()) {
    const InstrumentTrack& r = job.instruments.front();
    yaml += fmt::format(
        "instruments:\n  - id: {}\n    measurement: azimuth-elevation-range\n    site: {}\n"
        "    sigma_azimuth_arcsec: {}\n    sigma_elevation_arcsec: {}\n    sigma_range_m: {}\n"
        "    observations: {}.csv\n",
        r.id, PositionYaml(r.site), r.sigma.x() / kArcSecond, r.sigma.y() / kArcSecond, r.sigma.z(),
        r.id);
    io::TableWriter csv({"time_s", "azimuth_deg", "elevation_deg", "range_m"});
    for (const InstrumentSample& s : r.samples) {
      csv.Row({Digits(s.time_s), Digits(AzimuthDegrees(s.value.x())), Digits(s.value.y() / kDegree),
               Digits(s.value.z())});
    }
    write(r.id + ".csv", csv.text());
  }
  yaml += fmt::format(
      "track: {{epoch_station: {}, skip_underdetermined_epochs: {}}}\n"
      "smoothing: {{model: {}, process_noise: {}}}\ntruth: truth.csv\n",
      job.track.epoch_station.empty() ? scenario.stations.front().id : job.track.epoch_station,
      job.track.skip_underdetermined_epochs ? "true" : "false",
      job.smoothing.model == MotionModel::kConstantVelocity ? "constant-velocity"
                                                            : "constant-acceleration",
      job.smoothing.process_noise);
  io::TableWriter truth({"time_s", "east_m", "north_m", "up_m", "ve_m_s", "vn_m_s", "vu_m_s"});
  for (const TruthSample& t : job.truth) {
    truth.Row({Digits(t.time_s), Digits(t.position_in_site.x()), Digits(t.position_in_site.y()),
               Digits(t.position_in_site.z()), Digits(t.velocity_in_site.x()),
               Digits(t.velocity_in_site.y()), Digits(t.velocity_in_site.z())});
  }
  write("truth.csv", truth.text());
  if (scenario.instrument) {
    const SimulatedInstrument& r = *scenario.instrument;
    yaml += fmt::format(
        "# The instrument's true bias (the known answer the evaluation should find): azimuth "
        "{:.3f}\", elevation {:.3f}\", range {:.4f} m.\n",
        r.bias.x() / kArcSecond, r.bias.y() / kArcSecond, r.bias.z());
  }
  write("range.yaml", yaml);
  return written;
}

}  // namespace rtcal::range
