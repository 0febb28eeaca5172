#include "rtcal/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/core/geometry.h"
#include "rtcal/core/measured_point.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/paraboloid.h"

namespace rtcal::sim {
namespace {

// A camera at `centre` looking at `aim`, its image x horizontal (perpendicular to the world z
// axis) before `roll` about the optical axis.
Rigid3d LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& aim, double roll) {
  const Eigen::Matrix3d cam_from_world =
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      CamFromWorldLookingAt(centre, aim);
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(cam_from_world), centre);
}

// Whether an image-frame point lies on the image area (plates: the format about the image
// origin; digital: the pixel array).
bool OnFormat(const camera::CameraCalibration& calibration, const Eigen::Vector2d& xy) {
  if (calibration.sensor) {
    const Eigen::Vector2d pixel = calibration.sensor->PixelFromImage(xy);
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 &&
           pixel.x() <= calibration.sensor->width_px() - 0.5 &&
           pixel.y() <= calibration.sensor->height_px() - 0.5;
  }
  const Eigen::Vector2d half = 0.5 * calibration.format_size_m();
  return std::abs(xy.x()) <= half.x() && std::abs(xy.y()) <= half.y();
}

// 1. The true surface: the design paraboloid plus the deviation of each target, the foreground
// points, and the best-fit focal length of the true targets.
std::vector<PlannedTarget> TrueSurface(const Scenario& scenario, SeededRandom& random,
                                       Truth* truth) {
  const ReflectorSpec& reflector = scenario.reflector;
  const double f = reflector.focal_length_m;
  const std::vector<PlannedTarget> planned = PlanTargets(scenario.targets, reflector.diameter_m);
  for (const PlannedTarget& target : planned) {
    double dz = 0.0;
    if (reflector.deviations == DeviationKind::kTable) {
      const auto it = reflector.table_dz_m.find(target.id);
      if (it != reflector.table_dz_m.end()) dz = it->second;
    } else if (reflector.deviations == DeviationKind::kRandom) {
      dz = reflector.random_rms_m * random.Gaussian();
    }
    const double design_z = reflector.flat ? 0.0 : target.xy_m.squaredNorm() / (4.0 * f);
    truth->points.push_back({target.id, PointRole::kTarget,
                             Eigen::Vector3d(target.xy_m.x(), target.xy_m.y(), design_z + dz), dz});
  }
  for (const ForegroundPoint& point : scenario.control.foreground) {
    truth->points.push_back({point.id, PointRole::kForeground, point.position_m, 0.0});
  }
  if (planned.size() >= 7 && !reflector.flat) {
    MeasuredPoints surface_points;
    for (const TruePoint& point : truth->points) {
      if (point.role == PointRole::kTarget)
        surface_points.push_back({point.id, point.position_m, {}});
    }
    surface::ParaboloidFitOptions options;
    options.snooping_alpha = 0.0;
    options.use_point_covariances = false;
    try {
      truth->best_fit_focal_length_m =
          surface::FitParaboloid(surface_points, options).paraboloid.focal_length_m;
    } catch (const GeometryError&) {
      // Targets that do not determine a paraboloid (one ring): no best fit to state.
    }
  }
  return planned;
}

