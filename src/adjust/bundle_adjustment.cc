#include "rtcal/adjust/bundle_adjustment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/core/dependency_logging.h"
#include "rtcal/core/enum_name.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/parallel.h"
#include "rtcal/core/statistics.h"

#include "adjust/datum.h"
#include "adjust/levenberg_marquardt.h"
#include "adjust/normal_equations.h"
#include "adjust/problem_builder.h"

namespace rtcal::adjust {
namespace {

using internal::AdjustmentModel;
using internal::BlockCovariance;
using internal::BlockKind;
using internal::Equations;
using internal::ObservationBlock;
using internal::RankAnalysis;
using internal::ReducedForm;
using internal::ReducedNormalEquations;
using Clock = std::chrono::steady_clock;

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string joined;
  for (const std::string& line : lines) joined += "\n  " + line;
  return joined;
}

/// The iteration observer as a Ceres callback.
class CeresProgressCallback final : public ceres::IterationCallback {
 public:
  explicit CeresProgressCallback(const internal::IterationObserver& reporter)
      : reporter_(reporter) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& iteration) override {
    return reporter_({iteration.iteration, iteration.cost, iteration.step_norm,
                      iteration.cumulative_time_in_seconds})
               ? ceres::SOLVER_CONTINUE
               : ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }

 private:
  const internal::IterationObserver& reporter_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(const AdjustmentOptions& options) {
  if (!(options.robust_loss_scale > 0.0) || !std::isfinite(options.robust_loss_scale)) {
    throw InvalidArgumentError("robust_loss_scale", "> 0 and finite",
                               fmt::format("{}", options.robust_loss_scale));
  }
  switch (options.robust_loss) {
    case RobustLoss::kNone:
      return nullptr;
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(options.robust_loss_scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(options.robust_loss_scale);
  }
  return nullptr;
}

/// The linear solver `options` ask for, kAutomatic resolved by the number of images and the
/// share of them the average point is seen in (`images_per_point`, per point).
LinearSolver ChooseLinearSolver(const AdjustmentOptions& options, int images,
                                const std::vector<int>& images_per_point) {
  if (options.linear_solver != LinearSolver::kAutomatic) return options.linear_solver;
  // Dense Schur while the reduced system stays small enough to factorise densely every iteration
  // (100 images: at most 100 × 16 reduced unknowns, a 1600² Cholesky) — and, up to 1000 images,
  // wherever the average point is seen by a tenth of the images or more (a convergent network
  // round an object): its reduced camera system is dense anyway, and a sparse factorisation of
  // it costs more than rtcal's dense one (200 images × 2,000 targets: 11.9 s against 18.2 s, the
  // same final cost). Ceres' iterative Schur was faster still there (8.9 s) but needs many more
  // iterations to meet rtcal's tolerances with self-calibration: a self-calibrating 500-image
  // ring ran into the 100-iteration limit. Strips and blocks of aerial-like overlap go to Ceres'
  // sparse Schur up to 1000 images; iterative Schur beyond.
  if (images <= 100) return LinearSolver::kDenseSchur;
  if (images > 1000) return LinearSolver::kIterativeSchur;
  double seen = 0.0;
  for (const int count : images_per_point) seen += count;
  const double share =
      images_per_point.empty() ? 0.0 : seen / static_cast<double>(images_per_point.size()) / images;
  constexpr double kDenseShare = 0.1;
  return share >= kDenseShare ? LinearSolver::kDenseSchur : LinearSolver::kSparseSchur;
}

int NumThreads(const AdjustmentOptions& options) { return ResolveThreads(options.num_threads); }

/// The object points' largest extent along their principal axes.
double ObjectSize(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 0.0;
  const Eigen::Vector3d mean = Centroid(points);
  const Eigen::Matrix3d axes =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(ScatterAboutCentroid(points)).eigenvectors();
  double extent = 0.0;
  for (int k = 0; k < 3; ++k) {
    double low = INFINITY;
    double high = -INFINITY;
    for (const Eigen::Vector3d& p : points) {
      const double t = axes.col(k).dot(p - mean);
      low = std::min(low, t);
      high = std::max(high, t);
    }
    extent = std::max(extent, high - low);
  }
  return extent;
}

/// Embeds a tangent covariance of a subset-manifold block into its ambient coordinates.
Eigen::MatrixXd Embed(const Eigen::MatrixXd& tangent, const std::vector<int>& free, int ambient) {
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(ambient, ambient);
  full(free, free) = tangent;
  return full;
}

/// The index of the network's point `id`; `field` names the id in the error.
int NetworkPointIndex(const Network& network, const std::string& id, const std::string& field) {
  const ObjectPoint* point = FindBy(network.points, &ObjectPoint::id, id);
  if (!point) {
    throw InvalidArgumentError(field, "the id of one of the network's points", "'" + id + "'");
  }
  return static_cast<int>(point - network.points.data());
}

/// Checks a minimisation's end and records it in `solver` (the first solve's initial cost).
void RecordSolve(bool failed, bool converged, bool at_iteration_limit, double initial_cost,
                 double final_cost, const std::string& message, SolverSummary* solver) {
  if (failed || !std::isfinite(final_cost)) {
    throw SolveError("the bundle adjustment failed: " + message);
  }
  if (solver->solves == 0) solver->initial_cost = initial_cost;
  solver->final_cost = final_cost;
  solver->termination = message;
  solver->converged = converged && !solver->cancelled;
  solver->at_iteration_limit = at_iteration_limit && !solver->cancelled;
}

/// The `count` largest of `items` (value, index), largest first, one line each as `line` words
/// them: the lists a non-converged solve's message gives.
template <typename Line>
std::string LargestFirst(std::vector<std::pair<double, std::size_t>> items, std::size_t count,
                         const Line& line) {
  count = std::min(count, items.size());
  std::partial_sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(count), items.end(),
                    std::greater<>());
  std::string lines;
  for (std::size_t i = 0; i < count; ++i) lines += "\n  " + line(items[i].first, items[i].second);
  return lines;
}

/// Each observation's distance from the model at the current values, in units of its sigma,
/// with its index (infinite where it cannot be evaluated).
std::vector<std::pair<double, std::size_t>> Misfits(const AdjustmentModel& model,
                                                    const Equations& equations) {
  std::vector<std::pair<double, std::size_t>> misfits;
  Eigen::VectorXd residual;
  std::vector<const double*> parameters;
  for (std::size_t k = 0; k < equations.costs.size(); ++k) {
    if (!equations.Active(k)) continue;
    residual.resize(static_cast<Eigen::Index>(model.observations()[k].size));
    const bool evaluated = equations.Residuals(model, k, &parameters, residual.data());
    misfits.emplace_back(evaluated ? residual.norm() : INFINITY, k);
  }
  return misfits;
}

/// The `count` observations of `misfits` farthest from the model, worst first, one line each:
/// what to look at when a solve stops without converging.
std::string WorstObservations(const AdjustmentModel& model,
                              std::vector<std::pair<double, std::size_t>> misfits,
                              std::size_t count) {
  return LargestFirst(std::move(misfits), count, [&model](double misfit, std::size_t k) {
    return fmt::format("{}: {:.4g} σ", model.Describe(model.observations()[k]), misfit);
  });
}

/// The free interior parameters of the network's cameras, "c, x0, y0 of camera p30; …", or
/// empty when no camera is self-calibrated.
std::string FreeCameraParameters(const Network& network) {
  std::vector<std::string> cameras;
  for (const Camera& camera : network.cameras) {
    if (camera.free_parameters.empty()) continue;
    std::vector<std::string> names;
    for (const auto parameter : camera.free_parameters) {
      names.emplace_back(camera::CollinearityModel::ParameterName(parameter));
    }
    cameras.push_back(fmt::format("{} of camera {}", fmt::join(names, ", "), camera.id));
  }
  return fmt::format("{}", fmt::join(cameras, "; "));
}

/// The points that ran away from their start values (the network's) by more than the object's
/// size, farthest first, one line each. A blunder that makes a point's rays diverge lets least
/// squares drive the point off without end; its own residuals then shrink while the others grow,
/// so the runaway point, not the largest residual, names the blunder. Empty when the start
/// points span no size to compare with.
std::string RunawayPoints(const AdjustmentModel& model, std::size_t count) {
  const std::vector<ObjectPoint>& points = model.network().points;
  std::vector<Eigen::Vector3d> start;
  for (const ObjectPoint& point : points) start.push_back(point.point_in_world);
  const double object_size = ObjectSize(start);
  if (!(object_size > 0.0)) return "";
  std::vector<std::pair<double, std::size_t>> moves;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double move = (model.Point(static_cast<int>(i)) - start[i]).norm();
    if (!(move <= object_size)) moves.emplace_back(std::isfinite(move) ? move : INFINITY, i);
  }
  return LargestFirst(std::move(moves), count, [&](double move, std::size_t i) {
    return fmt::format("point {} moved {:.3g} m from its start (the object is {:.3g} m across)",
                       points[i].id, move, object_size);
  });
}

