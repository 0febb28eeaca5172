#include "adjust/levenberg_marquardt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace rtcal::adjust::internal {
namespace {

using Clock = std::chrono::steady_clock;

// Ceres' defaults (ceres::Solver::Options), which the comparison with ceres::Solve relies on.
constexpr double kInitialRadius = 1e4;
constexpr double kMaxRadius = 1e16;
constexpr double kMinRadius = 1e-32;
constexpr double kMinLmDiagonal = 1e-6;
constexpr double kMaxLmDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr int kMaxConsecutiveInvalidSteps = 5;

/// The variable parameter blocks, their values and the manifolds that move them.
class State {
 public:
  State(const AdjustmentModel& model, const Equations& equations,
        const ReducedNormalEquations& normal) {
    for (std::size_t b = 0; b < model.blocks().size(); ++b) {
      const int tangent = normal.BlockSize(static_cast<int>(b));
      if (tangent == 0) continue;
      blocks_.push_back({model.blocks()[b].data, equations.ambient_sizes[b], tangent,
                         equations.manifolds[b].get(), normal.ReducedOffset(static_cast<int>(b)),
                         normal.EliminatedIndex(static_cast<int>(b)), size_});
      size_ += blocks_.back().ambient;
    }
    x_.resize(static_cast<std::size_t>(size_));
    Save();
  }

  /// Takes the blocks' current values as x.
  void Save() {
    for (const Block& block : blocks_) std::copy_n(block.data, block.ambient, &x_[block.offset]);
  }
  /// Puts x back into the blocks.
  void Restore() const {
    for (const Block& block : blocks_) std::copy_n(&x_[block.offset], block.ambient, block.data);
  }
  double Norm() const { return Eigen::Map<const Eigen::VectorXd>(x_.data(), size_).norm(); }

  /// Writes x ⊞ step into the blocks; returns ‖x ⊞ step − x‖, or NaN when a manifold fails.
  double Move(const TangentStep& step) const {
    double square_sum = 0.0;
    for (const Block& block : blocks_) {
      const double* x = &x_[block.offset];
      if (!Plus(block, x, Segment(block, step), block.data)) return NAN;
      for (int k = 0; k < block.ambient; ++k) square_sum += std::pow(block.data[k] - x[k], 2);
    }
    return std::sqrt(square_sum);
  }

  /// max |x − x ⊞ (−g)| over all coordinates, for Ceres' gradient test.
  double ProjectedGradientMaxNorm(const TangentStep& gradient) const {
    double largest = 0.0;
    std::vector<double> moved;
    Eigen::VectorXd negative;
    for (const Block& block : blocks_) {
      const double* x = &x_[block.offset];
      negative = -Eigen::Map<const Eigen::VectorXd>(Segment(block, gradient), block.tangent);
      moved.resize(static_cast<std::size_t>(block.ambient));
      if (!Plus(block, x, negative.data(), moved.data())) return INFINITY;
      for (int k = 0; k < block.ambient; ++k)
        largest = std::max(largest, std::abs(moved[k] - x[k]));
    }
    return largest;
  }

 private:
  struct Block {
    double* data;
    int ambient;
    int tangent;
    const ceres::Manifold* manifold;  // null: Euclidean
    int reduced_offset;               // or −1
    int eliminated_index;             // or −1
    int offset;                       // in x
  };

  static const double* Segment(const Block& block, const TangentStep& step) {
    return block.reduced_offset >= 0
               ? step.reduced.data() + block.reduced_offset
               : step.eliminated[static_cast<std::size_t>(block.eliminated_index)].data();
  }

  static bool Plus(const Block& block, const double* x, const double* delta, double* result) {
    if (block.manifold != nullptr) return block.manifold->Plus(x, delta, result);
    for (int k = 0; k < block.ambient; ++k) result[k] = x[k] + delta[k];
    return true;
  }