// 2. The stations: a stereo-normal pair above the dish, or a ring of images looking at its axis.
void PlaceStations(const Scenario& scenario, const std::string& camera_id, Truth* truth) {
  const StationSpec& stations = scenario.stations;
  if (stations.layout == StationLayout::kStereoNormal) {
    // Looking down the axis: camera x = world x (along the base), y = −world y, z = −world z.
    Eigen::Matrix3d cam_from_world;
    cam_from_world << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    const Eigen::Quaterniond rotation(cam_from_world);
    const char* const names[] = {"left", "right"};
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d centre((k == 0 ? -0.5 : 0.5) * stations.base_m, 0.0,
                                   stations.distance_m);
      truth->images.push_back(
          {names[k], camera_id, Rigid3d::FromRotationAndCentre(rotation, centre), {}});
    }
    return;
  }
  const ReflectorSpec& reflector = scenario.reflector;
  const double radius = 0.5 * reflector.diameter_m;
  const double depth = reflector.flat ? 0.0 : radius * radius / (4.0 * reflector.focal_length_m);
  const Eigen::Vector3d aim(0.0, 0.0, stations.aim_height_m.value_or(0.5 * depth));
  for (int i = 0; i < stations.images; ++i) {
    const double azimuth = 2.0 * kPi * i / stations.images;
    const Eigen::Vector3d centre =
        aim +
        stations.distance_m * Eigen::Vector3d(std::cos(stations.elevation_rad) * std::cos(azimuth),
                                              std::cos(stations.elevation_rad) * std::sin(azimuth),
                                              std::sin(stations.elevation_rad));
    truth->images.push_back({fmt::format("I{:02}", i + 1),
                             camera_id,
                             LookAt(centre, aim, i % 2 == 0 ? 0.0 : 0.5 * kPi),
                             {}});
  }
}

// 3. Plates: deformation and placement on the comparator, comparator ← image.
void DeformPlates(const NoiseSpec& noise, SeededRandom& random, Truth* truth) {
  for (TrueImage& image : truth->images) {
    const double rotation = noise.plate_rotation_rad * random.Gaussian();
    const Eigen::Vector2d shift = noise.plate_shift_m * random.Gaussian2();
    const double scale_difference = noise.plate_scale_difference * random.Gaussian();
    const double shear = noise.plate_shear * random.Gaussian();
    Eigen::Matrix2d deformation;
    deformation << 1.0 + scale_difference, shear, 0.0, 1.0;
    const Eigen::Matrix2d placement = Eigen::Rotation2Dd(rotation).toRotationMatrix();
    Eigen::Matrix<double, 2, 3> comparator_from_image;
    comparator_from_image.leftCols<2>() = placement * deformation;
    comparator_from_image.col(2) = shift;
    image.comparator_from_image = comparator_from_image;
  }
}

// A true image point.
struct Measured {
  std::size_t image;
  std::string point_id;
  Eigen::Vector2d xy;  // image frame, true
};

// 4. The true image points, inside the format; every point must be seen twice.
std::vector<Measured> TrueImagePoints(const Scenario& scenario,
                                      const camera::CameraCalibration& calibration,
                                      const Truth& truth) {
  std::vector<Measured> measured;
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < truth.images.size(); ++i) {
    const TrueImage& image = truth.images[i];
    for (const TruePoint& point : truth.points) {
      const std::optional<Eigen::Vector2d> xy =
          calibration.model.ImageFromCam(image.cam_from_world * point.position_m);
      if (!xy || !OnFormat(calibration, *xy)) continue;
      measured.push_back({i, point.id, *xy});
      ++seen[point.id];
    }
  }
  for (const TruePoint& point : truth.points) {
    if (seen[point.id] < 2) {
      throw InputError(fmt::format("point '{}' is seen in {} image(s); every point needs two: "
                                   "move the stations or the point",
                                   point.id, seen[point.id]),
                       InputLocation{scenario.path.string(), 0, 0, "stations"});
    }
  }
  return measured;
}

// 5. Blunders: a random subset of the image points (partial Fisher–Yates), offsets of random
// direction and a size drawn uniformly in [min, max] sigmas. One offset per image point.
std::vector<Eigen::Vector2d> DrawBlunders(const BlunderSpec& blunders, double image_sigma_m,
                                          const std::vector<Measured>& measured,
                                          SeededRandom& random, Truth* truth) {
  std::vector<Eigen::Vector2d> offsets(measured.size(), Eigen::Vector2d::Zero());
  const auto count = static_cast<std::size_t>(
      std::llround(blunders.fraction * static_cast<double>(measured.size())));
  std::vector<std::size_t> order(measured.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = 0; k < count; ++k) {
    std::swap(order[k], order[k + random.Index(order.size() - k)]);
  }
  std::vector<std::size_t> chosen(order.begin(), order.begin() + count);
  std::sort(chosen.begin(), chosen.end());
  for (std::size_t k : chosen) {
    const double size =
        blunders.min_sigmas + (blunders.max_sigmas - blunders.min_sigmas) * random.Uniform();
    const double angle = 2.0 * kPi * random.Uniform();
    offsets[k] = size * image_sigma_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    truth->blunders.push_back(
        {truth->images[measured[k].image].id, measured[k].point_id, offsets[k], size});
  }
  return offsets;
}

