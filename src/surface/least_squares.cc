#include "least_squares.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"

namespace rtcal::surface::internal {
namespace {

// Relative change of the cost below which it does not resolve a step (its rounding error, summed
// over up to millions of observations, is about 1e-14).
constexpr double kCostResolution = 1e-13;
// Iterations (accepted or not) of one solve; Ceres' bound for the surface fits was the same.
constexpr int kMaxIterations = 100;

// Rows a pass linearises at a time: its buffers stay on the stack (a heap buffer per chunk costs
// page faults, a fresh mapping each time, more than the arithmetic).
constexpr int kBlockRows = 128;
constexpr int kMaxUnknowns = 10;

// Adds Σ w j jᵀ, Σ w r j and ½ Σ ρ(r²) of the active observations [begin, end) to `sums`, with
// the weights of Cauchy's loss of scale² b2 (none when 0).
void AccumulateRange(const LeastSquaresProblem& problem, const std::vector<bool>& active, double b2,
                     int begin, int end, NormalEquations* sums) {
  const int unknowns = problem.Unknowns();
  double residuals[kBlockRows];
  double jacobian[kBlockRows * kMaxUnknowns];
  for (int first = begin; first < end; first += kBlockRows) {
    const int rows = std::min(kBlockRows, end - first);
    problem.Linearise(first, first + rows, residuals, jacobian);
    for (int k = 0; k < rows; ++k) {
      double* row = jacobian + k * unknowns;
      if (!active[static_cast<std::size_t>(first + k)]) {
        residuals[k] = 0;
        std::fill(row, row + unknowns, 0.0);
        continue;
      }
      const double r2 = residuals[k] * residuals[k];
      if (b2 > 0) {
        sums->cost += 0.5 * b2 * std::log1p(r2 / b2);
        const double root_weight = 1 / std::sqrt(1 + r2 / b2);
        residuals[k] *= root_weight;
        for (int a = 0; a < unknowns; ++a) row[a] *= root_weight;
      } else {
        sums->cost += 0.5 * r2;
      }
      ++sums->used;
    }
    const Eigen::Map<const RowMatrix> block(jacobian, rows, unknowns);
    sums->normal.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
    sums->gradient.noalias() +=
        block.transpose() * Eigen::Map<const Eigen::VectorXd>(residuals, rows);
  }
}

void CheckUnknowns(const LeastSquaresProblem& problem) {
  if (problem.Unknowns() > kMaxUnknowns) {
    throw InternalError(fmt::format("{} fit: {} parameters, more than the surface solver's {}",
                                    problem.What(), problem.Unknowns(), kMaxUnknowns));
  }
}

// The normal equations of one pass over every chunk, summed in chunk order.
NormalEquations SumNormalEquations(const LeastSquaresProblem& problem,
                                   const std::vector<bool>& active, double cauchy_scale) {
  CheckUnknowns(problem);
  const int unknowns = problem.Unknowns();
  const double b2 = cauchy_scale * cauchy_scale;
  NormalEquations sum = SumOverChunks(problem.Size(), problem.Threads(),
                                      NormalEquations::Zero(unknowns), [&](int begin, int end) {
                                        NormalEquations part = NormalEquations::Zero(unknowns);
                                        AccumulateRange(problem, active, b2, begin, end, &part);
                                        return part;
                                      });
  sum.normal.triangularView<Eigen::StrictlyUpper>() = sum.normal.transpose();
  return sum;
}

// N⁻¹ of symmetric positive-definite normal equations, equilibrated first so that the rank test
// does not depend on units. Throws GeometryError naming the parameters (`names`, one per row) that
// a rank defect leaves undetermined, with `remedy` appended.
Eigen::MatrixXd InvertNormalEquations(const Eigen::MatrixXd& normal,
                                      const std::vector<std::string>& names,
                                      const std::string& what, const std::string& remedy) {
  const Eigen::VectorXd scale = normal.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scale.asDiagonal() * normal *
                                                             scale.asDiagonal());
  const Eigen::VectorXd& values = eigen.eigenvalues();
  if (!(values.minCoeff() > 1e-12 * values.maxCoeff())) {
    std::string undetermined;
    for (Eigen::Index k = 0; k < values.size(); ++k) {
      if (values[k] > 1e-12 * values.maxCoeff()) continue;
      for (Eigen::Index j = 0; j < values.size(); ++j) {
        if (std::abs(eigen.eigenvectors()(j, k)) > 0.1 &&
            undetermined.find(names[j]) == std::string::npos) {
          undetermined += (undetermined.empty() ? "" : ", ") + names[j];
        }
      }
    }
    throw GeometryError(
        fmt::format("{} normal equations have a rank defect: the points do not "
                    "determine {}; {}",
                    what, undetermined, remedy));
  }
  return scale.asDiagonal() * eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
         eigen.eigenvectors().transpose() * scale.asDiagonal();
}

}  // namespace