  std::vector<Block> blocks_;
  int size_ = 0;
  std::vector<double> x_;
};

/// The gradient Jᵀv of the last evaluation in the layout of a step.
TangentStep Gradient(const ReducedNormalEquations& normal) {
  TangentStep gradient;
  gradient.reduced = normal.reduced_gradient();
  for (const EliminatedPoint& point : normal.eliminated()) {
    gradient.eliminated.push_back(point.gradient);
  }
  return gradient;
}

/// diag(N) of the last evaluation, in the layout of a step.
TangentStep NormalDiagonal(const ReducedNormalEquations& normal) {
  TangentStep diagonal;
  diagonal.reduced = normal.unreduced_diagonal();
  for (const EliminatedPoint& point : normal.eliminated()) {
    diagonal.eliminated.push_back(point.v.diagonal());
  }
  return diagonal;
}

/// Applies `f(value, scale)` to every coordinate of `step`, with the matching `scales`.
template <typename F>
void ForEachCoordinate(TangentStep* step, const TangentStep& scales, const F& f) {
  for (Eigen::Index i = 0; i < step->reduced.size(); ++i) {
    step->reduced(i) = f(step->reduced(i), scales.reduced(i));
  }
  for (std::size_t p = 0; p < step->eliminated.size(); ++p) {
    for (Eigen::Index i = 0; i < step->eliminated[p].size(); ++i) {
      step->eliminated[p](i) = f(step->eliminated[p](i), scales.eliminated[p](i));
    }
  }
}

double Dot(const TangentStep& a, const TangentStep& b) {
  double sum = a.reduced.dot(b.reduced);
  for (std::size_t p = 0; p < a.eliminated.size(); ++p) sum += a.eliminated[p].dot(b.eliminated[p]);
  return sum;
}

/// Σ d_i δ_i².
double WeightedSquare(const TangentStep& d, const TangentStep& step) {
  double sum = d.reduced.dot(step.reduced.cwiseAbs2());
  for (std::size_t p = 0; p < d.eliminated.size(); ++p) {
    sum += d.eliminated[p].dot(step.eliminated[p].cwiseAbs2());
  }
  return sum;
}

/// The iteration loop and its state; one object per minimisation.
class Minimiser {
 public:
  Minimiser(const AdjustmentModel& model, const Equations& equations,
            ReducedNormalEquations* normal, const LevenbergMarquardtOptions& options,
            const IterationObserver& observer)
      : normal_(*normal),
        options_(options),
        observer_(observer),
        state_(model, equations, *normal) {
    double residuals = 0.0;
    for (std::size_t k = 0; k < equations.costs.size(); ++k) {
      if (equations.Active(k)) residuals += model.observations()[k].size;
    }
    cost_rounding_ = std::sqrt(residuals) * std::numeric_limits<double>::epsilon();
  }

  LevenbergMarquardtSummary Run();

 private:
  /// Takes the evaluation in normal_ as the current point: cost, gradient, gradient test.
  void TakeEvaluation();
  bool Report(int iteration, double step_norm);
  TangentStep Damping() const;
  bool Stop(Termination termination, std::string message) {
    summary_.termination = termination;
    summary_.message = std::move(message);
    return true;
  }
  /// The tests Ceres makes after every iteration; true when one of them ends the minimisation.
  bool Finished(int iteration);
  /// One iteration after the start: solve, try the step, take or reject it; true when the
  /// minimisation ends here (`step_norm` receives the step's length).
  bool Iterate(double* step_norm);
  /// Moves the blocks by `step` (`step_norm` receives its length); true, having stopped the
  /// minimisation, when that length is below the parameter tolerance. The caller restores the
  /// blocks unless the step is taken.
  bool MoveWithinParameterTolerance(const TangentStep& step, double* step_norm);
  /// The trust region after a rejected or invalid step.
  void Shrink();