// The image measurement noise: sigma in the image frame and, for digital cameras, in pixels;
// `draw` 0 for a noise-free simulation.
struct ImageNoise {
  double sigma_m = 0.0;
  double sigma_px = 0.0;
  double draw = 1.0;
};

// 6. The project's images: noisy measurements in the comparator or pixel frame, and the plates'
// fiducials.
void MeasureImages(const camera::CameraCalibration& calibration, const ImageNoise& noise,
                   double fiducial_sigma_m, const std::vector<Measured>& measured,
                   const std::vector<Eigen::Vector2d>& offsets, const Truth& truth,
                   SeededRandom& random, io::Project* project) {
  const bool plate = calibration.kind == camera::CameraKind::kPlate;
  for (const TrueImage& image : truth.images) {
    io::ProjectImage project_image;
    project_image.id = image.id;
    project_image.camera_id = image.camera_id;
    project_image.measurements_path = image.id + ".csv";
    project_image.sigma = plate ? noise.sigma_m : noise.sigma_px;
    project_image.frame = plate ? io::MeasurementFrame::kComparator : io::MeasurementFrame::kPixels;
    if (plate) {
      project_image.fiducials_path = image.id + "-fiducials.csv";
      project_image.fiducial_transform = camera::FiducialTransform::kAuto;
    }
    project->images.push_back(std::move(project_image));
  }
  for (std::size_t k = 0; k < measured.size(); ++k) {
    const TrueImage& image = truth.images[measured[k].image];
    io::ProjectImage& project_image = project->images[measured[k].image];
    Eigen::Vector2d xy = measured[k].xy + offsets[k];
    io::ImagePointRecord record;
    record.point_id = measured[k].point_id;
    if (plate) {
      xy += noise.draw * noise.sigma_m * random.Gaussian2();
      record.xy =
          image.comparator_from_image->leftCols<2>() * xy + image.comparator_from_image->col(2);
    } else {
      record.xy =
          calibration.sensor->PixelFromImage(xy) + noise.draw * noise.sigma_px * random.Gaussian2();
    }
    project_image.points.push_back(record);
  }
  if (!plate) return;
  for (std::size_t i = 0; i < truth.images.size(); ++i) {
    const auto& comparator_from_image = *truth.images[i].comparator_from_image;
    for (const camera::Fiducial& fiducial : calibration.plate->fiducials) {
      const Eigen::Vector2d xy =
          fiducial.point_in_image + noise.draw * fiducial_sigma_m * random.Gaussian2();
      project->images[i].fiducials.push_back(
          {fiducial.id, comparator_from_image.leftCols<2>() * xy + comparator_from_image.col(2)});
    }
  }
}

