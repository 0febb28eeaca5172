#pragma once

// Data snooping shared by the surface fits (private header): a robust start, then Baarda's
// iterative data snooping with Pope's studentised residuals, with re-admission of set-aside points
// that fit the final solution.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/significance.h"

#include "least_squares.h"

namespace rtcal::surface::internal {

// What data snooping needs beyond the least-squares problem.
class SnoopableProblem : public LeastSquaresProblem {
 public:
  // The observation's name for messages (a point id).
  virtual std::string Name(int observation) const = 0;
  // Called before each solve: recompute weights from the current estimate.
  virtual void UpdateWeights() {}
  // The estimated √(vᵀPv / r) of a round, for progress, with its unit: a length when the weights
  // are unit (taper only), a factor when they come from the points' covariances.
  virtual std::string DescribeSigma0(double sigma0) const = 0;
};

struct SnoopingOutcome {
  LeastSquaresState state;          // of the final plain least-squares solve
  std::vector<bool> active;         // false for set-aside observations
  std::vector<int> set_aside;       // indices, in the order found
  std::vector<double> test_values;  // studentised (active) or predicted (set aside)
  std::vector<double> redundancy;   // redundancy numbers (0 when set aside)
  double test_alpha = 0;            // of each test: α, or its Šidák share over the observations
  double critical_value = 0;        // two-sided Student t at test_alpha, redundancy − 1 dof
  int redundancy_total = 0;
  int iterations = 0;
  bool cancelled = false;  // the reporter asked to stop: the last round's solution, unfinished

  // √(Σ w v² / redundancy) of the final solve; 0 without redundancy.
  double Sigma0() const {
    return redundancy_total > 0 ? std::sqrt(state.weighted_square_sum / redundancy_total) : 0.0;
  }
};

// Throws InvalidArgumentError unless the data-snooping significance `alpha` is in [0, 1).
void CheckSnoopingAlpha(double alpha);

// Throws InvalidArgumentError naming the first point with a non-finite coordinate.
void CheckPositionsFinite(const MeasuredPoints& points);

// alpha = 0: one plain least-squares solve, no tests; `level` says whether alpha is that of each
// test or of all of a round's (Šidák over every observation, active or set aside: each is
// tested). max_blunders < 0: a quarter of the points.
SnoopingOutcome RunDataSnooping(SnoopableProblem& problem, double alpha, SnoopingLevel level,
                                int max_blunders, const Reporter& reporter,
                                const std::string& stage);

}  // namespace rtcal::surface::internal
