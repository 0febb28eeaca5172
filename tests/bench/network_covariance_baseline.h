#pragma once

// The plain-Ceres baseline of the covariance benchmark: the covariance of every object point of an
// rtcal network by `ceres::Covariance` (SPARSE_QR) on a fixed-datum Ceres problem of the same
// network. Benchmark code, not library code: no checks beyond what the timing needs.

#include "rtcal/adjust/network.h"

namespace rtcal::bench {

struct CeresCovarianceTiming {
  bool ok = false;            ///< ceres::Covariance::Compute succeeded.
  double seconds = 0.0;       ///< Wall time of Compute (the covariance of all point blocks).
  double trace_sum_m2 = 0.0;  ///< Σ over the points of trace(Σ_point), a sanity figure.
  int points = 0;
  int residuals = 0;
};

// Builds a Ceres problem of `network`'s image points (collinearity model, each camera's free
// parameters free on a subset manifold, poses as angle-axis + translation, points free), holds the
// first two images fixed (the datum: 12 ≥ 7 constraints, so no gauge freedom is left) and times
// the covariance of all point blocks at the network's start values. Control, distances and
// theodolite observations are ignored. `num_threads` as Ceres takes it.
CeresCovarianceTiming TimeCeresPointCovariance(const adjust::Network& network, int num_threads);

}  // namespace rtcal::bench
