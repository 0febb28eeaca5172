#pragma once

// rtcal's own Levenberg–Marquardt minimiser, iterating on the reduced normal equations
// (normal_equations.h) with a dense Schur complement.
//
// Why rtcal does not hand every adjustment to ceres::Solve: Ceres' solver cannot share its
// eliminated system with rtcal's rank analysis and covariance. The rank check at the start values
// assembles S anyway; here that evaluation is the first iteration's, and each iteration reuses
// the one Jacobian pass for S, the gradient and the damping, without Ceres' per-solve program
// preprocessing. The algorithm and its tests are Ceres' own (2.1: trust_region_minimizer.cc,
// levenberg_marquardt_strategy.cc), so that the tolerances mean what ceres::Solver::Options says:
//
//   step        (N + D/μ) δ = −g, D = diag(N) clamped to [1e-6, 1e32] in the coordinates Jacobi-
//               scaled at the start (c_i = 1 / (1 + √N_ii)), as Ceres' LM strategy does;
//   radius μ    1e4 at the start; after an accepted step (gain ρ > 1e-3)
//               μ ← min(1e16, μ / max(1/3, 1 − (2ρ − 1)³)), ν ← 2; after a rejected one μ ← μ/ν,
//               ν ← 2ν;
//   convergence gradient: max |x − x ⊞ (−g)| ≤ gradient_tolerance (at every accepted point);
//               function: |Δcost| ≤ function_tolerance · cost; parameter: ‖Δx‖ ≤
//               parameter_tolerance · (‖x‖ + parameter_tolerance), ambient coordinates; μ below
//               1e-32. A step that meets the function or parameter test is not taken.
//
// ⊞ is the ceres::Manifold of each parameter block as the equations hold it. No loss function:
// robust adjustments go to ceres::Solve, which applies the loss by Triggs' correction.

#include <functional>
#include <string>

#include <ceres/ceres.h>

#include "rtcal/adjust/result.h"

#include "adjust/normal_equations.h"
#include "adjust/problem_builder.h"

namespace rtcal::adjust::internal {

struct LevenbergMarquardtOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-6;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
};

enum class Termination { kConvergence, kNoConvergence, kUserStop, kFailure };

struct LevenbergMarquardtSummary {
  Termination termination = Termination::kFailure;
  std::string message;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

/// Called with the start (iteration 0) and every iteration after it, accepted or not; returning
/// false stops the minimisation (kUserStop).
using IterationObserver = std::function<bool(const IterationRecord&)>;

/// Minimises ½ vᵀv over the active observations of `equations` from the values `normal` was last
/// evaluated at (its undamped S is left as it was), moving the parameter blocks' values in place
/// to the best point found. `normal` is evaluated again at each accepted point.
LevenbergMarquardtSummary MinimiseLevenbergMarquardt(const AdjustmentModel& model,
                                                     const Equations& equations,
                                                     ReducedNormalEquations* normal,
                                                     const LevenbergMarquardtOptions& options,
                                                     const IterationObserver& observer);

}  // namespace rtcal::adjust::internal
