#pragma once

// Data snooping shared by the surface fits (private header): a robust start, then Baarda's
// iterative data snooping with Pope's studentised residuals, with re-admission of set-aside points
// that fit the final solution.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"

namespace rtcal::surface::internal {

// The state after one least-squares solve over the active observations.
struct LeastSquaresState {
  std::vector<double> residuals;      // weighted (unit variance × σ0), every observation
  std::vector<Eigen::VectorXd> rows;  // weighted Jacobian rows over the free parameters
  Eigen::MatrixXd cofactor;           // N⁻¹ over the free parameters
  double weighted_square_sum = 0;     // over the active observations
  int used = 0;                       // active observations
};

// What data snooping needs from a fit.
class SnoopableProblem {
 public:
  virtual ~SnoopableProblem() = default;
  virtual int Size() const = 0;
  virtual int Unknowns() const = 0;
  // The observation's name for messages (a point id).
  virtual std::string Name(int observation) const = 0;
  // Called before each solve: recompute weights from the current estimate.
  virtual void UpdateWeights() {}
  // Solves over the active observations (Cauchy loss of that scale when > 0, else plain least
  // squares) starting from the current estimate, which it updates; returns the solver's
  // iterations.
  virtual int Solve(const std::vector<bool>& active, double cauchy_scale) = 0;
  // Residuals and cofactor at the current estimate, without solving.
  virtual LeastSquaresState Evaluate(const std::vector<bool>& active) const = 0;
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
  double critical_value = 0;        // two-sided Student t at α with redundancy − 1 dof
  int redundancy_total = 0;
  int iterations = 0;
  bool cancelled = false;  // the reporter asked to stop: the last round's solution, unfinished
};

// N⁻¹ of symmetric positive-definite normal equations, equilibrated first so that the rank test
// does not depend on units. Throws GeometryError naming the parameters (`names`, one per row) that
// a rank defect leaves undetermined, with `remedy` appended.
Eigen::MatrixXd InvertNormalEquations(const Eigen::MatrixXd& normal,
                                      const std::vector<std::string>& names,
                                      const std::string& what, const std::string& remedy);

// The state at the current estimate: `evaluate(i, &residual, &row)` gives observation i's weighted
// residual and Jacobian row (`names.size()` free parameters); the normal equations of the active
// ones are inverted by InvertNormalEquations with `names`, `what` and `remedy`.
template <typename EvaluateObservation>
LeastSquaresState EvaluateObservations(const std::vector<bool>& active,
                                       const std::vector<std::string>& names,
                                       const std::string& what, const std::string& remedy,
                                       EvaluateObservation evaluate) {
  const Eigen::Index unknowns = static_cast<Eigen::Index>(names.size());
  LeastSquaresState s;
  s.residuals.assign(active.size(), 0.0);
  s.rows.assign(active.size(), Eigen::VectorXd::Zero(unknowns));
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
  for (std::size_t i = 0; i < active.size(); ++i) {
    evaluate(static_cast<int>(i), &s.residuals[i], &s.rows[i]);
    if (!active[i]) continue;
    normal.noalias() += s.rows[i] * s.rows[i].transpose();
    s.weighted_square_sum += s.residuals[i] * s.residuals[i];
    ++s.used;
  }
  s.cofactor = InvertNormalEquations(normal, names, what, remedy);
  return s;
}

// Throws InvalidArgumentError unless the data-snooping significance `alpha` is in [0, 1).
void CheckSnoopingAlpha(double alpha);

// Throws InvalidArgumentError naming the first point with a non-finite coordinate.
void CheckPositionsFinite(const MeasuredPoints& points);

// alpha = 0: one plain least-squares solve, no tests. max_blunders < 0: a quarter of the points.
SnoopingOutcome RunDataSnooping(SnoopableProblem& problem, double alpha, int max_blunders,
                                const Reporter& reporter, const std::string& stage);

}  // namespace rtcal::surface::internal
