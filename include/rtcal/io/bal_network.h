#pragma once

/// \file
/// A BAL problem (bal_file.h) as an rtcal network, and the adjusted network back as a BAL problem:
/// the bridge between the benchmark's file format and rtcal's adjustment. Part of io's formats,
/// not of its file toolkit: it needs the adjust module's network.
///
/// `SolveBalProblem` is the whole round (convert, adjust, convert back) as `rtcal_ba bal` and the
/// benchmark (tests/bench/adjust_bench.cc) run it; `ToNetwork` and `FromAdjustment` are its
/// halves, for a caller that adjusts the network its own way.

#include <vector>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/options.h"
#include "rtcal/adjust/result.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/io/bal_file.h"

namespace rtcal::io {

/// A BAL problem as an rtcal network, and how the two correspond.
struct BalNetwork {
  adjust::Network network;
  /// Observations left out because their point lies behind (or in the plane of) their camera,
  /// P.z ≥ 0; rtcal's collinearity model has no projection for them.
  int dropped_behind_camera = 0;
  /// Points left out because fewer than two observations in front of a camera remained (an
  /// adjustment could not determine them); their remaining observations are left out too and
  /// counted here, not in `dropped_behind_camera`.
  int dropped_points = 0;
  int dropped_observations_of_dropped_points = 0;
  /// For each network point, its index in `BalProblem::points`.
  std::vector<int> point_index;
  /// For each network image point, its index in `BalProblem::observations`.
  std::vector<int> observation_index;
};

/// Converts `problem` into an rtcal network:
/// - one `adjust::Camera` ("c0", "c1", … by BAL index) per BAL camera with the collinearity model
///   c = f, K1 = k1/f², K2 = k2/f⁴ and every other parameter 0, free parameters {kC, kK1, kK2};
/// - one `adjust::Image` per BAL camera, id equal to its camera's id, with the pose converted to
///   rtcal's camera frame (z into the scene, y down; rtcal/camera/conventions.h): BAL's frame is
///   rtcal's rotated by 180° about x, M = diag(1, −1, −1), so R' = M·R and t' = M·t;
/// - one `adjust::ObjectPoint` ("p0", "p1", … by BAL index) per point;
/// - one image point per observation in front of its camera, with y negated (rtcal's image y points
///   down) and sigma 1, so that rtcal's cost ½·Σ(v/σ)² is BAL's cost over the same observations.
///
/// Units: the network's "metres" are BAL's units. Image coordinates, the principal distance and
/// the sigmas are in pixels, used as the model's length unit (K1 in px⁻², K2 in px⁻⁴); object
/// coordinates are in the problem's own unit. rtcal's projection then reproduces BAL's exactly
/// (x_rtcal = x_BAL, y_rtcal = −y_BAL) for every point in front of its camera.
///
/// The network has no control: adjust it as a free network (`DatumKind::kInnerConstraints`).
/// Throws `InvalidArgumentError` when a camera's focal length is not > 0 (rtcal's model needs
/// c > 0) or an index is out of range (a problem not from `ReadBalProblem`).
RTCAL_EXPORT BalNetwork ToNetwork(const BalProblem& problem);

/// `problem` with the adjusted cameras and points of `result` (an adjustment of
/// `converted.network`, `converted` = `ToNetwork(problem)`), converted back to BAL's conventions;
/// dropped points keep their values. Observations are unchanged, so `BalCost` of the result is
/// BAL's cost of rtcal's solution (over every observation, the dropped ones included). Throws
/// `InvalidArgumentError` when `result` does not have the network's cameras, images and points.
RTCAL_EXPORT BalProblem FromAdjustment(const BalProblem& problem, const BalNetwork& converted,
                                       const adjust::AdjustmentResult& result);

/// `problem` with only the observations `converted` (= `ToNetwork(problem)`) kept, in their
/// order: the problem the network's adjustment solves, for another solver (plain Ceres in the
/// benchmark) to be given the same one, and for `BalCost` over the observations rtcal adjusted.
/// Throws `InvalidArgumentError` when `converted` names an observation `problem` does not have.
RTCAL_EXPORT BalProblem KeptObservations(const BalProblem& problem, const BalNetwork& converted);

/// How `SolveBalProblem` runs. The tolerances default to Ceres' own (ceres::Solver::Options)
/// rather than rtcal's 1e-12 for a photogrammetric network's statistics: at 1e-12 plain Ceres runs
/// problem-49-7776 into the 100-iteration limit for a final cost lower in the 6th digit. Ceres'
/// bundle_adjuster example runs at function and gradient tolerance 1e-16, parameter tolerance
/// 1e-8, 50 iterations, keeping the last point at the limit (tests/bench/adjust_bench.cc compares
/// so).
struct BalSolveOptions {
  int num_threads = 0;  ///< 0: all hardware threads.
  int max_iterations = 100;
  double function_tolerance = 1e-6;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
  /// At `max_iterations` short of convergence, give the last point reached instead of throwing
  /// (`adjust::AdjustmentOptions::estimates_at_iteration_limit`), as Ceres and its
  /// bundle_adjuster example do: for comparing solvers at equal iterations.
  bool estimates_at_iteration_limit = false;
  /// Dense Schur: rtcal's own Levenberg–Marquardt on the reduced camera system, as the benchmark
  /// compares it; `kAutomatic` chooses by size (options.h), `kSparseSchur` runs ceres::Solve.
  adjust::LinearSolver linear_solver = adjust::LinearSolver::kDenseSchur;
};

/// The adjustment options `SolveBalProblem` uses: a free network (BAL has no control; its
/// 7-parameter gauge removed by inner constraints over all points), `options`' solver, threads and
/// tolerances, and none of what a photogrammetric network gets besides the estimates: no
/// covariance, no data snooping, no variance components, no robust loss (BAL's cost is plain
/// least squares over every observation, and a benchmark times the solve alone).
RTCAL_EXPORT adjust::AdjustmentOptions BalAdjustmentOptions(const BalSolveOptions& options);

/// What `SolveBalProblem` returns. Costs are BAL's, ½·Σ‖predicted − observed‖² in pixels²
/// (`BalCost`).
struct BalSolution {
  /// The problem with rtcal's adjusted cameras and points (`FromAdjustment`); its observations,
  /// and the points the network left out, as given.
  BalProblem adjusted;
  /// Over every observation of the problem, the left-out ones included: `BalCost(problem)` and
  /// `BalCost(adjusted)`, what a reader of the written files computes.
  double initial_cost = 0.0;
  double final_cost = 0.0;
  /// Over the observations the adjustment used (`KeptObservations`): what it minimised, and what
  /// another solver given the same observations is compared on.
  double initial_cost_kept = 0.0;
  double final_cost_kept = 0.0;
  /// The observations the adjustment used, and what `ToNetwork` left out (see `BalNetwork`).
  int kept_observations = 0;
  int dropped_behind_camera = 0;
  int dropped_points = 0;
  int dropped_observations_of_dropped_points = 0;
  /// Levenberg–Marquardt iterations (the solver's records less the start).
  int iterations = 0;
  /// `AdjustBundle`'s wall time: building and checking the problem (rank, datum), then solving;
  /// `solver.solve_seconds` is the minimiser's alone.
  double adjustment_seconds = 0.0;
  /// The adjustment's summary: termination, whether it converged, its own costs (over the kept
  /// observations; ½·Σ(v/σ)² with σ = 1 px, so `BalCost`'s up to rounding), the iterations.
  adjust::SolverSummary solver;
};

/// Solves `problem` with rtcal's bundle adjustment: `ToNetwork`, `AdjustBundle` with
/// `BalAdjustmentOptions(options)` (progress through `reporter`, stage "bundle adjustment"),
/// `FromAdjustment`. Throws what they throw: `InvalidArgumentError` for a problem `ToNetwork`
/// refuses, `SolveError` for a solve that failed or stopped at `max_iterations` short of
/// convergence (it gives no estimates then, unless `estimates_at_iteration_limit`), `GeometryError` (`RankDefectError`) for one the
/// observations leave undetermined beyond the gauge. A solve the reporter cancels returns where
/// it stopped, with `solver.cancelled` set.
RTCAL_EXPORT BalSolution SolveBalProblem(const BalProblem& problem,
                                         const BalSolveOptions& options = {},
                                         const Reporter& reporter = {});

}  // namespace rtcal::io
