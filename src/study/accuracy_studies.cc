#include "rtcal/study/accuracy_studies.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/surface/quadric.h"

namespace rtcal::study {
namespace {

// The reporter a study hands to each series: its progress messages carry the series' label.
TrialPlan Plan(const sim::Scenario& scenario, int trials, int threads, std::string label,
               ProjectPreparation prepare = {}) {
  return {scenario, trials, /*first_seed=*/1, std::move(prepare), threads, std::move(label)};
}

// The scenarios of the studies compare the adjustment with the truth; there are no blunders to
// find, and data snooping's occasional false removal would only blur the comparison.
sim::Scenario WithoutSnooping(sim::Scenario scenario) {
  scenario.data_snooping = false;
  scenario.blunders.fraction = 0.0;
  return scenario;
}

void AddForeground(sim::Scenario& scenario, const PaperStudyOptions& options) {
  const StereoNormalGeometry geometry{scenario.stations.distance_m, scenario.stations.base_m};
  scenario.control.foreground = HallertForeground(sim::StationCamera(scenario).calibration,
                                                  geometry, options.foreground_points);
  scenario.control.foreground_sigma_m = options.foreground_sigma_m;
}

PaperVariant MeasureVariant(const sim::Scenario& scenario, std::string name,
                            std::string paper_claim, const PaperStudyOptions& options,
                            const Reporter& reporter) {
  PaperVariant variant;
  variant.name = std::move(name);
  variant.camera = sim::StationCamera(scenario).calibration.name;
  variant.geometry = {scenario.stations.distance_m, scenario.stations.base_m};
  variant.foreground_points = static_cast<int>(scenario.control.foreground.size());
  variant.paper_claim = std::move(paper_claim);
  variant.precision = MeasurePointPrecision(
      Plan(scenario, options.trials, options.threads, variant.name), Alignment::kNone, reporter);
  variant.reading_error_alone = IntersectionPrecision(sim::SimulateProject(scenario));
  return variant;
}

// The vertex of a quadric of revolution-like shape on its axis `axis` (a unit eigenvector of M):
// the point of the surface where the normal is parallel to the axis. With M = Σ λ_k u_k u_kᵀ and
// u_3 = axis, ∇f = 2 M p + b ∥ u_3 fixes p's components across the axis (u_k·p = −u_k·b / 2λ_k),
// and f = 0 along it is λ_3 t² + (b·u_3) t + γ = 0; the root that stays finite as λ_3 → 0 is the
// vertex near the data (the other lies at the far end of an ellipsoid or hyperboloid). Ockert
// completed the squares axis by axis; this is the same point without ignoring the cross terms.
// None when the surface does not cross its axis. Not in the surface module: only this study needs
// a quadric's vertex, and only to compare it with the other fits'.
std::optional<Eigen::Vector3d> QuadricVertex(const surface::Quadric& quadric,
                                             const Eigen::Matrix3d& axes) {
  const Eigen::Matrix3d m = quadric.QuadraticForm();
  const Eigen::Vector3d b = quadric.LinearPart();
  const double j = quadric.coefficients[9];
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
  double gamma = j;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d u = axes.col(k);
    const double lambda = u.dot(m * u);
    if (lambda == 0.0) return std::nullopt;
    const double c = -u.dot(b) / (2.0 * lambda);
    across += c * u;
    gamma += lambda * c * c + c * u.dot(b);
  }
  const Eigen::Vector3d u3 = axes.col(2);
  const double lambda3 = u3.dot(m * u3);
  const double beta = u3.dot(b);
  const double discriminant = beta * beta - 4.0 * lambda3 * gamma;
  if (discriminant < 0.0) return std::nullopt;
  const double q = -0.5 * (beta + std::copysign(std::sqrt(discriminant), beta));
  if (q == 0.0) return std::nullopt;
  return across + (gamma / q) * u3;
}

// One way's axes in one trial: the unit direction towards the focus, the vertex, and the
// standard errors the fit itself reported for them, when it reports any (tilt, vertex across).
struct AxisSample {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d vertex = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector2d> reported_sigma;
};

// Axes gathered per method over the trials.
struct AxisSamples {
  std::vector<AxisSample> samples;

  void Add(AxisSample sample) {
    if (sample.direction.z() < 0.0) sample.direction = -sample.direction;
    sample.direction.normalize();
    samples.push_back(sample);
  }

