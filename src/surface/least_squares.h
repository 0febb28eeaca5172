#pragma once

// The least-squares engine of the surface fits (private header): a handful of parameters, up to
// millions of observations (points). Ceres would build a residual block, a cost function and an
// automatic derivative per point and a dense QR of the whole Jacobian — 5 s for one paraboloid fit
// of 10⁶ points; what such a problem needs is one pass over the points per iteration that sums
// the small normal equations, which is what this is: Levenberg–Marquardt on those sums, with
// Cauchy's loss by iterative reweighting, threads over fixed chunks of points (so that the sums,
// and the results, do not depend on the number of threads), and analytic Jacobians supplied by
// the problem.

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "chunks.h"

namespace rtcal::surface::internal {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A fit as the solver sees it: observations with weighted residuals that depend on a few free
// parameters through the problem's own parameterisation.
class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  virtual int Size() const = 0;      // observations
  virtual int Unknowns() const = 0;  // free parameters (directions of a step)
  // Their names, for rank-defect messages.
  virtual std::vector<std::string> ParameterNames() const = 0;
  // What is fitted ("paraboloid") and what to do about a rank defect, for messages.
  virtual std::string What() const = 0;
  virtual std::string RankDefectRemedy() const = 0;
  // Weighted residuals of observations [begin, end) at the current estimate into
  // residuals[0 … end − begin), and, when `jacobian` is not null, their derivatives by the free
  // parameters as rows of Unknowns() values each. Called from several threads at once.
  virtual void Linearise(int begin, int end, double* residuals, double* jacobian) const = 0;
  // The whole estimate as a vector (for saving and restoring it), and setting it back.
  virtual Eigen::VectorXd Parameters() const = 0;
  virtual void SetParameters(const Eigen::VectorXd& parameters) = 0;
  // Moves the estimate by `step` (Unknowns() values); returns false, leaving the estimate
  // unchanged, where the step leaves the model's domain (a focal length ≤ 0).
  virtual bool Plus(const Eigen::VectorXd& step) = 0;
  // Threads for the passes over the observations (≥ 1).
  virtual int Threads() const = 0;
};

// The normal equations of the active observations at an estimate: Σ w j jᵀ, Σ w r j and the cost
// ½ Σ ρ(r²), with w = ρ'(r²) the weight of iteratively reweighted least squares (1 without a
// loss).
struct NormalEquations {
  Eigen::MatrixXd normal;
  Eigen::VectorXd gradient;
  double cost = 0;
  int used = 0;  // active observations

  // Zero sums over `unknowns` parameters.
  static NormalEquations Zero(int unknowns) {
    return {Eigen::MatrixXd::Zero(unknowns, unknowns), Eigen::VectorXd::Zero(unknowns), 0.0, 0};
  }
  // Adds another part's sums (SumOverChunks).
  NormalEquations& operator+=(const NormalEquations& part) {
    normal += part.normal;
    gradient += part.gradient;
    cost += part.cost;
    used += part.used;
    return *this;
  }
};

// What a solve leaves: its iterations, and the normal equations at the estimate it reached (the
// last pass it made), which `Evaluate` turns into the statistics without another pass.
struct SolveOutcome {
  int iterations = 0;
  NormalEquations at_estimate;
};

// The state at an estimate: what the tests and the covariance need. The Jacobian is not kept (at
// 10⁶ observations it was 48 MB written once and read once): each observation's leverage
// jᵀ N⁻¹ j is taken while its rows are at hand.
struct LeastSquaresState {
  std::vector<double> residuals;   // weighted (unit variance × σ0), every observation
  std::vector<double> leverages;   // jᵀ N⁻¹ j of every observation, active or not
  Eigen::MatrixXd cofactor;        // N⁻¹ of the active observations
  double weighted_square_sum = 0;  // over the active observations
  int used = 0;                    // active observations
};

// Relative step (|δ| / |estimate|) at which a solve has converged: exactly, as the statistics
// need the minimum, or well enough for a start (the robust passes before data snooping, whose
// iteratively reweighted steps converge only linearly: the last digits cost most of their
// iterations and only move residuals by a part in 10⁸ of the estimate).
constexpr double kExactStepTolerance = 1e-12;
constexpr double kStartStepTolerance = 1e-8;

// Minimises ½ Σ ρ(r²) over the active observations from the current estimate, which it updates:
// ρ(s) = s, or Cauchy's b² log(1 + s/b²) when cauchy_scale = b > 0 (Ceres' CauchyLoss). Stops
// at a relative step of `step_tolerance`, or where a step's change of the cost is its rounding,
// or after 100 iterations. Throws SolveError naming What() when no finite estimate is reached.
SolveOutcome Solve(LeastSquaresProblem& problem, const std::vector<bool>& active,
                   double cauchy_scale, double step_tolerance = kExactStepTolerance);

// The weighted residual of every observation at the current estimate into `residuals` (one pass,
// no Jacobian).
void Residuals(const LeastSquaresProblem& problem, std::vector<double>* residuals);

// The cofactor matrix of the active observations from `at_estimate` (the normal equations of a
// plain solve, cauchy_scale 0, at the current estimate: what `Solve` returned), then every
// observation's residual and leverage in one pass, into `state` (whose buffers a later call
// reuses). Throws GeometryError naming the undetermined parameters at a rank defect.
void Evaluate(const LeastSquaresProblem& problem, const NormalEquations& at_estimate,
              LeastSquaresState* state);

}  // namespace rtcal::surface::internal