// 7. Control: levelled rim heights, the centre's x, y, the azimuth, foreground control. Returns
// the rim's ids.
std::vector<std::string> ObserveControl(const Scenario& scenario,
                                        const std::vector<PlannedTarget>& planned,
                                        const std::map<std::string, Eigen::Vector3d>& true_position,
                                        double draw, SeededRandom& random, Truth* truth,
                                        io::Project* project) {
  const ControlSpec& control = scenario.control;
  std::vector<std::string> rim_ids = control.rim_ids;
  if (control.rim_auto) {
    double r_max = 0.0;
    for (const PlannedTarget& t : planned) r_max = std::max(r_max, t.xy_m.norm());
    for (const PlannedTarget& t : planned) {
      if (t.xy_m.norm() >= 0.95 * r_max && t.id != scenario.targets.centre_target) {
        rim_ids.push_back(t.id);
      }
    }
  }
  truth->rim_ids = rim_ids;
  truth->centre_id = control.centre_id;
  truth->azimuth_id = control.azimuth_id;
  truth->azimuth_axis = control.azimuth_axis;
  // One control point per object point, its axes observed as the control says (kFreeAxis: not).
  std::vector<adjust::ControlPoint> points;
  auto control_of = [&](const std::string& id) -> adjust::ControlPoint& {
    for (adjust::ControlPoint& c : points) {
      if (c.point_id == id) return c;
    }
    points.push_back(
        {id, true_position.at(id), Eigen::Vector3d::Constant(adjust::kFreeAxis), false});
    return points.back();
  };
  for (const std::string& id : rim_ids) {
    adjust::ControlPoint& c = control_of(id);
    c.sigma_m.z() = control.rim_sigma_m;
    c.point_in_world.z() += draw * control.rim_sigma_m * random.Gaussian();
  }
  if (!control.centre_id.empty()) {
    adjust::ControlPoint& c = control_of(control.centre_id);
    c.sigma_m.x() = 0.0;
    c.sigma_m.y() = 0.0;
  }
  if (!control.azimuth_id.empty()) {
    adjust::ControlPoint& c = control_of(control.azimuth_id);
    c.sigma_m[control.azimuth_axis] = 0.0;
    if (control.azimuth_approximate_sigma_m > 0.0) {
      const int other = 1 - control.azimuth_axis;
      c.sigma_m[other] = control.azimuth_approximate_sigma_m;
      c.point_in_world[other] += draw * control.azimuth_approximate_sigma_m * random.Gaussian();
    }
  }
  for (const ForegroundPoint& point : control.foreground) {
    adjust::ControlPoint& c = control_of(point.id);
    c.sigma_m = Eigen::Vector3d::Constant(control.foreground_sigma_m);
    c.point_in_world += draw * control.foreground_sigma_m * random.Gaussian3();
  }
  if (!points.empty()) project->control_path = "control.csv";
  for (const adjust::ControlPoint& c : points) project->control.push_back({c, 0});
  return rim_ids;
}

// 8. Taped distances: the chaining pins for the scale, the check distances for the truth.
void TapeDistances(const ControlSpec& control,
                   const std::map<std::string, Eigen::Vector3d>& true_position, double draw,
                   SeededRandom& random, Truth* truth, io::Project* project) {
  auto tape = [&](const TapedDistance& d, bool check) {
    const auto from = true_position.find(d.from);
    const auto to = true_position.find(d.to);
    if (from == true_position.end() || to == true_position.end()) {
      throw InvalidArgumentError(fmt::format("distance {}–{}: no such point", d.from, d.to));
    }
    const double true_m = (from->second - to->second).norm();
    const double taped_m = true_m + draw * d.sigma_m * random.Gaussian();
    truth->distances.push_back({d.from, d.to, check, true_m, taped_m, d.sigma_m});
    if (!check) project->distances.push_back({d.from, d.to, taped_m, d.sigma_m});
  };
  if (control.chaining_pins) tape(*control.chaining_pins, false);
  for (const TapedDistance& d : control.check_distances) tape(d, true);
}