/// The convergence contract: no estimates, covariance or statistics are given from a solve that
/// stopped short of convergence (the iteration or time limit), since they describe a point on the
/// way, not the solution. Throws `SolveError` saying so and naming the points that ran away and
/// the worst observations.
void RequireConvergence(const SolverSummary& solver, const AdjustmentOptions& options,
                        const AdjustmentModel& model, const Equations& equations) {
  if (solver.converged || solver.cancelled) return;
  if (solver.at_iteration_limit && options.estimates_at_iteration_limit) return;
  const std::string runaway = RunawayPoints(model, 5);
  std::vector<std::pair<double, std::size_t>> misfits = Misfits(model, equations);
  double worst = 0.0;
  for (const auto& [misfit, k] : misfits) worst = std::max(worst, misfit);
  const std::string stopped = fmt::format(
      "the bundle adjustment did not converge ({}; cost {:.6g}), so it gives no estimates, "
      "covariance or statistics",
      solver.termination, solver.final_cost);
  // Every observation fitting well and no point running away: nothing holds the solve back but
  // the network, which leaves some combination of parameters nearly free (the usual one: more
  // interior parameters free than the geometry separates, as all ten on one stereo pair).
  constexpr double kFitsWell_sigma = 4.0;
  if (runaway.empty() && worst < kFitsWell_sigma) {
    const std::string free = FreeCameraParameters(model.network());
    throw SolveError(fmt::format(
        "{}. Every observation fits within {:.3g} σ, so no blunder holds it back: the parameters "
        "drift along a combination the network barely determines{}. Fix some of them, or add "
        "images, control or distances that separate them",
        stopped, worst,
        free.empty()
            ? ""
            : fmt::format(" — most likely among the free interior parameters ({})", free)));
  }
  throw SolveError(fmt::format(
      "{}. A gross blunder or a wrong start is the usual cause; {}the observations farthest from "
      "the model where it stopped, in units of their sigma:{}",
      stopped,
      runaway.empty()
          ? ""
          : "points that ran away (check their measurements first):" + runaway + "\nand ",
      WorstObservations(model, std::move(misfits), 5)));
}

