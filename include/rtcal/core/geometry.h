#pragma once

/// \file
/// Small geometry every module shares: the cross-product matrix, the point nearest to a bundle of
/// rays, and azimuth/elevation of a direction in a local level frame. Frames and poses:
/// rtcal/core/rigid.h.
///
/// ## Azimuth and elevation (the one convention of the library)
/// In a local level frame x east, y north, z up (a site's east-north-up frame, a station's level
/// frame): azimuth from north (+y) positive towards east (+x), clockwise seen from above, radians
/// in (−π, π] (atan2's range: continuous through north, where tracks cross most often); elevation
/// above the horizontal plane, radians in [−π/2, π/2]. A vertical direction has no azimuth; it is
/// reported as 0. Files and reports that show azimuths in [0°, 360°) convert when they write.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/units.h"
#include "rtcal/export.h"

namespace rtcal {

/// The cross-product matrix [a]×: Skew(a) · b = a × b. Works with `ceres::Jet`.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> Skew(const Eigen::MatrixBase<Derived>& a) {
  using T = typename Derived::Scalar;
  Eigen::Matrix<T, 3, 3> s;
  s << T(0), -a.z(), a.y(), a.z(), T(0), -a.x(), -a.y(), a.x(), T(0);
  return s;
}

/// The point with the least sum of squared distances to the rays origin_k + λ·direction_k (unit
/// directions), the solution of Σ (I − d·dᵀ)(X − origin) = 0. No sign of λ is imposed: callers
/// that need the point in front of every ray check it. Throws `GeometryError` for fewer than two
/// rays or rays so close to parallel (or not finite) that the point is undetermined.
RTCAL_EXPORT Eigen::Vector3d NearestPointToRays(const std::vector<Eigen::Vector3d>& origins,
                                                const std::vector<Eigen::Vector3d>& directions);

/// The rotation cam_from_world of a camera at `centre` looking at `target` (camera z along the
/// view): image x horizontal (perpendicular to world z) and y downward, as
/// rtcal/camera/conventions.h has them; looking straight up or down, image x along ±world x.
RTCAL_EXPORT Eigen::Matrix3d CamFromWorldLookingAt(const Eigen::Vector3d& centre,
                                                   const Eigen::Vector3d& target);

/// The largest angle between any two of `directions` (unit vectors), radians in [0, π]: the
/// intersection geometry's strength. 0 for fewer than two.
RTCAL_EXPORT double LargestAngleBetween(const std::vector<Eigen::Vector3d>& directions);

/// The mean of `points` (at least one).
inline Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  return mean / static_cast<double>(points.size());
}

/// Σ (p − c)(p − c)ᵀ over `points` about their centroid c: its eigenvectors are their principal
/// axes.
inline Eigen::Matrix3d ScatterAboutCentroid(const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Vector3d mean = Centroid(points);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  return scatter;
}

/// (azimuth, elevation) of `direction_in_local` (any length > 0), radians, in the convention of
/// this file's comment.
inline Eigen::Vector2d AzimuthElevationOf(const Eigen::Vector3d& direction_in_local) {
  const Eigen::Vector3d& d = direction_in_local;
  const double horizontal = std::hypot(d.x(), d.y());
  return {horizontal > 0.0 ? std::atan2(d.x(), d.y()) : 0.0, std::atan2(d.z(), horizontal)};
}

/// ∂(azimuth, elevation)/∂direction at `direction_in_local` (any length; singular at the zenith
/// and nadir, which callers exclude).
inline Eigen::Matrix<double, 2, 3> AzimuthElevationJacobian(
    const Eigen::Vector3d& direction_in_local) {
  const Eigen::Vector3d& d = direction_in_local;
  const double h2 = d.x() * d.x() + d.y() * d.y();
  const double h = std::sqrt(h2);
  const double r2 = h2 + d.z() * d.z();
  Eigen::Matrix<double, 2, 3> j;
  j << d.y() / h2, -d.x() / h2, 0.0,  //
      -d.x() * d.z() / (r2 * h), -d.y() * d.z() / (r2 * h), h / r2;
  return j;
}

/// An angle (or angle difference) reduced to (−π, π].
inline double WrappedAngle(double angle_rad) { return std::remainder(angle_rad, 2.0 * kPi); }

/// The unit vector in the local level frame of an (azimuth, elevation) in radians.
inline Eigen::Vector3d DirectionOfAzimuthElevation(const Eigen::Vector2d& azimuth_elevation) {
  const double ce = std::cos(azimuth_elevation.y());
  return {ce * std::sin(azimuth_elevation.x()), ce * std::cos(azimuth_elevation.x()),
          std::sin(azimuth_elevation.y())};
}

}  // namespace rtcal
