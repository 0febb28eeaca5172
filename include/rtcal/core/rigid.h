#pragma once

/// \file
/// Rigid motions and similarity transforms between frames, templated on the scalar so that the
/// same code runs on `double` and on `ceres::Jet` (only Eigen arithmetic is used).
///
/// ## Convention
/// A transform is named for the frames it connects, target first: `b_from_a` maps a point given in
/// frame a to the same point given in frame b. Composition reads right to left and the inner frame
/// names cancel: `c_from_a = c_from_b * b_from_a`. A camera pose is `cam_from_world`, as in
/// rtcal/camera/conventions.h: point_in_cam = R · point_in_world + t, and the projection centre in
/// the world is −Rᵀ·t (`OriginOfBInA`). Lengths are in frame b's units (metres, or the model's unit
/// for model frames of arbitrary scale).
///
///     const rtcal::Rigid3d cam_from_world = rtcal::Rigid3d::FromRotationAndCentre(q, centre);
///     const rtcal::Rigid3d world_from_cam = cam_from_world.Inverse();
///     const Eigen::Vector3d point_in_cam = cam_from_world * point_in_world;
///     // A camera oriented in a model frame, taken into the world through world_from_model:
///     const rtcal::Rigid3d cam_from_world2 = world_from_model.MapPose(cam_from_model);

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rtcal {

/// A rigid motion b_from_a: point_in_b = rotation · point_in_a + translation.
template <typename T>
struct Rigid3 {
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  using Quaternion = Eigen::Quaternion<T>;

  Quaternion rotation = Quaternion::Identity();  ///< Unit quaternion.
  Vector3 translation = Vector3::Zero();         ///< In frame b's units.

  /// b_from_a from its rotation and the origin of frame b given in frame a (for cam_from_world:
  /// the projection centre in the world): translation = −R·centre.
  static Rigid3 FromRotationAndCentre(const Quaternion& rotation, const Vector3& centre_in_a) {
    return {rotation, -(rotation * centre_in_a)};
  }
  /// Maps a point of frame a into frame b.
  Vector3 operator*(const Vector3& point_in_a) const { return rotation * point_in_a + translation; }
  /// c_from_a = (*this = c_from_b) · b_from_a.
  Rigid3 operator*(const Rigid3& b_from_a) const {
    return {rotation * b_from_a.rotation, rotation * b_from_a.translation + translation};
  }
  /// The origin of frame b expressed in frame a (for cam_from_world: the projection centre in the
  /// world): −Rᵀ·t.
  Vector3 OriginOfBInA() const { return -(rotation.conjugate() * translation); }
  /// a_from_b.
  Rigid3 Inverse() const { return {rotation.conjugate(), OriginOfBInA()}; }
  /// The same motion in another scalar type (for example double → ceres::Jet).
  template <typename U>
  Rigid3<U> Cast() const {
    return {rotation.template cast<U>(), translation.template cast<U>()};
  }
};

/// A similarity (7-parameter, Helmert) transform b_from_a:
/// point_in_b = scale · rotation · point_in_a + translation.
template <typename T>
struct Similarity3 {
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  using Quaternion = Eigen::Quaternion<T>;

  T scale = T(1);                                ///< Dimensionless, > 0.
  Quaternion rotation = Quaternion::Identity();  ///< Unit quaternion.
  Vector3 translation = Vector3::Zero();         ///< In frame b's units.

  /// A rigid motion as a similarity of scale 1.
  static Similarity3 FromRigid(const Rigid3<T>& b_from_a) {
    return {T(1), b_from_a.rotation, b_from_a.translation};
  }
  /// Maps a point of frame a into frame b.
  Vector3 operator*(const Vector3& point_in_a) const {
    return scale * (rotation * point_in_a) + translation;
  }
  /// c_from_a = (*this = c_from_b) · b_from_a.
  Similarity3 operator*(const Similarity3& b_from_a) const {
    return {scale * b_from_a.scale, rotation * b_from_a.rotation,
            scale * (rotation * b_from_a.translation) + translation};
  }
  /// a_from_b.
  Similarity3 Inverse() const {
    const Quaternion inverse_rotation = rotation.conjugate();
    return {T(1) / scale, inverse_rotation, -(inverse_rotation * translation) / scale};
  }
  /// The rigid motion between the same origins and axes with frame b re-measured in frame a's
  /// units: point_in_b / scale = rotation · point_in_a + translation / scale. A camera frame has
  /// no scale of its own, so a pose composed through a similarity is taken back to a rigid motion
  /// this way.
  Rigid3<T> Unscaled() const { return {rotation, translation / scale}; }
  /// A camera pose (any rigid frame) c_from_a carried through this similarity b_from_a: the
  /// camera keeps its projection centre and axes relative to the points, and takes no scale.
  /// The same motion as (c_from_a · Inverse()).Unscaled(), computed through the centre so that
  /// it maps exactly as the points do; the rotation is renormalised.
  Rigid3<T> MapPose(const Rigid3<T>& c_from_a) const {
    return Rigid3<T>::FromRotationAndCentre((c_from_a.rotation * rotation.conjugate()).normalized(),
                                            *this * c_from_a.OriginOfBInA());
  }
};

/// c_from_a = c_from_b · b_from_a for a rigid c_from_b and a similarity b_from_a.
template <typename T>
Similarity3<T> operator*(const Rigid3<T>& c_from_b, const Similarity3<T>& b_from_a) {
  return Similarity3<T>::FromRigid(c_from_b) * b_from_a;
}

/// The rotation exp([v]×) of the rotation vector `v` (unit axis × angle in radians, Rodrigues'
/// vector as BAL, OpenCV and rig files give it); the identity for v = 0, not finite where v is
/// not.
inline Eigen::Quaterniond RotationFromVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

using Rigid3d = Rigid3<double>;
using Similarity3d = Similarity3<double>;

}  // namespace rtcal
