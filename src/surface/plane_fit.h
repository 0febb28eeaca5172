#pragma once

// The least-squares plane through a point set (the rim of a dish, or a shallow dish itself): its
// centroid and a right-handed frame whose third axis is the plane normal, from the principal axes
// of the centred points. Shared by the rim's construction axes and the paraboloid's start.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rtcal/core/error.h"

#include "chunks.h"

namespace rtcal::surface::internal {

struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  /// Columns: the two in-plane directions of largest spread, then the normal; determinant +1.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

/// Throws `GeometryError` with `collinear_message` when the points lie on a line (the second
/// principal spread below 1e-7 of the first). The axes are the eigenvectors of the centred scatter
/// matrix, summed over the points' chunks on `threads` threads (the SVD of the n × 3 matrix of
/// centred points gives the same axes and costs a copy of every point).
inline PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points,
                         const std::string& collinear_message, int threads = 1) {
  PlaneFit fit;
  const int n = static_cast<int>(points.size());
  fit.centroid = SumOverChunks<Eigen::Vector3d>(n, threads, Eigen::Vector3d::Zero(),
                                                [&](int begin, int end) {
                                                  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
                                                  for (int i = begin; i < end; ++i)
                                                    sum += points[i];
                                                  return sum;
                                                }) /
                 static_cast<double>(n);
  const Eigen::Matrix3d scatter =
      SumOverChunks<Eigen::Matrix3d>(n, threads, Eigen::Matrix3d::Zero(), [&](int begin, int end) {
        Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
        for (int i = begin; i < end; ++i) {
          sum.selfadjointView<Eigen::Lower>().rankUpdate(Eigen::Vector3d(points[i] - fit.centroid));
        }
        return sum;
      });
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);  // lower triangle
  const Eigen::Vector3d& spread = eigen.eigenvalues();                  // ascending
  if (!(spread[1] > 1e-14 * spread[2])) throw GeometryError(collinear_message);
  fit.frame << eigen.eigenvectors().col(2), eigen.eigenvectors().col(1),
      eigen.eigenvectors().col(0);
  if (fit.frame.determinant() < 0) fit.frame.col(1) = -fit.frame.col(1);
  return fit;
}

}  // namespace rtcal::surface::internal
