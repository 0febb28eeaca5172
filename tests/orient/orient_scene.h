#pragma once

// Synthetic scenes for the orientation tests: cameras looking at a point cloud, exact image
// points, seeded noise.

#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"

namespace rtcal::orient::testing {

// The orientation issue's requirement for noise-free scenes: the truth within 1e-9 (relative).
constexpr double kNoiseFreeRelative = 1e-9;

// A Wild P-30-like principal distance with a little distortion, so that the solvers have to go
// through the full collinearity model.
inline camera::CollinearityModel TestCamera() {
  return camera::CollinearityModel(
      {0.165, 1.0e-4, -2.0e-4, -1.5, 20.0, 0.0, 2.0e-5, -1.0e-5, 0.0, 0.0});
}

// cam_from_world for a camera at `centre` looking at `target`, image y pointing down the world's
// vertical (z up).
inline Rigid3d LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - centre).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d rotation;
  rotation.row(0) = right.transpose();
  rotation.row(1) = down.transpose();
  rotation.row(2) = forward.transpose();
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(rotation), centre);
}

// Points spread through a box around `centre`.
inline std::vector<Eigen::Vector3d> PointCloud(int count, const Eigen::Vector3d& centre,
                                               const Eigen::Vector3d& half_size,
                                               std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    points.push_back(centre +
                     Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(half_size));
  }
  return points;
}

inline Eigen::Vector2d Project(const camera::CollinearityModel& camera,
                               const Rigid3d& cam_from_world,
                               const Eigen::Vector3d& point_in_world) {
  return *camera.ImageFromCam(cam_from_world * point_in_world);
}

inline double RotationAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace rtcal::orient::testing