// 9. The rest of the project: how to adjust and analyse it.
void DescribeAdjustmentAndAnalysis(const Scenario& scenario,
                                   const std::vector<std::string>& rim_ids, io::Project* project) {
  project->name = scenario.name;
  project->description = scenario.description.empty()
                             ? fmt::format("simulated by rtcal_ba sim (seed {})", scenario.seed)
                             : scenario.description;
  project->handedness = io::Handedness::kRight;
  project->unit = LengthUnit::kMetres;
  project->adjustment.datum.kind = adjust::DatumKind::kControl;
  project->adjustment.data_snooping.enabled = scenario.data_snooping;
  project->adjustment.data_snooping.alpha = scenario.snooping_alpha;
  io::ProjectSurface analysis;
  analysis.analysis = scenario.surface.analysis;
  analysis.analysis.design_focal_length_m = scenario.reflector.focal_length_m;
  if (!scenario.surface.construction_axes_given && rim_ids.size() >= 3) {
    analysis.analysis.construction_axes.kind = surface::ConstructionAxes::Kind::kRim;
    analysis.analysis.construction_axes.rim_ids = rim_ids;
  }
  analysis.error_map_interval_m = scenario.surface.error_map_interval_m;
  analysis.error_map_on_construction_axes =
      scenario.surface.error_map_on_construction_axes &&
      analysis.analysis.construction_axes.kind != surface::ConstructionAxes::Kind::kNone;
  for (const ForegroundPoint& point : scenario.control.foreground) {
    analysis.exclude_points.push_back(point.id);
  }
  if (!scenario.reflector.flat) project->surface = analysis;
  project->output_directory = "results";
  project->output_unit = LengthUnit::kMillimetres;
}

}  // namespace

SimulatedProject SimulateProject(const Scenario& scenario) {
  SeededRandom random(scenario.seed);
  SimulatedProject simulated;
  io::Project& project = simulated.project;
  Truth& truth = simulated.truth;
  truth.scenario_name = scenario.name;
  truth.seed = scenario.seed;
  truth.design_focal_length_m = scenario.reflector.focal_length_m;
  truth.diameter_m = scenario.reflector.diameter_m;
  truth.deviations = scenario.reflector.deviations;
  truth.flat = scenario.reflector.flat;

  const std::vector<PlannedTarget> planned = TrueSurface(scenario, random, &truth);
  std::map<std::string, Eigen::Vector3d> true_position;
  for (const TruePoint& point : truth.points) true_position[point.id] = point.position_m;

  const ScenarioCamera& station_camera = StationCamera(scenario);
  const camera::CameraCalibration& calibration = station_camera.calibration;
  const bool plate = calibration.kind == camera::CameraKind::kPlate;
  for (const ScenarioCamera& camera : scenario.cameras) {
    truth.cameras.push_back({camera.id, camera.calibration.model});
  }
  project.cameras = scenario.cameras;

  PlaceStations(scenario, station_camera.id, &truth);
  const NoiseSpec& noise = scenario.noise;
  if (plate) DeformPlates(noise, random, &truth);

  const std::vector<Measured> measured = TrueImagePoints(scenario, calibration, truth);
  if (noise.image_sigma_in_pixels && plate) {
    throw InvalidArgumentError("noise.image_sigma", "a length for a plate camera", "pixels");
  }
  const double mean_pitch_m = plate ? 0.0 : calibration.sensor->mean_pitch_m();
  ImageNoise image_noise;
  image_noise.sigma_m =
      noise.image_sigma_in_pixels ? noise.image_sigma * mean_pitch_m : noise.image_sigma;
  image_noise.sigma_px = plate ? 0.0 : image_noise.sigma_m / mean_pitch_m;
  image_noise.draw = noise.noise_free ? 0.0 : 1.0;
  const std::vector<Eigen::Vector2d> offsets =
      DrawBlunders(scenario.blunders, image_noise.sigma_m, measured, random, &truth);
  MeasureImages(calibration, image_noise, noise.fiducial_sigma_m, measured, offsets, truth, random,
                &project);

  const std::vector<std::string> rim_ids =
      ObserveControl(scenario, planned, true_position, image_noise.draw, random, &truth, &project);
  TapeDistances(scenario.control, true_position, image_noise.draw, random, &truth, &project);
  DescribeAdjustmentAndAnalysis(scenario, rim_ids, &project);
  return simulated;
}

}  // namespace rtcal::sim