/// A point whose normal block became singular at the solution (its rays near parallel there, or
/// the point driven far away) has no covariance: a `GeometryError` naming it, where the rank
/// check at the start values could not see it.
void RequireDeterminedPoints(const AdjustmentModel& model, const ReducedNormalEquations& normal) {
  std::vector<std::string> undetermined;
  for (const internal::EliminatedPoint& point : normal.eliminated()) {
    if (point.invertible) continue;
    const int owner = model.blocks()[static_cast<std::size_t>(point.block)].owner;
    undetermined.push_back(model.network().points[static_cast<std::size_t>(owner)].id);
  }
  if (undetermined.empty()) return;
  throw GeometryError(fmt::format(
      "at the solution the rays of point{} {} are too close to parallel for a covariance "
      "(measure {} in another image, or check {} measurements for a blunder)",
      undetermined.size() == 1 ? "" : "s", fmt::join(undetermined, ", "),
      undetermined.size() == 1 ? "it" : "them", undetermined.size() == 1 ? "its" : "their"));
}

/// Everything one adjustment keeps between its rounds.
class Adjustment {
 public:
  Adjustment(const Network& network, const AdjustmentOptions& options, const Reporter& reporter)
      : options_(options),
        reporter_(reporter),
        model_(network, ResolveFixedCoordinates(network, options)),
        loss_(MakeLoss(options)) {
    SelectDatumPoints();
  }

  AdjustmentResult Run();

 private:
  static std::vector<std::pair<int, int>> ResolveFixedCoordinates(const Network& network,
                                                                  const AdjustmentOptions& options);
  void SelectDatumPoints();
  RankAnalysis CheckRank(const ReducedNormalEquations& normal) const;
  /// The linear solver the options ask for, automatic resolved by the current observations.
  LinearSolver ResolvedLinearSolver() const;
  /// Whether `linear_solver` is run by rtcal's own Levenberg–Marquardt (dense Schur without a
  /// robust loss, whose steps need the dense form of the normal equations) or by ceres::Solve.
  bool OwnMinimiser(LinearSolver linear_solver) const {
    return linear_solver == LinearSolver::kDenseSchur && loss_ == nullptr;
  }
  /// The form of the statistics' reduced system (AdjustmentOptions::statistics_form) for a solve
  /// by `linear_solver`.
  internal::ReducedForm StatisticsForm(LinearSolver linear_solver) const;
  /// rtcal's own Levenberg–Marquardt (levenberg_marquardt.h) from `start`, the normal
  /// equations at the start values (dense form), where OwnMinimiser; ceres::Solve else.
  void Solve(const Equations& equations, LinearSolver linear_solver, ReducedNormalEquations* start,
             AdjustmentResult* result);
  /// ceres::Solve on a problem built from `equations`.
  void SolveWithCeres(const Equations& equations, LinearSolver linear_solver,
                      const internal::IterationObserver& reporter, AdjustmentResult* result) const;
  void SolveReduced(const Equations& equations, ReducedNormalEquations* start,
                    const internal::IterationObserver& reporter, AdjustmentResult* result) const;
  void ComputeResiduals(const ReducedNormalEquations& normal, const BlockCovariance& covariance,
                        AdjustmentResult* result) const;
  bool UpdateVarianceComponents(AdjustmentResult* result);
  /// The significance level of each w-test: `alpha`, or Šidák's share of it over the active
  /// scalar observations for a family-wise level.
  double TestAlpha() const;
  /// Data snooping's round: the largest |w| beyond the critical value goes, or with
  /// `max_per_round` > 1 the largest of each set of observations sharing an image or a point.
  /// False when nothing goes.
  bool RemoveWorstObservations(AdjustmentResult* result);
  void RemoveObservation(std::size_t k, double w, AdjustmentResult* result);
  void FillEstimates(AdjustmentResult* result) const;
  void FillCovariance(const ReducedNormalEquations& normal, const BlockCovariance& covariance,
                      const internal::InnerConstraintTransform* transform,
                      AdjustmentResult* result) const;
  void FillStatistics(const ReducedNormalEquations& normal, AdjustmentResult* result) const;

  const AdjustmentOptions& options_;
  const Reporter& reporter_;
  AdjustmentModel model_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::vector<int> datum_points_;
  std::vector<Eigen::Vector3d> datum_start_;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  RankAnalysis rank_;
  int variance_rounds_ = 0;
};

std::vector<std::pair<int, int>> Adjustment::ResolveFixedCoordinates(
    const Network& network, const AdjustmentOptions& options) {
  std::vector<std::pair<int, int>> fixed;
  if (options.datum.kind != DatumKind::kMinimalConstraints) return fixed;
  if (options.datum.fixed_coordinates.empty()) {
    throw InvalidArgumentError("datum.fixed_coordinates",
                               "the coordinates minimal constraints hold", "none");
  }
  for (std::size_t k = 0; k < options.datum.fixed_coordinates.size(); ++k) {
    const FixedCoordinate& coordinate = options.datum.fixed_coordinates[k];
    const int point = NetworkPointIndex(network, coordinate.point_id,
                                        fmt::format("datum.fixed_coordinates[{}].point_id", k));
    if (coordinate.axis < 0 || coordinate.axis > 2) {
      throw InvalidArgumentError(fmt::format("datum.fixed_coordinates[{}].axis", k), "0, 1 or 2",
                                 fmt::format("{}", coordinate.axis));
    }
    fixed.emplace_back(point, coordinate.axis);
  }
  return fixed;
}

void Adjustment::SelectDatumPoints() {
  const Network& network = model_.network();
  if (options_.datum.kind == DatumKind::kInnerConstraints &&
      !options_.datum.inner_constraint_points.empty()) {
    for (std::size_t k = 0; k < options_.datum.inner_constraint_points.size(); ++k) {
      datum_points_.push_back(
          NetworkPointIndex(network, options_.datum.inner_constraint_points[k],
                            fmt::format("datum.inner_constraint_points[{}]", k)));
    }
  } else {
    for (std::size_t p = 0; p < network.points.size(); ++p) {
      datum_points_.push_back(static_cast<int>(p));
    }
  }
  datum_points_.erase(std::remove_if(datum_points_.begin(), datum_points_.end(),
                                     [this](int p) { return model_.PointBlock(p) < 0; }),
                      datum_points_.end());
  for (const int p : datum_points_) {
    datum_start_.push_back(model_.Point(p));
    centroid_ += datum_start_.back();
  }
  if (!datum_points_.empty()) centroid_ /= static_cast<double>(datum_points_.size());
}

