#include "simulated_network.h"

#include <cmath>
#include <map>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace rtcal::test {
namespace {

constexpr double kHalfSensorX = 0.018;
constexpr double kHalfSensorY = 0.012;

/// A camera at `centre` looking at `target`, rolled by `roll` about its axis.
Rigid3d LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target, double roll) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d up =
      std::abs(z.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x = z.cross(up).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                // down
  Eigen::Matrix3d world_from_cam;
  world_from_cam << x, y, z;
  const Eigen::Matrix3d cam_from_world =
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      world_from_cam.transpose();
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(cam_from_world), centre);
}

}  // namespace

camera::CollinearityModel SimulatedCamera() {
  return camera::CollinearityModel(
      {0.024, 0.12e-3, -0.08e-3, -180.0, 2.5e5, 0.0, 2.0e-3, -1.5e-3, 0.0, 0.0});
}

SimulatedNetwork SimulateConvergentNetwork(const NetworkSpec& spec) {
  std::mt19937_64 random(spec.seed);
  return SimulateConvergentNetwork(spec, random);
}

SimulatedNetwork SimulateConvergentNetwork(const NetworkSpec& spec, std::mt19937_64& random) {
  using Parameter = camera::CollinearityModel::Parameter;
  SimulatedNetwork simulated;
  adjust::Network& truth = simulated.truth;
  const camera::CollinearityModel model = SimulatedCamera();
  adjust::Camera camera{"fullframe", model, {}};
  if (spec.self_calibration) {
    camera.free_parameters = {Parameter::kC,  Parameter::kX0, Parameter::kY0, Parameter::kK1,
                              Parameter::kK2, Parameter::kK3, Parameter::kP1, Parameter::kP2};
  }
  truth.cameras.push_back(camera);

  // Targets on a paraboloid z = r² / (4 f), on a sunflower pattern (even density, rim included).
  const double radius = 0.5 * spec.diameter_m;
  const double focal = 0.4 * spec.diameter_m;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < spec.targets; ++k) {
    const double r = radius * std::sqrt((k + 0.5) / spec.targets);
    const double phi = golden * k;
    const Eigen::Vector3d x(r * std::cos(phi), r * std::sin(phi), r * r / (4.0 * focal));
    truth.points.push_back({fmt::format("T{}", k), x});
    simulated.true_points.push_back(x);
  }
  // Control: points on the rim, evenly spread.
  for (int k = 0; k < spec.control_points; ++k) {
    const double phi = 2.0 * M_PI * k / spec.control_points;
    const Eigen::Vector3d x(radius * std::cos(phi), radius * std::sin(phi),
                            radius * radius / (4.0 * focal));
    const std::string id = fmt::format("C{}", k);
    truth.points.push_back({id, x});
    simulated.true_points.push_back(x);
    truth.control.push_back({id, x, Eigen::Vector3d::Constant(spec.control_sigma_m), false});
  }

  // Stations on a cone above the dish, looking at a point above the vertex.
  const Eigen::Vector3d aim(0.0, 0.0, 0.5 * radius * radius / (4.0 * focal));
  for (int i = 0; i < spec.images; ++i) {
    const double azimuth = 2.0 * M_PI * i / spec.images;
    const double elevation = (i % 3 == 0 ? 50.0 : i % 3 == 1 ? 62.0 : 75.0) * M_PI / 180.0;
    const Eigen::Vector3d centre =
        aim + spec.distance_m * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                std::cos(elevation) * std::sin(azimuth),
                                                std::sin(elevation));
    const double roll = (i % 2 == 0 ? 0.0 : 0.5 * M_PI) + 0.1 * (i % 4);
    truth.images.push_back({fmt::format("I{}", i), "fullframe", LookAt(centre, aim, roll), false});
  }

  // Image points inside the sensor.
  for (const adjust::Image& image : truth.images) {
    for (std::size_t p = 0; p < truth.points.size(); ++p) {
      const Eigen::Vector3d in_cam = image.cam_from_world * truth.points[p].point_in_world;
      const std::optional<Eigen::Vector2d> xy = model.ImageFromCam(in_cam);
      if (!xy || std::abs(xy->x()) > kHalfSensorX || std::abs(xy->y()) > kHalfSensorY) continue;
      truth.image_points.push_back({image.id, truth.points[p].id, *xy, spec.image_sigma_m});
    }
  }

  // The observed network: noise and perturbed start values.
  adjust::Network& network = simulated.network;
  network = truth;
  RedrawImageNoise(simulated, spec.image_sigma_m, random, &network);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (adjust::ObjectPoint& point : network.points) {
    point.point_in_world +=
        spec.start_position_error_m * Eigen::Vector3d(unit(random), unit(random), unit(random));
  }
  for (adjust::ControlPoint& control : network.control) {
    if (spec.control_sigma_m > 0.0) {
      control.point_in_world +=
          spec.control_sigma_m * Eigen::Vector3d(unit(random), unit(random), unit(random));
    }
  }
  for (adjust::Image& image : network.images) {
    const Eigen::Vector3d centre =
        image.cam_from_world.OriginOfBInA() +
        spec.start_position_error_m * Eigen::Vector3d(unit(random), unit(random), unit(random));
    const Eigen::Vector3d angle =
        spec.start_angle_error_rad * Eigen::Vector3d(unit(random), unit(random), unit(random));
    const Eigen::Quaterniond rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(angle.norm(), angle.normalized())) *
        image.cam_from_world.rotation;
    image.cam_from_world = Rigid3d::FromRotationAndCentre(rotation.normalized(), centre);
  }
  if (spec.self_calibration) {
    // Start the interior orientation at nominal values: no distortion, centred principal point.
    network.cameras[0].model = camera::CollinearityModel::Ideal(0.0245);
  }
  return simulated;
}

void RedrawImageNoise(const SimulatedNetwork& simulated, double sigma_m, std::mt19937_64& random,
                      adjust::Network* network) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (std::size_t k = 0; k < simulated.truth.image_points.size(); ++k) {
    network->image_points[k].point_in_image_m = simulated.truth.image_points[k].point_in_image_m +
                                                Eigen::Vector2d(noise(random), noise(random));
    network->image_points[k].sigma_m = sigma_m;
  }
}

void KeepNeighbouringRays(int rays, SimulatedNetwork* simulated) {
  std::map<std::string, int> point_number, image_number;
  for (const auto& p : simulated->network.points)
    point_number.emplace(p.id, static_cast<int>(point_number.size()));
  for (const auto& i : simulated->network.images)
    image_number.emplace(i.id, static_cast<int>(image_number.size()));
  const int images = static_cast<int>(image_number.size());
  std::vector<adjust::ImagePointObservation> kept;
  for (const adjust::ImagePointObservation& o : simulated->network.image_points) {
    const int offset =
        (image_number.at(o.image_id) - point_number.at(o.point_id) % images + images) % images;
    if (offset < rays) kept.push_back(o);
  }
  simulated->network.image_points = kept;
}

adjust::Network WithImageSeeingTwoPoints(const SimulatedNetwork& simulated, const std::string& id) {
  adjust::Network network = simulated.network;
  adjust::Image weak = network.images[0];
  weak.id = id;
  network.images.push_back(weak);
  for (const adjust::ImagePointObservation& o : simulated.truth.image_points) {
    if (o.image_id == network.images[0].id && (o.point_id == "T0" || o.point_id == "T1")) {
      network.image_points.push_back({id, o.point_id, o.point_in_image_m, o.sigma_m});
    }
  }
  return network;
}

}  // namespace rtcal::test