  ReducedNormalEquations& normal_;
  const LevenbergMarquardtOptions& options_;
  const IterationObserver& observer_;
  State state_;
  LevenbergMarquardtSummary summary_;
  Clock::time_point start_ = Clock::now();
  double cost_ = 0.0;
  double gradient_max_norm_ = 0.0;
  bool successful_ = true;
  TangentStep gradient_;
  TangentStep jacobi_scaling_;  // c_i = 1 / (1 + √N_ii) at the start
  double radius_ = kInitialRadius;
  double decrease_factor_ = 2.0;
  int invalid_steps_ = 0;  // consecutive
  /// The relative rounding of a cost summed over m squares, about √m ε: a predicted decrease
  /// below cost_rounding_ × cost cannot be told from the rounding of the cost it is judged by.
  double cost_rounding_ = 0.0;
};

void Minimiser::TakeEvaluation() {
  state_.Save();
  cost_ = normal_.cost();
  gradient_ = Gradient(normal_);
  gradient_max_norm_ = state_.ProjectedGradientMaxNorm(gradient_);
}

bool Minimiser::Report(int iteration, double step_norm) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  return observer_({iteration, cost_, step_norm, seconds});
}

TangentStep Minimiser::Damping() const {
  TangentStep damping = NormalDiagonal(normal_);
  const double radius = radius_;
  ForEachCoordinate(&damping, jacobi_scaling_, [radius](double n, double c) {
    return std::clamp(n * c * c, kMinLmDiagonal, kMaxLmDiagonal) / (c * c) / radius;
  });
  return damping;
}

bool Minimiser::Finished(int iteration) {
  if (iteration >= options_.max_iterations) {
    return Stop(
        Termination::kNoConvergence,
        fmt::format("Maximum number of iterations reached. Number of iterations: {}.", iteration));
  }
  if (successful_ && gradient_max_norm_ <= options_.gradient_tolerance) {
    return Stop(Termination::kConvergence,
                fmt::format("Gradient tolerance reached. Gradient max norm: {:e} <= {:e}",
                            gradient_max_norm_, options_.gradient_tolerance));
  }
  if (radius_ <= kMinRadius) {
    return Stop(
        Termination::kConvergence,
        fmt::format("Minimum trust region radius reached. Trust region radius: {:e} <= {:e}",
                    radius_, kMinRadius));
  }
  return false;
}

bool Minimiser::MoveWithinParameterTolerance(const TangentStep& step, double* step_norm) {
  const double x_norm = state_.Norm();
  *step_norm = state_.Move(step);
  if (!(*step_norm <= options_.parameter_tolerance * (x_norm + options_.parameter_tolerance))) {
    return false;
  }
  return Stop(Termination::kConvergence,
              fmt::format("Parameter tolerance reached. Relative step_norm: {:e} <= {:e}.",
                          *step_norm / (x_norm + options_.parameter_tolerance),
                          options_.parameter_tolerance));
}

void Minimiser::Shrink() {
  radius_ /= decrease_factor_;
  decrease_factor_ *= 2.0;
}