  AxisSpread Spread(std::string method) const {
    AxisSpread spread;
    spread.method = std::move(method);
    spread.trials = static_cast<int>(samples.size());
    if (samples.size() < 2) return spread;
    const auto n = static_cast<double>(samples.size());
    Eigen::Vector2d mean_tilt = Eigen::Vector2d::Zero();
    Eigen::Vector3d mean_vertex = Eigen::Vector3d::Zero();
    for (const AxisSample& s : samples) {
      mean_tilt += s.direction.head<2>() / n;
      mean_vertex += s.vertex / n;
    }
    double tilt_square = 0, lateral_square = 0, axial_square = 0;
    Eigen::Vector2d reported_square = Eigen::Vector2d::Zero();
    bool reported = true;
    for (const AxisSample& s : samples) {
      tilt_square += (s.direction.head<2>() - mean_tilt).squaredNorm();
      lateral_square += (s.vertex.head<2>() - mean_vertex.head<2>()).squaredNorm();
      axial_square += std::pow(s.vertex.z() - mean_vertex.z(), 2);
      reported = reported && s.reported_sigma.has_value();
      if (s.reported_sigma) reported_square += s.reported_sigma->cwiseAbs2() / n;
    }
    spread.tilt_bias_rad = mean_tilt.norm();
    spread.tilt_spread_rad = std::sqrt(tilt_square / (n - 1.0));
    spread.vertex_bias_m = mean_vertex;
    spread.vertex_lateral_spread_m = std::sqrt(lateral_square / (n - 1.0));
    spread.vertex_axial_spread_m = std::sqrt(axial_square / (n - 1.0));
    if (reported) {
      spread.reported_tilt_sigma_rad = std::sqrt(reported_square.x());
      spread.reported_vertex_lateral_sigma_m = std::sqrt(reported_square.y());
    }
    return spread;
  }
};

AxesStudyCase MeasureAxes(const sim::Scenario& scenario, std::string surface_name,
                          const AxesStudyOptions& options, const Reporter& reporter) {
  std::vector<std::array<std::optional<AxisSample>, 3>> per_trial(
      static_cast<std::size_t>(options.trials));
  RunTrials(
      Plan(scenario, options.trials, options.threads, "axes, " + surface_name),
      [&](int trial, const pipeline::ProjectRun& run, const sim::Truth&) {
        if (!run.surface)
          throw InvalidArgumentError("the axes study's scenario has no surface analysis");
        const surface::SurfaceAnalysis& analysis = run.surface->analysis;
        std::array<std::optional<AxisSample>, 3>& axes = per_trial[static_cast<std::size_t>(trial)];
        if (analysis.quadric) {
          const Eigen::Matrix3d& eigen = analysis.quadric->classification.axes;
          if (const auto vertex = QuadricVertex(analysis.quadric->quadric, eigen)) {
            axes[0] = AxisSample{eigen.col(2), *vertex, std::nullopt};
          }
        }
        const surface::ParaboloidFit& best = analysis.best_fit;
        const auto& se = best.standard_errors;
        using P = surface::ParaboloidParameter;
        axes[1] = AxisSample{best.paraboloid.data_from_dish.col(2), best.paraboloid.vertex_m,
                             Eigen::Vector2d(std::hypot(se[P::kTiltX], se[P::kTiltY]),
                                             std::hypot(se[P::kVertexX], se[P::kVertexY]))};
        if (analysis.construction_axes) {
          const surface::Paraboloid& rim = analysis.construction_axes->design;
          axes[2] = AxisSample{rim.data_from_dish.col(2), rim.vertex_m, std::nullopt};
        }
      },
      reporter);
  std::array<AxisSamples, 3> samples;
  for (const auto& trial : per_trial) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (trial[k]) samples[k].Add(*trial[k]);
    }
  }
  return {std::move(surface_name),
          {samples[0].Spread("general quadric"), samples[1].Spread("paraboloid fit"),
           samples[2].Spread("levelled rim")}};
}

