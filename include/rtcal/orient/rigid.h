#pragma once

/// \file
/// Rigid motions and similarity transforms between frames. Poses follow
/// rtcal/camera/conventions.h: `cam_from_world` maps world points into the camera frame. Lengths
/// in metres (or the model's unit, for model frames of arbitrary scale).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rtcal::orient {

/// A rigid motion b_from_a: point_in_b = rotation · point_in_a + translation.
struct Rigid3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< Unit quaternion.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         ///< In frame b's units.

  /// b_from_a from its rotation and the origin of frame b given in frame a (for cam_from_world:
  /// the projection centre in the world): translation = −R·centre.
  static Rigid3 FromRotationAndCentre(const Eigen::Quaterniond& rotation,
                                      const Eigen::Vector3d& centre_in_a) {
    return {rotation, -(rotation * centre_in_a)};
  }
  /// Maps a point of frame a into frame b.
  Eigen::Vector3d operator*(const Eigen::Vector3d& point_in_a) const {
    return rotation * point_in_a + translation;
  }
  /// The origin of frame b expressed in frame a (for cam_from_world: the projection centre in the
  /// world): −Rᵀ·t.
  Eigen::Vector3d OriginOfBInA() const { return -(rotation.conjugate() * translation); }
  /// a_from_b.
  Rigid3 Inverse() const { return {rotation.conjugate(), OriginOfBInA()}; }
};

/// A similarity (7-parameter, Helmert) transform b_from_a:
/// point_in_b = scale · rotation · point_in_a + translation.
struct Similarity3 {
  double scale = 1.0;                                            ///< Dimensionless, > 0.
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< Unit quaternion.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         ///< In frame b's units.

  Eigen::Vector3d operator*(const Eigen::Vector3d& point_in_a) const {
    return scale * (rotation * point_in_a) + translation;
  }
  /// a_from_b.
  Similarity3 Inverse() const {
    const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
    return {1.0 / scale, inverse_rotation, -(inverse_rotation * translation) / scale};
  }
};

}  // namespace rtcal::orient
