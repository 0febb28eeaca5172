#include "sim_test_util.h"

#include <map>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/interior_orientation.h"
#include "rtcal/core/units.h"

namespace rtcal::test {
namespace {

sim::ScenarioCamera Camera(const std::string& id, const std::string& file) {
  sim::ScenarioCamera camera;
  camera.id = id;
  camera.calibration_path = std::string(RTCAL_SOURCE_DIR) + "/calib/cameras/" + file;
  camera.calibration = camera::LoadCameraCalibration(camera.calibration_path.string());
  return camera;
}

const camera::CameraCalibration& CalibrationOf(const io::Project& project,
                                               const std::string& camera_id) {
  for (const io::ProjectCamera& camera : project.cameras) {
    if (camera.id == camera_id) return camera.calibration;
  }
  throw std::runtime_error("no camera " + camera_id);
}

}  // namespace

sim::Scenario PlatePairScenario() {
  sim::Scenario s;
  s.name = "plate pair";
  s.seed = 7;
  s.reflector.focal_length_m = 18 * kFoot;
  s.reflector.diameter_m = 40 * kFoot;
  s.reflector.deviations = sim::DeviationKind::kRandom;
  s.reflector.random_rms_m = 0.003;
  s.targets.layout = sim::TargetLayout::kRings;
  s.targets.rings = {{1.5, 6}, {3.5, 10}, {6.0, 12}};
  s.targets.centre_target = "C";
  s.cameras.push_back(Camera("p30", "wild-p30.yaml"));
  s.stations.layout = sim::StationLayout::kStereoNormal;
  s.stations.camera_id = "p30";
  s.stations.base_m = 7.0;
  s.stations.distance_m = 25.5;
  s.noise.image_sigma = 8e-6;
  s.noise.fiducial_sigma_m = 2e-6;
  s.noise.plate_shift_m = 5e-3;
  s.noise.plate_rotation_rad = 1.0 * kDegree;
  s.noise.plate_scale_difference = 2e-5;
  s.noise.plate_shear = 1e-5;
  s.control.rim_sigma_m = 1e-3;
  s.control.centre_id = "C";
  s.control.azimuth_id = "R3-01";  // on +x: its y holds the azimuth
  s.control.azimuth_axis = 1;
  s.control.azimuth_approximate_sigma_m = 0.1;
  s.control.chaining_pins = sim::TapedDistance{"R3-04", "R3-10", 1e-3};
  s.control.check_distances = {{"C", "R3-01", 1e-3}};
  s.blunders.fraction = 0.0;
  return s;
}

sim::Scenario ConvergentDigitalScenario() {
  sim::Scenario s;
  s.name = "convergent digital";
  s.seed = 11;
  s.reflector.focal_length_m = 4.8;
  s.reflector.diameter_m = 12.0;
  s.targets.layout = sim::TargetLayout::kGrid;
  s.targets.grid_spacing_m = 1.5;
  s.targets.centre_target = "C";
  s.cameras.push_back(Camera("ff", "fullframe-24mm.yaml"));
  s.stations.layout = sim::StationLayout::kConvergent;
  s.stations.camera_id = "ff";
  s.stations.images = 8;
  s.stations.distance_m = 16.0;
  s.stations.elevation_rad = 60 * kDegree;
  s.noise.image_sigma = 0.1;
  s.noise.image_sigma_in_pixels = true;
  s.control.rim_sigma_m = 1e-3;
  s.control.centre_id = "C";
  s.control.azimuth_id = "G1";
  s.control.azimuth_axis = 0;
  s.control.azimuth_approximate_sigma_m = 0.1;
  s.control.foreground_sigma_m = 1e-3;
  s.control.foreground = {{"F1", {0.0, -8.0, -0.5}}, {"F2", {8.0, 0.0, -0.5}}};
  s.control.chaining_pins = sim::TapedDistance{"F1", "F2", 1e-3};
  return s;
}

std::vector<Eigen::Vector2d> ImageFramePoints(const io::Project& project,
                                              const io::ProjectImage& image) {
  const camera::CameraCalibration& calibration = CalibrationOf(project, image.camera_id);
  std::vector<Eigen::Vector2d> points;
  if (image.frame == io::MeasurementFrame::kComparator) {
    camera::InteriorOrientationOptions options;
    options.transform = camera::FiducialTransform::kAffine;
    const auto io =
        camera::InteriorOrientation::Fit(calibration.plate->fiducials, image.fiducials, options);
    for (const io::ImagePointRecord& record : image.points) {
      points.push_back(io.ImageFromComparator(record.xy));
    }
  } else {
    for (const io::ImagePointRecord& record : image.points) {
      points.push_back(calibration.sensor->ImageFromPixel(record.xy));
    }
  }
  return points;
}

adjust::Network NetworkOf(const sim::SimulatedProject& simulated) {
  const io::Project& project = simulated.project;
  adjust::Network network;
  for (const io::ProjectCamera& camera : project.cameras) {
    network.cameras.push_back({camera.id, camera.calibration.model, camera.self_calibration});
  }
  for (const sim::TrueImage& image : simulated.truth.images) {
    network.images.push_back({image.id, image.camera_id, image.cam_from_world, false});
  }
  for (const sim::TruePoint& point : simulated.truth.points) {
    network.points.push_back({point.id, point.position_m});
  }
  for (const io::ProjectImage& image : project.images) {
    const std::vector<Eigen::Vector2d> xy = ImageFramePoints(project, image);
    const camera::CameraCalibration& calibration = CalibrationOf(project, image.camera_id);
    const double sigma_m = image.frame == io::MeasurementFrame::kPixels
                               ? image.sigma * calibration.sensor->mean_pitch_m()
                               : image.sigma;
    for (std::size_t k = 0; k < xy.size(); ++k) {
      network.image_points.push_back({image.id, image.points[k].point_id, xy[k], sigma_m});
    }
  }
  for (const io::ProjectControlPoint& control : project.control) {
    network.control.push_back(control.control);
  }
  network.distances = project.distances;
  return network;
}

std::set<std::pair<std::string, std::string>> RemovedImagePoints(
    const adjust::Network& network, const adjust::AdjustmentResult& result) {
  std::set<std::pair<std::string, std::string>> removed;
  for (const adjust::RemovedObservation& r : result.removed) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    const auto& o = network.image_points[static_cast<std::size_t>(r.index)];
    removed.insert({o.image_id, o.point_id});
  }
  return removed;
}

}  // namespace rtcal::test