ModernResult MeasureModern(const sim::Scenario& base, const ModernConfiguration& configuration,
                           int trials, int threads, const Reporter& reporter) {
  ModernResult result;
  result.configuration = configuration;
  const sim::Scenario scenario = ConfigureModernScenario(base, configuration);
  result.precision =
      MeasurePointPrecision(Plan(scenario, trials, threads,
                                 fmt::format("{} images, {} targets, {} px", configuration.images,
                                             configuration.targets, configuration.noise_px),
                                 MakeFreeNetwork),
                            Alignment::kSimilarity, reporter);
  result.relative_precision = result.precision.object_size_m / result.precision.empirical.rms_m;
  result.predicted_relative_precision =
      result.precision.object_size_m / result.precision.predicted.rms_m;
  return result;
}

int TargetCount(const sim::Scenario& scenario) {
  return static_cast<int>(sim::PlanTargets(scenario.targets, scenario.reflector.diameter_m).size());
}

}  // namespace

StereoNormalGeometry FillFormat(const camera::CameraCalibration& camera,
                                const sim::ReflectorSpec& reflector, double margin_m) {
  if (!camera.plate) {
    throw InvalidArgumentError("camera", "a plate camera with a format", camera.name);
  }
  const double c = camera.model.c_m();
  const Eigen::Vector2d half = 0.5 * camera.format_size_m() - Eigen::Vector2d::Constant(margin_m);
  const double rim_radius = 0.5 * reflector.diameter_m;
  const double rim_height = rim_radius * rim_radius / (4.0 * reflector.focal_length_m);
  // The short side (image y) spans the rim's diameter at the rim's depth below the cameras …
  const double rim_depth = rim_radius * c / half.y();
  // … and the long side the rim's far edge from each station: b/2 + r ≤ half.x · depth / c.
  const double base = 2.0 * (half.x() * rim_depth / c - rim_radius);
  if (!(base > 0.0)) {
    throw InvalidArgumentError(fmt::format(
        "camera {}: its format's long side cannot hold the rim of a {:.3f} m reflector at the "
        "distance its short side needs: no stereo base is left",
        camera.name, reflector.diameter_m));
  }
  return {rim_height + rim_depth, base};
}

std::vector<sim::ForegroundPoint> HallertForeground(const camera::CameraCalibration& camera,
                                                    const StereoNormalGeometry& geometry,
                                                    int count) {
  if (!camera.plate) {
    throw InvalidArgumentError("camera", "a plate camera with a format", camera.name);
  }
  if (count < 3) throw InvalidArgumentError("count", "at least 3", std::to_string(count));
  const double c = camera.model.c_m();
  const Eigen::Vector2d half = 0.5 * camera.format_size_m();
  const double depths[] = {0.4, 0.6, 0.8};
  const int per_depth = count / 3;
  std::vector<sim::ForegroundPoint> points;
  for (int k = 0; k < count; ++k) {
    const int depth_index = std::min(k / std::max(per_depth, 1), 2);
    const int across_index = k - depth_index * per_depth;
    const int across_count = depth_index == 2 ? count - 2 * per_depth : per_depth;
    const double depth = depths[depth_index] * geometry.distance_m;
    // The stereo overlap at this depth: |x| + b/2 ≤ half.x · depth / c (both images).
    const double overlap = half.x() * depth / c - 0.5 * geometry.base_m;
    const double fraction =
        across_count == 1 ? 0.0 : -0.7 + 1.4 * across_index / (across_count - 1.0);
    // Image y down is world −y for these stations: the lower part of the format.
    const double y = -0.8 * half.y() * depth / c;
    points.push_back({fmt::format("F{}", k + 1),
                      Eigen::Vector3d(fraction * overlap, y, geometry.distance_m - depth)});
  }
  return points;
}

