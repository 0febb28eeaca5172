#pragma once

// The plain-Ceres baseline of the covariance benchmark: the covariance of every object point of an
// rtcal network by `ceres::Covariance` (SPARSE_QR) on a fixed-datum Ceres problem of the same
// network. Benchmark code, not library code: no checks beyond what the timing needs.

#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"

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

// Builds a Ceres problem of `network`'s image points (collinearity model, each camera's free
// parameters free on a subset manifold, poses as angle-axis + translation, points free) and times
// the covariance of all point blocks at the network's start values. The datum: the fully fixed
// control points held constant when the network has any (weighted control, distances and
// theodolite observations are ignored), otherwise the first two images held fixed (12 ≥ 7
// constraints). `num_threads` as Ceres takes it.
CeresCovarianceTiming TimeCeresPointCovariance(const adjust::Network& network, int num_threads);

}  // namespace rtcal::bench
