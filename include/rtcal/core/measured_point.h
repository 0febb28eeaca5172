#pragma once

/// \file
/// A measured 3-D point: what the bundle adjustment hands on and what the surface solvers read.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rtcal {

/// A point with an identifier and, when known, its 3×3 covariance. Position in metres in a
/// right-handed frame (which frame is the container's business: site, model, dish); covariance in
/// square metres in the same frame.
struct MeasuredPoint {
  std::string id;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> covariance_m2;
};

using MeasuredPoints = std::vector<MeasuredPoint>;

}  // namespace rtcal
