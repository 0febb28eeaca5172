#pragma once

/// \file
/// How a bundle adjustment runs: datum, robust loss, solver, data snooping and variance
/// components. Defaults suit a photogrammetric network of up to a few hundred images.

#include <string>
#include <vector>

#include "rtcal/core/significance.h"

namespace rtcal::adjust {

/// How the network's position, orientation and scale are fixed.
enum class DatumKind {
  /// By the control points' fixed or weighted coordinates (and distances for the scale). Too
  /// little control is a rank defect (`RankDefectError`).
  kControl,
  /// By holding the listed point coordinates at their start values (`Datum::fixed_coordinates`),
  /// exactly as many as the datum defect; weighted control and distances still take part.
  kMinimalConstraints,
  /// Free network: the datum defect (7, or 6 when distances give the scale) is removed by inner
  /// constraints over `Datum::inner_constraint_points` (all object points when empty): the
  /// adjusted coordinates of those points keep the centroid, orientation and (when free) the scale
  /// of their start values, and their covariance has minimal trace.
  kInnerConstraints,
};

/// One coordinate held fixed for minimal constraints.
struct FixedCoordinate {
  std::string point_id;
  int axis = 0;  ///< 0: x, 1: y, 2: z.
};

struct Datum {
  DatumKind kind = DatumKind::kControl;
  std::vector<FixedCoordinate> fixed_coordinates;    ///< For kMinimalConstraints.
  std::vector<std::string> inner_constraint_points;  ///< For kInnerConstraints.
};

/// Robust loss on the whitened residuals (Ceres' loss functions). Statistics (σ0, χ², w-tests)
/// are computed without it, from the final solution's residuals; data snooping is the rigorous
/// alternative.
enum class RobustLoss { kNone, kHuber, kCauchy };

/// The linear solver of the normal equations; kAutomatic picks by size and structure: dense
/// Schur up to 100 images, and up to 1000 where the average point is seen by a tenth of the
/// images or more (a convergent network: its reduced camera system is dense anyway); sparse
/// Schur up to 1000 images otherwise; iterative Schur with Schur–Jacobi preconditioning beyond.
/// Dense Schur runs rtcal's own Levenberg–Marquardt on the reduced normal equations it also
/// analyses the rank and computes the covariance with (Ceres' DENSE_SCHUR when a robust loss is
/// set); the others run ceres::Solve. All follow Ceres' definitions of the tolerances below.
enum class LinearSolver { kAutomatic, kDenseSchur, kSparseSchur, kIterativeSchur };

/// How the statistics — rank analysis, covariance, redundancy numbers — hold the reduced camera
/// system S: dense (n_c × n_c: n_c² memory and n_c³ time, fast for convergent networks, whose S is
/// dense anyway, and for any network of a few thousand reduced unknowns), or sparse: a
/// fill-reducing sparse Cholesky factor and the selected inverse on its pattern, which holds every
/// covariance block the statistics read (points, images, cameras, observations), in about the
/// factor's work and memory. kAutomatic: sparse where the solve runs Ceres' sparse or iterative
/// Schur and S has 2,000 unknowns or more (strips and blocks of hundreds of images), dense
/// otherwise. The results agree to rounding (the tests compare the two).
enum class ReducedSystemForm { kAutomatic, kDense, kSparse };

/// What `DataSnoopingOptions::alpha` is the significance level of (core/significance.h): each
/// w-test, or the family of a round's w-tests over the active scalar observations.
using SnoopingLevel = ::rtcal::SnoopingLevel;

/// Baarda's data snooping: w-test of every observation, removal of the worst one beyond the
/// critical value, re-adjustment from the current estimates, until none is left.
struct DataSnoopingOptions {
  bool enabled = false;
  double alpha = 0.001;  ///< Significance level, of each test or of the family (`level`).
  SnoopingLevel level = SnoopingLevel::kPerTest;
  double power = 0.80;  ///< Power of each test, for the minimal detectable blunder.
  int max_removals = 1000;
  /// Observations removed per round before the re-adjustment: 1 is Baarda's procedure; more
  /// (0: no limit) removes, largest |w| first, every observation beyond the critical value whose
  /// |w| is at least 0.3 of the round's largest and that shares no image, point or station with
  /// one removed before it in the round — a blunder raises the w of what shares its
  /// parameters, and those are judged again in the next round. Rounds then number a few, not
  /// the blunders in the network (5 instead of 51 for 50 blunders in tests/bench).
  int max_per_round = 1;
};

struct AdjustmentOptions {
  Datum datum;
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_loss_scale = 3.0;  ///< In units of the observation's sigma.
  LinearSolver linear_solver = LinearSolver::kAutomatic;
  ReducedSystemForm statistics_form = ReducedSystemForm::kAutomatic;
  int num_threads = 0;  ///< 0: all hardware threads.
  int max_iterations = 100;
  double function_tolerance = 1e-12;   ///< Ceres' relative cost change at convergence.
  double parameter_tolerance = 1e-12;  ///< Ceres' relative step at convergence.
  double gradient_tolerance = 1e-14;
  /// Where the iteration limit ends a solve short of convergence, give its last point's estimates
  /// (`SolverSummary::at_iteration_limit` set, `converged` false) with no covariance, statistics,
  /// snooping or variance components, as Ceres does, instead of the `SolveError` of the
  /// convergence contract. For comparing solvers at equal iterations (BAL benchmarks); a
  /// photogrammetric job should never want it, since the estimates are a point on the way.
  bool estimates_at_iteration_limit = false;
  /// Significance level of the global two-sided χ² test of σ0.
  double chi_square_alpha = 0.01;
  DataSnoopingOptions data_snooping;
  /// Estimate one variance factor per observation group (image points per camera, control,
  /// distances, directions, zenith angles) by Förstner's iteration and reweight.
  bool estimate_variance_components = false;
  int max_variance_component_iterations = 10;
  /// Covariance of points, images and cameras (and redundancy numbers, w-tests). Off for raw
  /// speed when only the estimates are wanted.
  bool compute_covariance = true;
  /// Eigenvalues of the Jacobi-scaled reduced normal matrix below this fraction of the largest
  /// count as a rank defect.
  double rank_tolerance = 1e-12;
};

}  // namespace rtcal::adjust
