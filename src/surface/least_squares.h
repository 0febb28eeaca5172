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

#include "rtcal/core/parallel.h"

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

// The state at an estimate: what the tests and the covariance need.
struct LeastSquaresState {
  std::vector<double> residuals;   // weighted (unit variance × σ0), every observation
  RowMatrix jacobian;              // weighted Jacobian rows over the free parameters, every one
  Eigen::MatrixXd cofactor;        // N⁻¹ of the active observations
  double weighted_square_sum = 0;  // over the active observations
  int used = 0;                    // active observations
};

// Minimises ½ Σ ρ(r²) over the active observations from the current estimate, which it updates:
// ρ(s) = s, or Cauchy's b² log(1 + s/b²) when cauchy_scale = b > 0 (Ceres' CauchyLoss). Stops
// at a relative cost change of 1e-14 or a relative step of 1e-14, as the surface fits always
// have (their statistics need the exact minimum). Returns the iterations taken; throws
// SolveError naming What() when no finite estimate is reached.
int Solve(LeastSquaresProblem& problem, const std::vector<bool>& active, double cauchy_scale);

// The weighted residual of every observation at the current estimate into `residuals` (one pass,
// no Jacobian).
void Residuals(const LeastSquaresProblem& problem, std::vector<double>* residuals);

// Residuals and Jacobian of every observation at the current estimate, and the cofactor matrix of
// the active ones, into `state` (whose buffers a later call reuses).
void Evaluate(const LeastSquaresProblem& problem, const std::vector<bool>& active,
              LeastSquaresState* state);

// Observations per chunk of a pass.
constexpr int kChunkSize = 4096;

// Runs work(begin, end) → Result over the observations [0, size) in chunks of kChunkSize, on
// `threads` threads, and returns the chunks' results in order, so that a caller summing them in
// that order gets the same bits on any number of threads.
template <typename Result, typename Work>
std::vector<Result> ForEachChunk(int size, int threads, const Work& work) {
  const int chunks = (size + kChunkSize - 1) / kChunkSize;
  std::vector<Result> results(static_cast<std::size_t>(chunks));
  ParallelFor(threads, results.size(), [&](int, std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      const int begin = static_cast<int>(c) * kChunkSize;
      results[c] = work(begin, std::min(size, begin + kChunkSize));
    }
  });
  return results;
}

}  // namespace rtcal::surface::internal