bool Minimiser::Iterate(double* step_norm) {
  const TangentStep damping = Damping();
  TangentStep step;
  const bool solved = normal_.SolveDamped(damping, &step);
  // The decrease the linearised model predicts, ½ (−gᵀδ + δᵀDδ) for the exact solution of
  // (N + D) δ = −g.
  const double model_decrease =
      solved ? 0.5 * (-Dot(gradient_, step) + WeightedSquare(damping, step)) : 0.0;
  if (!(model_decrease > 0.0)) {
    // A step below the parameter tolerance ends the minimisation whatever the sign of its
    // predicted decrease: at the optimum that decrease is rounding noise (−gᵀδ with g ≈ 0), where
    // Ceres, testing the step's length only for valid steps, shrinks its region without moving.
    // (The step is not taken; the iteration reports no step, as before.)
    if (solved && MoveWithinParameterTolerance(step, step_norm)) return true;
    state_.Restore();
    *step_norm = 0.0;
    // Ceres' invalid step: shrink the region and try again, a few times at most.
    successful_ = false;
    Shrink();
    return ++invalid_steps_ >= kMaxConsecutiveInvalidSteps &&
           Stop(Termination::kFailure,
                fmt::format("Number of consecutive invalid steps more than {}", invalid_steps_));
  }
  invalid_steps_ = 0;
  if (MoveWithinParameterTolerance(step, step_norm)) return true;
  // After a taken step the next is mostly taken too: its point is then evaluated in full at once,
  // the Jacobians with the cost, and the last evaluation kept for a rejection. After a rejected
  // one only the cost is evaluated first, as Ceres does, and the Jacobians once it is taken.
  const bool trial = successful_ && normal_.CanEvaluateTrial();
  double candidate_cost = std::numeric_limits<double>::max();
  const bool evaluated =
      std::isfinite(*step_norm) &&
      (trial ? normal_.EvaluateTrial(&candidate_cost) : normal_.EvaluateCost(&candidate_cost));
  if (!evaluated) candidate_cost = std::numeric_limits<double>::max();
  const bool trial_evaluated = trial && evaluated;
  const double cost_change = cost_ - candidate_cost;
  if (std::abs(cost_change) <= options_.function_tolerance * cost_) {
    if (trial_evaluated) normal_.DiscardTrial();
    return Stop(Termination::kConvergence,
                fmt::format("Function tolerance reached. |cost_change|/cost: {:e} <= {:e}",
                            std::abs(cost_change) / cost_, options_.function_tolerance));
  }
  const double gain = cost_change / model_decrease;
  successful_ = gain > kMinRelativeDecrease;
  if (successful_) {
    if (!trial_evaluated) normal_.Evaluate(false);
    TakeEvaluation();
    radius_ =
        std::min(kMaxRadius, radius_ / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3)));
    decrease_factor_ = 2.0;
  } else {
    if (trial_evaluated) normal_.DiscardTrial();
    state_.Restore();
    // Rejected because the cost rose by its own rounding: the model predicts less decrease than
    // the cost can resolve, so no later step can be judged either. Ceres goes on shrinking the
    // region step after step without moving (six iterations on the shrunk Ladybug problem at
    // function tolerance 1e-16); this is MINPACK's "no further reduction is possible".
    if (model_decrease <= cost_rounding_ * cost_) {
      return Stop(Termination::kConvergence,
                  fmt::format("Cost rounding reached. Predicted decrease: {:e} <= {:e} (√m·ε·cost)",
                              model_decrease, cost_rounding_ * cost_));
    }
    Shrink();
  }
  return false;
}

LevenbergMarquardtSummary Minimiser::Run() {
  TakeEvaluation();
  summary_.initial_cost = cost_;
  jacobi_scaling_ = NormalDiagonal(normal_);
  ForEachCoordinate(&jacobi_scaling_, jacobi_scaling_,
                    [](double n, double) { return 1.0 / (1.0 + std::sqrt(n)); });
  // Iteration 0 is the start; every later one is reported whether its step was taken or not.
  for (int iteration = 0;; ++iteration) {
    double step_norm = 0.0;
    if (iteration > 0 && Iterate(&step_norm)) break;
    if (!Report(iteration, step_norm)) {
      Stop(Termination::kUserStop, "Cancelled by the progress callback.");
      break;
    }
    if (Finished(iteration)) break;
  }
  // A step that ended the minimisation by the function or parameter test is not taken.
  state_.Restore();
  summary_.final_cost = cost_;
  return summary_;
}

}  // namespace

LevenbergMarquardtSummary MinimiseLevenbergMarquardt(const AdjustmentModel& model,
                                                     const Equations& equations,
                                                     ReducedNormalEquations* normal,
                                                     const LevenbergMarquardtOptions& options,
                                                     const IterationObserver& observer) {
  Minimiser minimiser(model, equations, normal, options, observer);
  return minimiser.Run();
}

}  // namespace rtcal::adjust::internal