LinearSolver Adjustment::ResolvedLinearSolver() const {
  const auto images = std::count_if(
      model_.blocks().begin(), model_.blocks().end(),
      [](const internal::ParameterBlock& block) { return block.kind == BlockKind::kPose; });
  return ChooseLinearSolver(options_, static_cast<int>(images), model_.ImageCounts());
}

ReducedForm Adjustment::StatisticsForm(LinearSolver linear_solver) const {
  switch (options_.statistics_form) {
    case ReducedSystemForm::kDense:
      return ReducedForm::kDense;
    case ReducedSystemForm::kSparse:
      return ReducedForm::kSparse;
    case ReducedSystemForm::kAutomatic:
      break;
  }
  int reduced = 0;
  for (const internal::ParameterBlock& block : model_.blocks()) {
    if (!block.eliminated) reduced += block.tangent_size;
  }
  // Below 2,000 reduced unknowns the dense form takes a second or less.
  constexpr int kSparseFrom = 2000;
  return linear_solver != LinearSolver::kDenseSchur && reduced >= kSparseFrom ? ReducedForm::kSparse
                                                                              : ReducedForm::kDense;
}

RankAnalysis Adjustment::CheckRank(const ReducedNormalEquations& normal) const {
  RankAnalysis rank = internal::AnalyseRank(model_, normal, centroid_, options_.rank_tolerance);
  const bool free_network = options_.datum.kind == DatumKind::kInnerConstraints;
  if (rank.singular_points > 0 || (rank.defect > 0 && (!free_network || !rank.datum_only))) {
    throw RankDefectError(rank.defect + rank.singular_points, rank.undetermined);
  }
  return rank;
}

void Adjustment::Solve(const Equations& equations, LinearSolver linear_solver,
                       ReducedNormalEquations* start, AdjustmentResult* result) {
  result->solver.iterations.clear();
  // Records each iteration and passes it to the reporter; false when the reporter cancels. The
  // figures shown are dimensionless: the cost, and the RMS whitened residual it means (the step
  // norm is not shown: it adds metres, radians and camera parameters).
  double scalar_observations = 0.0;
  for (const auto& observation : model_.observations()) scalar_observations += observation.size;
  const internal::IterationObserver reporter = [&](const IterationRecord& iteration) {
    result->solver.iterations.push_back(iteration);
    const std::string message =
        fmt::format("cost ½Σ(v/σ)² {:.6g}, RMS v/σ {:.4g}", iteration.cost,
                    std::sqrt(2.0 * iteration.cost / std::max(1.0, scalar_observations)));
    if (reporter_.Report({"bundle adjustment", iteration.iteration, options_.max_iterations,
                          message}) == ProgressAction::kCancel) {
      result->solver.cancelled = true;
      return false;
    }
    return true;
  };
  const auto start_time = Clock::now();
  // rtcal's minimiser has no loss function (Triggs' correction is Ceres' business).
  if (OwnMinimiser(linear_solver)) {
    SolveReduced(equations, start, reporter, result);
  } else {
    SolveWithCeres(equations, linear_solver, reporter, result);
  }
  result->solver.solve_seconds += std::chrono::duration<double>(Clock::now() - start_time).count();
  ++result->solver.solves;
}

void Adjustment::SolveReduced(const Equations& equations, ReducedNormalEquations* start,
                              const internal::IterationObserver& reporter,
                              AdjustmentResult* result) const {
  result->solver.linear_solver = "dense Schur";
  internal::LevenbergMarquardtOptions minimiser;
  minimiser.max_iterations = options_.max_iterations;
  minimiser.function_tolerance = options_.function_tolerance;
  minimiser.parameter_tolerance = options_.parameter_tolerance;
  minimiser.gradient_tolerance = options_.gradient_tolerance;
  const internal::LevenbergMarquardtSummary summary =
      internal::MinimiseLevenbergMarquardt(model_, equations, start, minimiser, reporter);
  RecordSolve(summary.termination == internal::Termination::kFailure,
              summary.termination == internal::Termination::kConvergence,
              summary.termination == internal::Termination::kNoConvergence, summary.initial_cost,
              summary.final_cost, summary.message, &result->solver);
}

void Adjustment::SolveWithCeres(const Equations& equations, LinearSolver linear_solver,
                                const internal::IterationObserver& reporter,
                                AdjustmentResult* result) const {
  const std::unique_ptr<ceres::Problem> problem = model_.BuildProblem(equations, loss_.get());
  ceres::Solver::Options solver;
  switch (linear_solver) {
    case LinearSolver::kDenseSchur:
      result->solver.linear_solver = "dense Schur";
      solver.linear_solver_type = ceres::DENSE_SCHUR;
      break;
    case LinearSolver::kSparseSchur:
      result->solver.linear_solver = "sparse Schur";
      solver.linear_solver_type = ceres::SPARSE_SCHUR;
      break;
    default:
      result->solver.linear_solver = "iterative Schur (Schur-Jacobi)";
      solver.linear_solver_type = ceres::ITERATIVE_SCHUR;
      solver.preconditioner_type = ceres::SCHUR_JACOBI;
  }
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (const internal::ParameterBlock& block : model_.blocks()) {
    if (problem->HasParameterBlock(block.data)) {
      ordering->AddElementToGroup(block.data, block.eliminated ? 0 : 1);
    }
  }
  solver.linear_solver_ordering = ordering;
  solver.max_num_iterations = options_.max_iterations;
  solver.function_tolerance = options_.function_tolerance;
  solver.parameter_tolerance = options_.parameter_tolerance;
  solver.gradient_tolerance = options_.gradient_tolerance;
  solver.num_threads = NumThreads(options_);
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  CeresProgressCallback callback(reporter);
  solver.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem.get(), &summary);
  // Ceres' NO_CONVERGENCE is its iteration or time limit; rtcal sets no time limit.
  RecordSolve(summary.termination_type == ceres::FAILURE,
              summary.termination_type == ceres::CONVERGENCE,
              summary.termination_type == ceres::NO_CONVERGENCE, summary.initial_cost,
              summary.final_cost, summary.message, &result->solver);
}

