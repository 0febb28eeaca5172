#include "rtcal/camera/omega_phi_kappa.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rtcal/core/geometry.h"

namespace rtcal::camera {

namespace {

// photo_from_world: the camera frame turned 180° about x (conventions.h).
Eigen::Matrix3d PhotoFromWorld(const Eigen::Quaterniond& cam_from_world) {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal() *
         cam_from_world.normalized().toRotationMatrix();
}

}  // namespace

OmegaPhiKappa OmegaPhiKappaOf(const Eigen::Quaterniond& cam_from_world) {
  const Eigen::Matrix3d m = PhotoFromWorld(cam_from_world);
  return {std::atan2(-m(2, 1), m(2, 2)), std::asin(std::clamp(m(2, 0), -1.0, 1.0)),
          std::atan2(-m(1, 0), m(0, 0))};  // ω, φ, κ
}

Eigen::Quaterniond CamFromWorldOf(const OmegaPhiKappa& angles) {
  const Eigen::Quaterniond world_from_photo =
      Eigen::AngleAxisd(angles.omega_rad, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(angles.phi_rad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(angles.kappa_rad, Eigen::Vector3d::UnitZ());
  // cam_from_world = diag(1, −1, −1)·photo_from_world; diag(1, −1, −1) is 180° about x.
  return (Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0) * world_from_photo.conjugate()).normalized();
}

Eigen::Matrix3d OmegaPhiKappaJacobian(const Eigen::Quaterniond& cam_from_world) {
  const Eigen::Matrix3d r = cam_from_world.normalized().toRotationMatrix();
  const Eigen::Matrix3d m = PhotoFromWorld(cam_from_world);
  const Eigen::Vector3d d(1.0, -1.0, -1.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double cos_phi = std::sqrt(std::max(0.0, 1.0 - m(2, 0) * m(2, 0)));
  const double omega_denominator = m(2, 1) * m(2, 1) + m(2, 2) * m(2, 2);  // cos² φ
  const double kappa_denominator = m(0, 0) * m(0, 0) + m(1, 0) * m(1, 0);  // cos² φ
  Eigen::Matrix3d jacobian;
  for (int k = 0; k < 3; ++k) {
    // dM/dδ_k = D·[e_k]×·R
    const Eigen::Matrix3d dm = d.asDiagonal() * (Skew(Eigen::Vector3d::Unit(k)) * r);
    if (cos_phi == 0.0 || omega_denominator == 0.0 || kappa_denominator == 0.0) {
      jacobian.col(k).setConstant(inf);
      continue;
    }
    jacobian(0, k) = (-dm(2, 1) * m(2, 2) + m(2, 1) * dm(2, 2)) / omega_denominator;
    jacobian(1, k) = dm(2, 0) / cos_phi;
    jacobian(2, k) = (-dm(1, 0) * m(0, 0) + m(1, 0) * dm(0, 0)) / kappa_denominator;
  }
  return jacobian;
}

Eigen::Vector3d OmegaPhiKappaSigmas(const Eigen::Quaterniond& cam_from_world,
                                    const Eigen::Matrix3d& rotation_covariance) {
  const Eigen::Matrix3d jacobian = OmegaPhiKappaJacobian(cam_from_world);
  if (!jacobian.allFinite())
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  return (jacobian * rotation_covariance * jacobian.transpose())
      .diagonal()
      .cwiseMax(0.0)
      .cwiseSqrt();
}

}  // namespace rtcal::camera
