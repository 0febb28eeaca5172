#pragma once

/// \file
/// Monte Carlo trials of the main job: a scenario simulated with seed after seed
/// (`sim::SimulateProject`), each project run end to end (`pipeline::RunProject`) and compared with
/// its truth. The comparison this header knows is the one every accuracy claim rests on — the
/// adjusted object points against their true positions, beside the standard errors the adjustment
/// predicted for them:
///
///     study::TrialPlan plan;
///     plan.scenario = sim::ReadScenario("calib/ohio40.yaml");
///     plan.trials = 200;
///     study::PointPrecision precision = study::MeasurePointPrecision(plan, Alignment::kNone);
///     precision.empirical.rms_m / precision.predicted.rms_m   // ≈ 1 within its MC uncertainty
///
/// Trials run on `threads` worker threads, each adjustment single-threaded; every figure is
/// gathered per trial and combined in trial order, so the result does not depend on the threads.
/// Units: metres; frames: the simulation's world frame (right-handed, origin at the design vertex).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::study {

/// What a trial of a plan does with its project before running it.
using ProjectPreparation = std::function<void(io::Project&, const sim::Truth&)>;

struct TrialPlan {
  sim::Scenario scenario;  ///< Trial k uses `scenario` with seed `first_seed + k`.
  int trials = 100;
  std::uint64_t first_seed = 1;
  /// Applied to every simulated project before it is run (e.g. a free-network datum); may be
  /// empty. The scenario's own settings stand otherwise.
  ProjectPreparation prepare;
  int threads = 0;    ///< Worker threads; 0: the hardware's.
  std::string label;  ///< For progress messages ("trial 12/200 of <label>").
};

/// Runs the plan's trials and gives each run, with its truth, to `observe` (called once per trial,
/// in any order, on the calling thread, with the trial's index). Progress: stage "monte carlo",
/// one step per trial; a cancel stops the remaining trials and returns false. Throws what a trial
/// throws (`InputError`, `GeometryError`, `SolveError`, …) once the running trials have ended;
/// the reporter's log names the trial and its seed first.
RTCAL_EXPORT bool RunTrials(
    const TrialPlan& plan,
    const std::function<void(int trial, const pipeline::ProjectRun&, const sim::Truth&)>& observe,
    const Reporter& reporter = {});

/// How the adjusted points are compared with the truth.
enum class Alignment {
  /// Directly: the datum (control) puts the adjustment in the world frame.
  kNone,
  /// After the similarity transformation (7 parameters, unweighted, over the compared points)
  /// that brings the truth onto the adjusted points — the empirical counterpart of a free
  /// network's inner-constraint covariance over the same points. Errors and standard errors are
  /// then scaled to metres by that transformation's scale.
  kSimilarity,
};

/// Errors (or standard errors) of one kind, pooled over trials and points.
struct PooledErrors {
  double rms_m = 0;    ///< √(mean over trials, points and the three axes of e²), per coordinate.
  double rms_z_m = 0;  ///< The same for z alone (the axis, on a reflector).
  /// Monte Carlo standard error of `rms_m`, from the spread of the per-trial mean squares (so
  /// that the points' correlations within a trial are accounted for); 0 for predictions.
  double rms_standard_error_m = 0;
  double rms_z_standard_error_m = 0;
};

struct PointPrecision {
  int trials = 0;
  int points = 0;          ///< Compared per trial (targets; foreground control excluded).
  PooledErrors empirical;  ///< Adjusted − true.
  PooledErrors predicted;  ///< From the adjustment's a-priori covariances.
  /// empirical.rms_m / predicted.rms_m and its Monte Carlo standard error (1: the adjustment's
  /// precision is what it says).
  double ratio = 0;
  double ratio_standard_error = 0;
  double ratio_z = 0;
  double ratio_z_standard_error = 0;
  double mean_sigma0 = 0;        ///< Of the trials' a-posteriori σ0.
  double chi_square_passed = 0;  ///< Share of trials whose global χ² test passed.
  double object_size_m = 0;      ///< Diameter of the compared points (largest distance), mean.
};

/// Accumulates point errors trial by trial; `Add` in trial order gives a reproducible result.
class RTCAL_EXPORT PointPrecisionAccumulator {
 public:
  explicit PointPrecisionAccumulator(Alignment alignment) : alignment_(alignment) {}

  /// Compares the run's adjusted targets (truth role `kTarget`, with a covariance) with the truth.
  /// Throws `InvalidArgumentError` when fewer than 3 targets (kSimilarity: 4) are comparable.
  void Add(const pipeline::ProjectRun& run, const sim::Truth& truth);
  /// Appends the trials `other` gathered (with the same alignment).
  void Merge(const PointPrecisionAccumulator& other);

  /// Throws `InvalidArgumentError` before two trials were added.
  PointPrecision Result() const;

 private:
  struct Trial {
    double mean_square = 0, mean_square_z = 0;                      // empirical
    double predicted_mean_square = 0, predicted_mean_square_z = 0;  // from the covariances
    int points = 0;
    double sigma0 = 0;
    bool chi_square_passed = false;
    double object_size_m = 0;
  };
  Alignment alignment_;
  std::vector<Trial> trials_;
};

/// The usual study: run the plan's trials and pool their point errors.
RTCAL_EXPORT PointPrecision MeasurePointPrecision(const TrialPlan& plan, Alignment alignment,
                                                  const Reporter& reporter = {});

/// The project preparation of a free network: no control, inner constraints over every target,
/// no surface analysis (the frame is arbitrary).
RTCAL_EXPORT void MakeFreeNetwork(io::Project& project, const sim::Truth& truth);

}  // namespace rtcal::study