void Adjustment::ComputeResiduals(const ReducedNormalEquations& normal,
                                  const BlockCovariance& covariance,
                                  AdjustmentResult* result) const {
  const double delta0 =
      NormalCriticalValue(TestAlpha()) + NormalQuantile(options_.data_snooping.power);
  result->residuals.clear();
  const auto& observations = model_.observations();
  // The diagonal of J Q Jᵀ per observation (its components at first[k] …), on the threads: one
  // small product per observation, a million of them in a large network.
  std::vector<std::size_t> first(observations.size() + 1, 0);
  for (std::size_t k = 0; k < observations.size(); ++k) {
    first[k + 1] =
        first[k] + (observations[k].active ? static_cast<std::size_t>(observations[k].size) : 0);
  }
  // The whitened residuals at the solution and the diagonal of J Q Jᵀ, from one more
  // evaluation of the Jacobians (none are kept: at a million observations they would be the
  // largest thing in memory).
  std::vector<double> whitened(first.back(), 0.0);
  std::vector<double> predicted(first.back(), 0.0);
  normal.VisitJacobians([&](std::size_t k, const internal::ObservationJacobian& jacobian) {
    const Eigen::MatrixXd q = covariance.Predicted(k, jacobian);
    const Eigen::Index rows = std::min<Eigen::Index>(q.rows(), observations[k].size);
    for (Eigen::Index c = 0; c < rows; ++c) {
      predicted[first[k] + static_cast<std::size_t>(c)] = q(c, c);
      whitened[first[k] + static_cast<std::size_t>(c)] = jacobian.residual(c);
    }
  });
  result->residuals.reserve(first.back());
  for (std::size_t k = 0; k < observations.size(); ++k) {
    const ObservationBlock& o = observations[k];
    if (!o.active) continue;
    for (int c = 0; c < o.size; ++c) {
      const double v = whitened[first[k] + static_cast<std::size_t>(c)];
      Residual r;
      r.kind =
          o.kind == ObservationKind::kDirection && c == 1 ? ObservationKind::kZenithAngle : o.kind;
      r.index = o.index;
      r.component = o.kind == ObservationKind::kControl      ? o.axis
                    : o.kind == ObservationKind::kImagePoint ? c
                                                             : 0;
      r.sigma = model_.Sigma(o, c);
      r.residual = v * r.sigma;
      const double p = predicted[first[k] + static_cast<std::size_t>(c)];
      r.redundancy = std::clamp(1.0 - p, 0.0, 1.0);
      // Below this the residual carries no information about the observation.
      constexpr double kRedundancyFloor = 1e-9;
      if (r.redundancy > kRedundancyFloor) {
        r.standardised = v / std::sqrt(r.redundancy);
        r.minimal_detectable_blunder = r.sigma * delta0 / std::sqrt(r.redundancy);
      } else {
        r.standardised = 0.0;
        r.minimal_detectable_blunder = INFINITY;
      }
      result->residuals.push_back(r);
    }
  }
}

bool Adjustment::UpdateVarianceComponents(AdjustmentResult* result) {
  const std::size_t groups = model_.group_names().size();
  std::vector<double> square_sum(groups, 0.0);
  std::vector<double> redundancy(groups, 0.0);
  std::vector<int> count(groups, 0);
  std::size_t r = 0;
  for (const ObservationBlock& o : model_.observations()) {
    if (!o.active) continue;
    for (int c = 0; c < o.size; ++c, ++r) {
      const Residual& residual = result->residuals[r];
      const std::size_t g = static_cast<std::size_t>(o.group);
      square_sum[g] += std::pow(residual.residual / residual.sigma, 2);
      redundancy[g] += residual.redundancy;
      ++count[g];
    }
  }
  result->variance_components.clear();
  std::vector<double> factors = model_.group_factors();
  bool changed = false;
  for (std::size_t g = 0; g < groups; ++g) {
    if (count[g] == 0) continue;
    // Förstner's estimate: the group's σ0² = vᵀPv / Σr over its observations.
    constexpr double kMinimumRedundancy = 1.0;
    double& factor = factors[g];
    if (redundancy[g] >= kMinimumRedundancy) {
      const double group_sigma0 = std::sqrt(square_sum[g] / redundancy[g]);
      constexpr double kConvergence = 1e-3;
      if (std::abs(group_sigma0 - 1.0) > kConvergence) changed = true;
      factor *= group_sigma0;
    }
    result->variance_components.push_back(
        {model_.group_names()[g], count[g], redundancy[g], factor});
  }
  if (!changed) return false;
  model_.group_factors() = factors;
  return true;
}

double Adjustment::TestAlpha() const {
  const DataSnoopingOptions& snooping = options_.data_snooping;
  if (snooping.level == SnoopingLevel::kPerTest) return snooping.alpha;
  int tests = 0;
  for (const ObservationBlock& o : model_.observations()) tests += o.active ? o.size : 0;
  return SidakLevel(snooping.alpha, std::max(tests, 1));
}

