#pragma once

// The least-squares plane through a point set (the rim of a dish, or a shallow dish itself): its
// centroid and a right-handed frame whose third axis is the plane normal, from the SVD of the
// centred points. Shared by the rim's construction axes and the paraboloid's start.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rtcal/core/error.h"

namespace rtcal::surface::internal {

struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  /// Columns: the two in-plane directions of largest spread, then the normal; determinant +1.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

/// Throws `GeometryError` with `collinear_message` when the points lie on a line.
inline PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points,
                         const std::string& collinear_message) {
  PlaneFit fit;
  for (const auto& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    centred.row(static_cast<Eigen::Index>(i)) = (points[i] - fit.centroid).transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  if (svd.singularValues()[1] <= 1e-9 * svd.singularValues()[0]) {
    throw GeometryError(collinear_message);
  }
  fit.frame = svd.matrixV();
  if (fit.frame.determinant() < 0) fit.frame.col(1) = -fit.frame.col(1);
  return fit;
}

}  // namespace rtcal::surface::internal
