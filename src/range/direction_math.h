#pragma once

// Azimuth and elevation of a direction in a local level frame (east-north-up) and their first
// derivatives; the one place the intersection, the interpolation, the evaluation and the
// simulator take them from.

#include <cmath>

#include <Eigen/Core>

#include "rtcal/core/units.h"

namespace rtcal::range {

// (azimuth from north towards east in (−π, π], elevation) of `d` (any length > 0).
inline Eigen::Vector2d AzimuthElevationOf(const Eigen::Vector3d& d) {
  return {std::atan2(d.x(), d.y()), std::atan2(d.z(), std::hypot(d.x(), d.y()))};
}

// ∂(azimuth, elevation)/∂d at `d` (any length; singular at the zenith, which callers exclude).
inline Eigen::Matrix<double, 2, 3> AzimuthElevationJacobian(const Eigen::Vector3d& d) {
  const double h2 = d.x() * d.x() + d.y() * d.y();
  const double h = std::sqrt(h2);
  const double r2 = h2 + d.z() * d.z();
  Eigen::Matrix<double, 2, 3> j;
  j << d.y() / h2, -d.x() / h2, 0.0,  //
      -d.x() * d.z() / (r2 * h), -d.y() * d.z() / (r2 * h), h / r2;
  return j;
}

// The unit vector of an azimuth and elevation.
inline Eigen::Vector3d DirectionOf(const Eigen::Vector2d& azimuth_elevation) {
  const double ce = std::cos(azimuth_elevation.y());
  return {ce * std::sin(azimuth_elevation.x()), ce * std::cos(azimuth_elevation.x()),
          std::sin(azimuth_elevation.y())};
}

// An angle difference reduced to (−π, π].
inline double WrappedAngle(double angle_rad) { return std::remainder(angle_rad, 2.0 * kPi); }

// The skew matrix [v]× with [v]× w = v × w.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace rtcal::range