bool Adjustment::RemoveWorstObservations(AdjustmentResult* result) {
  const double critical = NormalCriticalValue(TestAlpha());
  // Each active observation's largest |w| beyond the critical value, largest first (ties in
  // the observations' order).
  std::vector<std::pair<double, std::size_t>> flagged;
  std::size_t r = 0;
  const auto& observations = model_.observations();
  for (std::size_t k = 0; k < observations.size(); ++k) {
    if (!observations[k].active) continue;
    double w = 0.0;
    for (int c = 0; c < observations[k].size; ++c, ++r) {
      w = std::max(w, std::abs(result->residuals[r].standardised));
    }
    if (w > critical) flagged.emplace_back(w, k);
  }
  std::stable_sort(flagged.begin(), flagged.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  const int per_round = options_.data_snooping.max_per_round;
  // An observation goes in this round only when no larger one shares its image (pose), point or
  // station — a blunder raises the w of the observations it shares parameters with — and when
  // its w is at least 0.3 of the round's largest: several blunders together also raise the w of
  // good observations further off, a little, and those fall back below the critical value once
  // the large ones are gone (0.5 took 7 rounds where 0.3 takes 5 on the 32-image network of
  // tests/bench/snooping_bench.cc, both finding its 50 blunders and nothing else; removing
  // every flagged observation that shares nothing removed good ones in tests/adjust). The
  // camera's interior is shared by all and does not count.
  constexpr double kBatchFraction = 0.3;
  const double batch_floor = flagged.empty() ? 0.0 : kBatchFraction * flagged.front().first;
  std::set<int> touched;
  int removed = 0;
  for (const auto& [w, k] : flagged) {
    if ((per_round > 0 && removed >= per_round) || w < batch_floor ||
        static_cast<int>(result->removed.size()) >= options_.data_snooping.max_removals) {
      break;
    }
    std::vector<int> shared;
    for (const int b : observations[k].blocks) {
      if (model_.blocks()[static_cast<std::size_t>(b)].kind != BlockKind::kIntrinsics) {
        shared.push_back(b);
      }
    }
    if (std::any_of(shared.begin(), shared.end(), [&](int b) { return touched.count(b) > 0; })) {
      continue;
    }
    touched.insert(shared.begin(), shared.end());
    RemoveObservation(k, w, result);
    ++removed;
  }
  return removed > 0;
}

void Adjustment::RemoveObservation(std::size_t k, double w, AdjustmentResult* result) {
  auto& observations = model_.observations();
  ObservationBlock& removed = observations[k];
  removed.active = false;
  result->removed.push_back({removed.kind, removed.index, w, model_.Describe(removed)});
  reporter_.Log(LogLevel::kInfo, fmt::format("data snooping: removed {} (|w| = {:.1f})",
                                             model_.Describe(removed), w));
  // A point left in one image with nothing else fixing it is no longer determined: its last
  // observation goes too.
  if (removed.kind == ObservationKind::kImagePoint) {
    const int point_block = removed.blocks.back();
    const internal::ParameterBlock& block = model_.blocks()[static_cast<std::size_t>(point_block)];
    const int images = model_.ImageCounts()[static_cast<std::size_t>(block.owner)];
    const bool other =
        std::any_of(observations.begin(), observations.end(), [&](const ObservationBlock& o) {
          return o.active && o.kind != ObservationKind::kImagePoint &&
                 std::find(o.blocks.begin(), o.blocks.end(), point_block) != o.blocks.end();
        });
    if (images == 1 && !other && block.eliminated && block.tangent_size == 3) {
      for (ObservationBlock& o : observations) {
        if (o.active && o.kind == ObservationKind::kImagePoint && o.blocks.back() == point_block) {
          o.active = false;
          result->removed.push_back(
              {o.kind, o.index, 0.0, model_.Describe(o) + " (its point was left in one image)"});
        }
      }
    }
  }
}

void Adjustment::FillEstimates(AdjustmentResult* result) const {
  const Network& network = model_.network();
  const std::vector<int> image_counts = model_.ImageCounts();
  result->cameras.clear();
  for (std::size_t c = 0; c < network.cameras.size(); ++c) {
    AdjustedCamera camera;
    camera.id = network.cameras[c].id;
    camera.model = model_.CameraModel(static_cast<int>(c));
    camera.free_parameters = network.cameras[c].free_parameters;
    result->cameras.push_back(std::move(camera));
  }
  result->images.clear();
  for (std::size_t i = 0; i < network.images.size(); ++i) {
    const int image = static_cast<int>(i);
    result->images.push_back({network.images[i].id, model_.PoseBlock(image) >= 0
                                                        ? model_.CamFromWorld(image)
                                                        : network.images[i].cam_from_world});
  }
  result->points.clear();
  for (std::size_t p = 0; p < network.points.size(); ++p) {
    AdjustedPoint point;
    point.id = network.points[p].id;
    point.point_in_world = model_.Point(static_cast<int>(p));
    point.image_count = image_counts[p];
    result->points.push_back(point);
  }
  result->stations.clear();
  for (std::size_t s = 0; s < network.stations.size(); ++s) {
    result->stations.push_back(
        {network.stations[s].id, model_.Orientation(static_cast<int>(s)), 0.0});
  }
}

void Adjustment::FillCovariance(const ReducedNormalEquations& normal,
                                const BlockCovariance& covariance,
                                const internal::InnerConstraintTransform* transform,
                                AdjustmentResult* result) const {
  const auto block_covariance = [&](int a, int b) {
    Eigen::MatrixXd q = covariance.Block(a, b);
    return transform != nullptr ? transform->Transform(a, b, q) : q;
  };
  const Network& network = model_.network();
  for (std::size_t c = 0; c < network.cameras.size(); ++c) {
    // The camera's free parameters: a block of their own, or the tail of the one image's pose.
    const int folded = model_.FoldedImage(static_cast<int>(c));
    const int b =
        folded >= 0 ? model_.PoseBlock(folded) : model_.IntrinsicsBlock(static_cast<int>(c));
    const int first = folded >= 0 ? 6 : 0;
    AdjustedCamera& camera = result->cameras[c];
    const std::size_t n = camera.free_parameters.size();
    camera.covariance = Eigen::MatrixXd::Zero(static_cast<int>(n), static_cast<int>(n));
    if (b < 0 || normal.BlockSize(b) == 0) continue;
    // Each free parameter's tangent coordinate: the block holds them sorted.
    const std::vector<int>& sorted = model_.blocks()[static_cast<std::size_t>(b)].free_indices;
    std::vector<int> position;
    for (const int parameter : camera.free_parameters) {
      position.push_back(
          first +
          static_cast<int>(std::find(sorted.begin(), sorted.end(), parameter) - sorted.begin()));
    }
    camera.covariance = block_covariance(b, b)(position, position);
    camera.has_covariance = true;
  }
  for (std::size_t i = 0; i < network.images.size(); ++i) {
    const int pose = model_.PoseBlock(static_cast<int>(i));
    if (pose < 0 || normal.BlockSize(pose) == 0) continue;
    // Ceres' quaternion tangent is half the rotation vector: rotation rows and columns double.
    Eigen::Matrix<double, 6, 6> q = block_covariance(pose, pose).topLeftCorner<6, 6>();
    q.topRows<3>() *= 2.0;
    q.leftCols<3>() *= 2.0;
    result->images[i].covariance = q;
    result->images[i].has_covariance = true;
  }
  for (std::size_t p = 0; p < network.points.size(); ++p) {
    const int b = model_.PointBlock(static_cast<int>(p));
    if (b < 0 || (normal.BlockSize(b) == 0 &&
                  model_.blocks()[static_cast<std::size_t>(b)].tangent_size != 0)) {
      continue;
    }
    AdjustedPoint& point = result->points[p];
    if (normal.BlockSize(b) > 0) {
      point.covariance = Embed(block_covariance(b, b),
                               model_.blocks()[static_cast<std::size_t>(b)].free_indices, 3);
    }
    point.has_covariance = true;
  }
  for (std::size_t s = 0; s < network.stations.size(); ++s) {
    const int b = model_.OrientationBlock(static_cast<int>(s));
    if (normal.BlockSize(b) == 0) continue;
    result->stations[s].orientation_sigma_rad = std::sqrt(block_covariance(b, b)(0, 0));
  }
  for (const ControlPoint& control : network.control) {
    if (!control.check_only) continue;
    const AdjustedPoint& point =
        result->points[static_cast<std::size_t>(model_.PointIndex(control.point_id))];
    if (!point.has_covariance) continue;
    result->check_points.push_back(
        {control.point_id, point.point_in_world - control.point_in_world, point.StandardErrors()});
  }
}

void Adjustment::FillStatistics(const ReducedNormalEquations& normal,
                                AdjustmentResult* result) const {
  Statistics& statistics = result->statistics;
  statistics.observations = static_cast<int>(result->residuals.size());
  int unknowns = normal.reduced_size();
  for (const internal::EliminatedPoint& point : normal.eliminated()) {
    unknowns += static_cast<int>(point.v.rows());
  }
  statistics.unknowns = unknowns - rank_.defect;
  statistics.redundancy = statistics.observations - statistics.unknowns;
  double square_sum = 0.0;
  for (const Residual& r : result->residuals) square_sum += std::pow(r.residual / r.sigma, 2);
  statistics.chi_square = square_sum;
  statistics.chi_square_alpha = options_.chi_square_alpha;
  statistics.w_alpha = TestAlpha();
  statistics.w_critical = NormalCriticalValue(statistics.w_alpha);
  if (statistics.redundancy > 0) {
    statistics.sigma0 = std::sqrt(square_sum / statistics.redundancy);
    const double alpha = options_.chi_square_alpha;
    statistics.chi_square_lower = ChiSquareQuantile(alpha / 2.0, statistics.redundancy);
    statistics.chi_square_upper = ChiSquareQuantile(1.0 - alpha / 2.0, statistics.redundancy);
    statistics.chi_square_passed =
        square_sum >= statistics.chi_square_lower && square_sum <= statistics.chi_square_upper;
  }
  std::vector<Eigen::Vector3d> positions;
  double variance_sum = 0.0;
  int with_covariance = 0;
  for (const AdjustedPoint& point : result->points) {
    if (point.image_count == 0 && !point.has_covariance) continue;
    positions.push_back(point.point_in_world);
    if (point.has_covariance) {
      variance_sum += point.covariance.trace() / 3.0;
      ++with_covariance;
    }
  }
  statistics.object_size_m = ObjectSize(positions);
  if (with_covariance > 0) {
    statistics.rms_point_sigma_m = std::sqrt(variance_sum / with_covariance);
    if (statistics.rms_point_sigma_m > 0.0) {
      statistics.relative_precision = statistics.object_size_m / statistics.rms_point_sigma_m;
    }
  }
}

AdjustmentResult Adjustment::Run() {
  AdjustmentResult result;
  const bool free_network = options_.datum.kind == DatumKind::kInnerConstraints;
  const bool need_statistics = options_.compute_covariance || options_.data_snooping.enabled ||
                               options_.estimate_variance_components;
  while (true) {
    const Equations equations = model_.BuildEquations();
    const LinearSolver linear_solver = ResolvedLinearSolver();
    const ReducedForm statistics_form = StatisticsForm(linear_solver);
    // The start values' normal equations: the rank check's, and rtcal's minimiser's first
    // iteration.
    {
      // Gone before the covariance's normal equations are formed: two at once would double the
      // peak memory of a large network.
      // rtcal's minimiser steps through the dense form; a Ceres solve leaves the start's normal
      // equations to the rank check, in the statistics' form.
      ReducedNormalEquations start(
          model_, equations, NumThreads(options_),
          OwnMinimiser(linear_solver) ? ReducedForm::kDense : statistics_form);
      rank_ = CheckRank(start);
      Solve(equations, linear_solver, &start, &result);
    }
    RequireConvergence(result.solver, options_, model_, equations);
    if (free_network && rank_.defect > 0) {
      internal::ApplyInnerConstraints(&model_, datum_points_, datum_start_, centroid_,
                                      rank_.similarity_coefficients);
    }
    FillEstimates(&result);
    // Cancelled or stopped at the iteration limit: estimates only.
    if (!result.solver.converged || !need_statistics) break;

    const auto covariance_start = Clock::now();
    ReducedNormalEquations normal(model_, equations, NumThreads(options_), statistics_form);
    normal.ReleaseScratch();  // no steps are taken with it
    RequireDeterminedPoints(model_, normal);
    result.solver.statistics_form = normal.sparse() ? "sparse" : "dense";
    const BlockCovariance covariance(
        normal,
        normal.sparse()
            ? internal::ReducedInverse::Sparse(normal.sparse_schur(), rank_.held_coordinates)
            : internal::ReducedInverse::Dense(normal.schur(), rank_.held_coordinates,
                                              normal.num_threads()));
    ComputeResiduals(normal, covariance, &result);
    bool again = false;
    if (options_.estimate_variance_components &&
        variance_rounds_ < options_.max_variance_component_iterations) {
      ++variance_rounds_;
      again = UpdateVarianceComponents(&result);
    }
    if (!again && options_.data_snooping.enabled) again = RemoveWorstObservations(&result);
    if (!again) {
      if (options_.compute_covariance) {
        std::unique_ptr<internal::InnerConstraintTransform> transform;
        if (free_network && rank_.defect > 0) {
          std::vector<int> datum_blocks;
          for (const int p : datum_points_) datum_blocks.push_back(model_.PointBlock(p));
          transform = std::make_unique<internal::InnerConstraintTransform>(
              model_, normal, covariance, datum_blocks, centroid_, rank_.similarity_coefficients);
        }
        FillCovariance(normal, covariance, transform.get(), &result);
      }
      FillStatistics(normal, &result);
    }
    result.solver.covariance_seconds +=
        std::chrono::duration<double>(Clock::now() - covariance_start).count();
    if (!again) break;
  }
  switch (options_.datum.kind) {
    case DatumKind::kControl:
      result.datum = "control points and distances";
      break;
    case DatumKind::kMinimalConstraints:
      result.datum = fmt::format("minimal constraints ({} coordinates held)",
                                 options_.datum.fixed_coordinates.size());
      break;
    case DatumKind::kInnerConstraints:
      result.datum = rank_.defect == 0
                         ? "free network requested, but the observations fix the datum"
                         : fmt::format("free network: inner constraints over {} points (defect {})",
                                       datum_points_.size(), rank_.defect);
      break;
  }
  return result;
}

}  // namespace

