#pragma once

// Cameras and boards the targets tests render: small images (about 1.2 MP) so that the whole
// module's tests stay fast, with a distortion large enough to matter (about 25 px at the image
// corners).

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/rigid.h"
#include "rtcal/targets/tag_renderer.h"

namespace rtcal::targets::testing {

// 1280 × 960 pixels of 5 µm, c = 8 mm: 44° × 33°. Distortion in SI (m⁻², m⁻⁴, …): K1 = −2e-3
// mm⁻², K2 = 1e-5 mm⁻⁴, P1 = 1e-5 mm⁻¹, P2 = −8e-6 mm⁻¹.
inline camera::DigitalSensor TestSensor() { return camera::DigitalSensor(1280, 960, 5e-6, 5e-6); }

inline camera::CollinearityModel TestModel() {
  return camera::CollinearityModel(
      {8.0e-3, 0.03e-3, -0.02e-3, -2.0e3, 1.0e7, 0.0, 1.0e-2, -0.8e-2, 0.0, 0.0});
}

// A camera at `centre_in_world` looking at `target_in_world`, rolled by `roll_rad` about its
// axis. Camera frame: x right, y down, z forward (conventions.h).
inline Rigid3d LookAt(const Eigen::Vector3d& centre_in_world,
                      const Eigen::Vector3d& target_in_world, const Eigen::Vector3d& up_in_world,
                      double roll_rad = 0.0) {
  const Eigen::Vector3d z = (target_in_world - centre_in_world).normalized();
  const Eigen::Vector3d x = z.cross(up_in_world).normalized();  // right when y is down
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d world_from_cam;
  world_from_cam << x, y, z;
  const Eigen::Matrix3d cam_from_world =
      Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      world_from_cam.transpose();
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(cam_from_world), centre_in_world);
}

// The accuracy board: 8 × 6 tag36h11 tags of 30 mm at 45 mm pitch, ids 0…47, in the world
// plane z = 0 (board frame = world frame: x along the rows, y down the columns, z into it).
inline std::vector<SceneTag> AccuracyBoard() { return TagsOnPlane(8, 6, 0, 0.045, 0.030); }
inline Eigen::Vector3d AccuracyBoardCentre() { return {3.5 * 0.045, 2.5 * 0.045, 0.0}; }

}  // namespace rtcal::targets::testing