PooledErrors IntersectionPrecision(const sim::SimulatedProject& simulated) {
  const sim::Truth& truth = simulated.truth;
  const io::Project& project = simulated.project;
  std::map<std::string, const camera::CollinearityModel*> models;
  for (const sim::TrueCamera& camera : truth.cameras) models[camera.id] = &camera.model;
  std::map<std::string, Eigen::Matrix3d> information;
  std::map<std::string, Eigen::Vector3d> positions;
  for (const sim::TruePoint& point : truth.points) {
    if (point.role == sim::PointRole::kTarget) {
      information[point.id] = Eigen::Matrix3d::Zero();
      positions[point.id] = point.position_m;
    }
  }
  for (std::size_t i = 0; i < truth.images.size() && i < project.images.size(); ++i) {
    const sim::TrueImage& image = truth.images[i];
    const io::ProjectImage& measured = project.images[i];
    const camera::CollinearityModel& model = *models.at(image.camera_id);
    double sigma_m = measured.sigma;
    if (measured.frame == io::MeasurementFrame::kPixels) {
      for (const io::ProjectCamera& camera : project.cameras) {
        if (camera.id == image.camera_id && camera.calibration.sensor) {
          sigma_m *= camera.calibration.sensor->mean_pitch_m();
        }
      }
    }
    for (const io::ImagePointRecord& record : measured.points) {
      const auto it = information.find(record.point_id);
      if (it == information.end()) continue;
      // Central differences: the projection is smooth over millimetres at these distances, so
      // the Jacobian is good to ~1e-8 relative — plenty for a standard error.
      Eigen::Matrix<double, 2, 3> jacobian;
      const double h = 1e-4;
      for (int axis = 0; axis < 3; ++axis) {
        Eigen::Vector3d step = Eigen::Vector3d::Zero();
        step[axis] = h;
        const auto plus = model.ImageFromCam(image.cam_from_world * (positions[it->first] + step));
        const auto minus = model.ImageFromCam(image.cam_from_world * (positions[it->first] - step));
        if (!plus || !minus) throw GeometryError("a measured target behind its camera");
        jacobian.col(axis) = (*plus - *minus) / (2.0 * h);
      }
      it->second += jacobian.transpose() * jacobian / (sigma_m * sigma_m);
    }
  }
  double sum = 0, sum_z = 0;
  for (const auto& [id, n] : information) {
    const Eigen::Matrix3d covariance = n.inverse();
    if (!covariance.allFinite()) {
      throw GeometryError(fmt::format("target {} is not determined by its images", id));
    }
    sum += covariance.trace() / 3.0;
    sum_z += covariance(2, 2);
  }
  const auto count = static_cast<double>(information.size());
  return {std::sqrt(sum / count), std::sqrt(sum_z / count)};  // rms_m, rms_z_m
}

PaperStudy RunPaperStudy(const PaperStudyOptions& options, const Reporter& reporter) {
  PaperStudy study;
  study.options = options;
  const sim::Scenario base = WithoutSnooping(options.scenario);
  study.variants.push_back(
      MeasureVariant(base, "1959 set-up",
                     "±10 mm (standard error of a point with relative and absolute orientation)",
                     options, reporter));

  // The paper's "±0.02 mm for all three coordinate directions" read the other way: the image
  // noise scaled (everything is linear in it) until the reading error alone is ±1.2 mm per
  // coordinate, z included, instead of in plan only.
  {
    const double reading_error_m = 1.2e-3;
    const double factor = reading_error_m / study.variants[0].reading_error_alone.rms_m;
    sim::Scenario all_directions = base;
    all_directions.noise.image_sigma *= factor;
    all_directions.noise.fiducial_sigma_m *= factor;
    study.variants.push_back(MeasureVariant(
        all_directions,
        fmt::format("1959 set-up, image noise {:.1f} µm (±1.2 mm in all three directions)",
                    all_directions.noise.image_sigma * 1e6),
        "±10 mm", options, reporter));
  }

  sim::Scenario foreground = base;
  AddForeground(foreground, options);
  study.variants.push_back(MeasureVariant(foreground, "(a) + foreground control",
                                          "more than 50 % less than ±10 mm", options, reporter));

  sim::Scenario wide = base;
  const sim::ScenarioCamera& camera = options.wide_angle_camera;
  wide.cameras = {camera};
  wide.stations.camera_id = camera.id;
  const StereoNormalGeometry geometry = FillFormat(camera.calibration, wide.reflector);
  wide.stations.distance_m = geometry.distance_m;
  wide.stations.base_m = geometry.base_m;
  AddForeground(wide, options);
  study.variants.push_back(MeasureVariant(wide, "(b) wide-angle, larger format + foreground",
                                          "±3 mm expected", options, reporter));

  const PointPrecision& p0 = study.variants[0].precision;
  const PointPrecision& pa = study.variants[2].precision;
  study.foreground_reduction_predicted = 1.0 - pa.predicted.rms_m / p0.predicted.rms_m;
  const double ratio = pa.empirical.rms_m / p0.empirical.rms_m;
  study.foreground_reduction = 1.0 - ratio;
  study.foreground_reduction_standard_error =
      ratio * std::hypot(pa.empirical.rms_standard_error_m / pa.empirical.rms_m,
                         p0.empirical.rms_standard_error_m / p0.empirical.rms_m);
  return study;
}