SolveOutcome Solve(LeastSquaresProblem& problem, const std::vector<bool>& active,
                   double cauchy_scale, double step_tolerance) {
  NormalEquations current = SumNormalEquations(problem, active, cauchy_scale);
  if (!std::isfinite(current.cost) || !current.normal.allFinite()) {
    throw SolveError(
        fmt::format("{} fit failed: the residuals at the start are not finite", problem.What()));
  }
  Eigen::VectorXd estimate = problem.Parameters();
  // Levenberg–Marquardt with Nielsen's damping update; the damping is relative to the diagonal
  // of the normal equations (clamped as Ceres clamps it), so it does not depend on units.
  double damping = 1e-4, growth = 2;
  int iteration = 0;
  while (iteration < kMaxIterations && current.cost > 0 && damping < 1e32) {
    ++iteration;
    Eigen::MatrixXd damped = current.normal;
    damped.diagonal() += damping * current.normal.diagonal().cwiseMax(1e-6).cwiseMin(1e32);
    const Eigen::LDLT<Eigen::MatrixXd> factor(damped);
    const Eigen::VectorXd step = factor.solve(-current.gradient);
    if (factor.info() != Eigen::Success || !step.allFinite()) {
      damping *= growth;
      growth *= 2;
      continue;
    }
    if (step.norm() <= step_tolerance * (estimate.norm() + step_tolerance)) break;
    const double predicted = -(current.gradient.dot(step) + 0.5 * step.dot(current.normal * step));
    NormalEquations next;
    const bool inside = problem.Plus(step);
    if (inside) next = SumNormalEquations(problem, active, cauchy_scale);
    // Near the minimum the cost no longer resolves a step (its change is rounding): a step the
    // linear model says changes nothing measurable is then taken on the model's word. Along a
    // nearly undetermined direction (a shallow dish's tilt against its lateral shift) such steps
    // still move the estimate, and Gauss–Newton converges there only linearly.
    const bool unresolved = predicted <= kCostResolution * current.cost &&
                            next.cost - current.cost <= kCostResolution * current.cost;
    if (!inside || !std::isfinite(next.cost) || !(next.cost < current.cost || unresolved)) {
      if (inside) problem.SetParameters(estimate);
      damping *= growth;
      growth *= 2;
      continue;
    }
    const double gain = predicted > 0 ? (current.cost - next.cost) / predicted : 0.0;
    damping *= unresolved ? 1.0 / 3.0 : std::max(1.0 / 3.0, 1 - std::pow(2 * gain - 1, 3));
    growth = 2;
    current = std::move(next);
    estimate = problem.Parameters();
  }
  // `current` is always the pass at the estimate the problem holds: a rejected step restores it.
  return {iteration, std::move(current)};
}

void Residuals(const LeastSquaresProblem& problem, std::vector<double>* residuals) {
  AssignLarge(*residuals, static_cast<std::size_t>(problem.Size()));
  ForEachChunk<bool>(problem.Size(), problem.Threads(), [&](int begin, int end) {
    problem.Linearise(begin, end, residuals->data() + begin, nullptr);
    return true;
  });
}

void Evaluate(const LeastSquaresProblem& problem, const NormalEquations& at_estimate,
              LeastSquaresState* state) {
  CheckUnknowns(problem);
  state->weighted_square_sum = 2 * at_estimate.cost;
  state->used = at_estimate.used;
  state->cofactor = InvertNormalEquations(at_estimate.normal, problem.ParameterNames(),
                                          problem.What(), problem.RankDefectRemedy());
  const int size = problem.Size();
  const int unknowns = problem.Unknowns();
  AssignLarge(state->residuals, static_cast<std::size_t>(size));
  AssignLarge(state->leverages, static_cast<std::size_t>(size));
  // The cofactor as a fixed-size block, so that the products per row stay on the stack.
  Eigen::Matrix<double, kMaxUnknowns, kMaxUnknowns> cofactor =
      Eigen::Matrix<double, kMaxUnknowns, kMaxUnknowns>::Zero();
  cofactor.topLeftCorner(unknowns, unknowns) = state->cofactor;
  ForEachChunk<bool>(size, problem.Threads(), [&](int begin, int end) {
    double jacobian[kBlockRows * kMaxUnknowns];
    for (int first = begin; first < end; first += kBlockRows) {
      const int rows = std::min(kBlockRows, end - first);
      problem.Linearise(first, first + rows, state->residuals.data() + first, jacobian);
      for (int k = 0; k < rows; ++k) {
        Eigen::Matrix<double, kMaxUnknowns, 1> row = Eigen::Matrix<double, kMaxUnknowns, 1>::Zero();
        std::copy(jacobian + k * unknowns, jacobian + (k + 1) * unknowns, row.data());
        state->leverages[static_cast<std::size_t>(first + k)] = row.dot(cofactor * row);
      }
    }
    return true;
  });
}

}  // namespace rtcal::surface::internal
