#pragma once

// The least-squares plane through a point set (the rim of a dish, or a shallow dish itself): its
// centroid and a right-handed frame whose third axis is the plane normal, from the principal axes
// of the centred points. Shared by the rim's construction axes and the paraboloid's start.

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

/// Throws `GeometryError` with `collinear_message` when the points lie on a line (the second
/// principal spread below 1e-7 of the first). The axes are the eigenvectors of the centred scatter
/// matrix, summed in one pass (the SVD of the n × 3 matrix of centred points gives the same axes
/// and costs a copy of every point).
inline PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points,
                         const std::string& collinear_message) {
  PlaneFit fit;
  for (const auto& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    scatter.selfadjointView<Eigen::Lower>().rankUpdate(Eigen::Vector3d(p - fit.centroid));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);  // lower triangle
  const Eigen::Vector3d& spread = eigen.eigenvalues();                  // ascending
  if (!(spread[1] > 1e-14 * spread[2])) throw GeometryError(collinear_message);
  fit.frame << eigen.eigenvectors().col(2), eigen.eigenvectors().col(1),
      eigen.eigenvectors().col(0);
  if (fit.frame.determinant() < 0) fit.frame.col(1) = -fit.frame.col(1);
  return fit;
}

}  // namespace rtcal::surface::internal