AxesStudy RunAxesStudy(const AxesStudyOptions& options, const Reporter& reporter) {
  AxesStudy study;
  study.options = options;
  const sim::Scenario base = WithoutSnooping(options.scenario);
  study.cases.push_back(MeasureAxes(base, "the built surface of Table IV", options, reporter));
  sim::Scenario random = base;
  random.reflector.deviations = sim::DeviationKind::kRandom;
  random.reflector.random_rms_m = options.random_surface_rms_m;
  study.cases.push_back(MeasureAxes(random,
                                    fmt::format("a random built surface per trial ({:.0f} mm RMS)",
                                                options.random_surface_rms_m * 1e3),
                                    options, reporter));
  return study;
}

sim::Scenario ConfigureModernScenario(const sim::Scenario& base,
                                      const ModernConfiguration& configuration) {
  sim::Scenario scenario = WithoutSnooping(base);
  if (configuration.images < 2) {
    throw InvalidArgumentError("images", "at least 2", std::to_string(configuration.images));
  }
  if (!(configuration.noise_px > 0.0)) {
    throw InvalidArgumentError("noise_px", "> 0", std::to_string(configuration.noise_px));
  }
  if (base.targets.layout != sim::TargetLayout::kRings) {
    throw InvalidArgumentError("the modern network's scenario", "targets in rings",
                               "another layout");
  }
  scenario.stations.images = configuration.images;
  scenario.noise.image_sigma = configuration.noise_px;
  scenario.noise.image_sigma_in_pixels = true;
  int in_rings = 0;
  for (const sim::TargetRing& ring : base.targets.rings) in_rings += ring.count;
  const int extra = TargetCount(base) - in_rings;  // the centre target
  const double factor = static_cast<double>(configuration.targets - extra) / in_rings;
  for (sim::TargetRing& ring : scenario.targets.rings) {
    ring.count = std::max(1, static_cast<int>(std::lround(ring.count * factor)));
  }
  // Control that names targets the rings no longer have goes (the study's free network does not
  // use it, but the simulator checks it).
  std::set<std::string> ids;
  for (const sim::PlannedTarget& t : sim::PlanTargets(scenario.targets, base.reflector.diameter_m))
    ids.insert(t.id);
  sim::ControlSpec& control = scenario.control;
  const auto missing = [&](const sim::TapedDistance& d) {
    return !ids.count(d.from) || !ids.count(d.to);
  };
  if (control.chaining_pins && missing(*control.chaining_pins)) control.chaining_pins.reset();
  control.check_distances.erase(
      std::remove_if(control.check_distances.begin(), control.check_distances.end(), missing),
      control.check_distances.end());
  if (!control.azimuth_id.empty() && !ids.count(control.azimuth_id)) control.azimuth_id.clear();
  if (!control.rim_auto) {
    control.rim_ids.erase(std::remove_if(control.rim_ids.begin(), control.rim_ids.end(),
                                         [&](const std::string& id) { return !ids.count(id); }),
                          control.rim_ids.end());
  }
  return scenario;
}

ModernStudy RunModernStudy(const ModernStudyOptions& options, const Reporter& reporter) {
  ModernStudy study;
  study.options = options;
  const sim::Scenario& base = options.scenario;
  if (!base.noise.image_sigma_in_pixels) {
    throw InvalidArgumentError("the modern network's scenario", "an image noise in px", "a length");
  }
  const ModernConfiguration main{base.stations.images, TargetCount(base), base.noise.image_sigma};
  study.main = MeasureModern(base, main, options.trials, options.threads, reporter);
  // One series: the main configuration with one of its numbers varied over `values`.
  auto vary = [&](const auto& values, auto number, std::vector<ModernResult>& series) {
    for (const auto value : values) {
      ModernConfiguration c = main;
      c.*number = value;
      series.push_back(MeasureModern(base, c, options.scaling_trials, options.threads, reporter));
    }
  };
  vary(options.images, &ModernConfiguration::images, study.by_images);
  vary(options.targets, &ModernConfiguration::targets, study.by_targets);
  vary(options.noise_px, &ModernConfiguration::noise_px, study.by_noise);
  return study;
}

}  // namespace rtcal::study
