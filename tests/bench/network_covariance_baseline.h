#pragma once

// The plain-Ceres baselines of the network benchmarks: an rtcal network as a fixed-datum Ceres
// problem (for ceres::Solve), and the covariance of every object point by `ceres::Covariance`
// (SPARSE_QR) on it. Benchmark code, not library code: no checks beyond what the timing needs.

#include <array>
#include <memory>
#include <set>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "rtcal/adjust/network.h"
#include "rtcal/camera/collinearity_model.h"

namespace rtcal::bench {

struct CeresCovarianceTiming {
  bool ok = false;            ///< ceres::Covariance::Compute succeeded.
  double seconds = 0.0;       ///< Wall time of Compute (the covariance of all point blocks).
  double trace_sum_m2 = 0.0;  ///< Σ over the points of trace(Σ_point), a sanity figure.
  int points = 0;
  int residuals = 0;
  /// Per network point (zero for points outside the problem or held fixed), m².
  std::vector<Eigen::Matrix3d> point_covariance;
};

// `network` as a plain Ceres problem: the image points through the collinearity model by
// automatic differentiation, each camera's free parameters free on a subset manifold, poses as
// angle-axis + translation, points free; the control as rtcal takes it (an axis of σ 0 held at
// its control coordinate, a weighted one a residual, a free one free) and the distances as
// residuals, so that both solve the same problem to the same cost. Without control or distances
// the first two images are held (12 ≥ 7 constraints). Theodolite observations are left out.
class CeresNetworkProblem {
 public:
  explicit CeresNetworkProblem(const adjust::Network& network);
  CeresNetworkProblem(const CeresNetworkProblem&) = delete;
  CeresNetworkProblem& operator=(const CeresNetworkProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  int residuals() const { return residuals_; }
  /// The variable point blocks (to eliminate, or to take the covariance of), in network order.
  std::vector<double*> VariablePoints();
  /// Parallel to network.points; null for points outside the problem.
  const std::vector<double*>& point_blocks() const { return point_blocks_; }
  /// The points to eliminate: the variable ones that no distance links to another (Ceres' Schur
  /// solvers eliminate an independent set, as rtcal keeps linked points in the reduced system).
  std::vector<double*> EliminatedPoints();
  /// The reduced blocks: the linked points, poses and interior parameters in the problem.
  std::vector<double*> ReducedBlocks();

 private:
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<camera::CollinearityModel::ParameterVector> intrinsics_;
  std::vector<std::array<double, 6>> poses_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double*> point_blocks_;
  std::set<const double*> linked_;  ///< Points a distance links.
  int residuals_ = 0;
};

// Times the covariance of all point blocks of CeresNetworkProblem(network) at the network's
// values. `num_threads` as Ceres takes it.
CeresCovarianceTiming TimeCeresPointCovariance(const adjust::Network& network, int num_threads);

}  // namespace rtcal::bench