RankDefectError::RankDefectError(int defect, std::vector<std::string> undetermined)
    : GeometryError(fmt::format("the normal equations have a rank defect of {}; the observations "
                                "and the datum leave undetermined:{}",
                                defect, JoinLines(undetermined))),
      defect_(defect),
      undetermined_(std::move(undetermined)) {}

const char* ObservationKindName(ObservationKind kind) noexcept {
  static constexpr const char* kNames[] = {"image point", "control", "distance", "direction",
                                           "zenith angle"};
  return EnumName<ObservationKind::kZenithAngle>(kNames, kind, "unknown");
}

std::string DescribeResidual(const Network& network, const Residual& r) {
  const auto i = static_cast<std::size_t>(r.index);
  switch (r.kind) {
    case ObservationKind::kImagePoint:
      if (i < network.image_points.size()) {
        const ImagePointObservation& o = network.image_points[i];
        return fmt::format("image point {} in image {} ({})", o.point_id, o.image_id,
                           r.component == 0 ? "x" : "y");
      }
      break;
    case ObservationKind::kControl:
      if (i < network.control.size()) {
        return fmt::format("control {} {}", network.control[i].point_id, "xyz"[r.component % 3]);
      }
      break;
    case ObservationKind::kDistance:
      if (i < network.distances.size()) {
        return fmt::format("distance {}–{}", network.distances[i].point_a,
                           network.distances[i].point_b);
      }
      break;
    case ObservationKind::kDirection:
    case ObservationKind::kZenithAngle:
      if (i < network.theodolite.size()) {
        return fmt::format("{} {} → {}", ObservationKindName(r.kind),
                           network.theodolite[i].station_id, network.theodolite[i].target_id);
      }
      break;
  }
  return fmt::format("{} #{}", ObservationKindName(r.kind), r.index);
}

ErrorEllipsoid AdjustedPoint::Ellipsoid() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  ErrorEllipsoid ellipsoid;
  for (int k = 0; k < 3; ++k) {
    ellipsoid.semi_axes_m(k) = std::sqrt(std::max(eigen.eigenvalues()(2 - k), 0.0));
    ellipsoid.axes.col(k) = eigen.eigenvectors().col(2 - k);
  }
  return ellipsoid;
}

Eigen::MatrixXd AdjustedCamera::Correlation() const {
  const Eigen::VectorXd sigma = StandardErrors();
  Eigen::MatrixXd correlation = covariance;
  for (int i = 0; i < correlation.rows(); ++i) {
    for (int j = 0; j < correlation.cols(); ++j) {
      const double denominator = sigma(i) * sigma(j);
      correlation(i, j) = denominator > 0.0 ? covariance(i, j) / denominator : (i == j ? 1.0 : 0.0);
    }
  }
  return correlation;
}

AdjustmentResult AdjustBundle(const Network& network, const AdjustmentOptions& options,
                              const Reporter& reporter) {
  QuietDependencyLogging();  // every path below evaluates through Ceres
  Adjustment adjustment(network, options, reporter);
  return adjustment.Run();
}

}  // namespace rtcal::adjust
