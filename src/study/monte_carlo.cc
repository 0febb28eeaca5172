#include "rtcal/study/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::study {
namespace {

struct FinishedTrial {
  int trial = 0;
  pipeline::ProjectRun run;
  sim::Truth truth;
};

// One trial, start to end: the scenario with its seed, simulated, prepared and run.
FinishedTrial RunOneTrial(const TrialPlan& plan, int trial) {
  sim::Scenario scenario = plan.scenario;
  scenario.seed = plan.first_seed + static_cast<std::uint64_t>(trial);
  sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  if (plan.prepare) plan.prepare(simulated.project, simulated.truth);
  // The trials are the parallel work; one thread each keeps the machine's cores busy without
  // oversubscribing them.
  simulated.project.adjustment.num_threads = 1;
  return {trial, pipeline::RunProject(simulated.project), std::move(simulated.truth)};
}

double Mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Standard error of the mean of `values` (their sample standard deviation / √n).
double StandardErrorOfMean(const std::vector<double>& values) {
  const double mean = Mean(values);
  double sum = 0;
  for (double v : values) sum += (v - mean) * (v - mean);
  const auto n = static_cast<double>(values.size());
  return std::sqrt(sum / (n - 1.0) / n);
}

}  // namespace

bool RunTrials(
    const TrialPlan& plan,
    const std::function<void(int trial, const pipeline::ProjectRun&, const sim::Truth&)>& observe,
    const Reporter& reporter) {
  if (plan.trials < 1)
    throw InvalidArgumentError("trials", "at least 1", std::to_string(plan.trials));
  const int threads = std::clamp(
      plan.threads > 0 ? plan.threads : static_cast<int>(std::thread::hardware_concurrency()), 1,
      plan.trials);

  // Workers run trials and queue them; the calling thread observes and reports, so that the
  // callbacks run where the caller expects them (progress.h).
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<FinishedTrial> finished;
  std::exception_ptr failure;
  int failed_trial = -1;
  int running = threads;
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  auto work = [&] {
    for (int trial = next++; trial < plan.trials && !stop; trial = next++) {
      try {
        FinishedTrial result = RunOneTrial(plan, trial);
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(std::move(result));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) {
          failure = std::current_exception();
          failed_trial = trial;
        }
        stop = true;
      }
      changed.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    changed.notify_one();
  };
  std::vector<std::thread> workers;
  for (int k = 0; k < threads; ++k) workers.emplace_back(work);

  int done = 0;
  bool cancelled = false;
  std::exception_ptr observer_failure;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return !finished.empty() || running == 0; });
    if (finished.empty()) break;
    FinishedTrial trial = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    if (stop) continue;  // a trial failed or a cancel came: drain what is left
    try {
      observe(trial.trial, trial.run, trial.truth);
      ++done;
      const std::string message =
          plan.label.empty() ? std::string() : fmt::format("{}: trial {}", plan.label, trial.trial);
      if (reporter.Report({"monte carlo", done, plan.trials, message}) == ProgressAction::kCancel) {
        cancelled = true;
        stop = true;
      }
    } catch (...) {
      observer_failure = std::current_exception();
      stop = true;
    }
  }
  for (std::thread& worker : workers) worker.join();
  if (failure) {
    reporter.Log(
        LogLevel::kWarning,
        fmt::format("{}trial {} (seed {}) failed", plan.label.empty() ? "" : plan.label + ": ",
                    failed_trial, plan.first_seed + static_cast<std::uint64_t>(failed_trial)));
    std::rethrow_exception(failure);
  }
  if (observer_failure) std::rethrow_exception(observer_failure);
  return !cancelled;
}

void PointPrecisionAccumulator::Add(const pipeline::ProjectRun& run, const sim::Truth& truth) {
  std::map<std::string, const sim::TruePoint*> true_points;
  for (const sim::TruePoint& point : truth.points) {
    if (point.role == sim::PointRole::kTarget) true_points[point.id] = &point;
  }
  std::vector<Eigen::Vector3d> adjusted, actual;
  std::vector<Eigen::Matrix3d> covariances;
  for (const adjust::AdjustedPoint& point : run.adjustment.points) {
    const auto it = true_points.find(point.id);
    if (it == true_points.end() || !point.has_covariance) continue;
    adjusted.push_back(point.point_in_world);
    actual.push_back(it->second->position_m);
    covariances.push_back(point.covariance);
  }
  const std::size_t needed = alignment_ == Alignment::kSimilarity ? 4 : 3;
  if (adjusted.size() < needed) {
    throw InvalidArgumentError(fmt::format(
        "the run has {} adjusted target(s) with a covariance to compare with the truth; "
        "at least {} are needed",
        adjusted.size(), needed));
  }
  const auto n = static_cast<Eigen::Index>(adjusted.size());
  const Eigen::Matrix3Xd adjusted_m = Eigen::Map<const Eigen::Matrix3Xd>(adjusted[0].data(), 3, n);
  Eigen::Matrix3Xd actual_m = Eigen::Map<const Eigen::Matrix3Xd>(actual[0].data(), 3, n);
  double to_metres = 1.0;
  if (alignment_ == Alignment::kSimilarity) {
    // The truth in the adjustment's frame (Eigen::umeyama: least squares, unweighted).
    const Eigen::Matrix4d transform = Eigen::umeyama(actual_m, adjusted_m, true);
    actual_m =
        (transform.topLeftCorner<3, 3>() * actual_m).colwise() + transform.topRightCorner<3, 1>();
    to_metres = 1.0 / std::cbrt(transform.topLeftCorner<3, 3>().determinant());
  }
  Trial trial;
  trial.points = static_cast<int>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d error = (adjusted_m.col(i) - actual_m.col(i)) * to_metres;
    const Eigen::Matrix3d& covariance = covariances[static_cast<std::size_t>(i)];
    trial.mean_square += error.squaredNorm() / 3.0;
    trial.mean_square_z += error.z() * error.z();
    trial.predicted_mean_square += covariance.trace() / 3.0 * to_metres * to_metres;
    trial.predicted_mean_square_z += covariance(2, 2) * to_metres * to_metres;
  }
  trial.mean_square /= static_cast<double>(n);
  trial.mean_square_z /= static_cast<double>(n);
  trial.predicted_mean_square /= static_cast<double>(n);
  trial.predicted_mean_square_z /= static_cast<double>(n);
  const adjust::Statistics& statistics = run.adjustment.statistics;
  trial.sigma0 = statistics.sigma0;
  trial.chi_square_passed = statistics.chi_square_passed;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      trial.object_size_m = std::max(
          trial.object_size_m,
          (actual[static_cast<std::size_t>(i)] - actual[static_cast<std::size_t>(j)]).norm());
    }
  }
  trials_.push_back(trial);
}

void PointPrecisionAccumulator::Merge(const PointPrecisionAccumulator& other) {
  if (other.alignment_ != alignment_) {
    throw InvalidArgumentError("alignment", "the same for both accumulators", "another");
  }
  trials_.insert(trials_.end(), other.trials_.begin(), other.trials_.end());
}

PointPrecision PointPrecisionAccumulator::Result() const {
  if (trials_.size() < 2) {
    throw InvalidArgumentError("trials", "at least 2 to estimate a spread",
                               std::to_string(trials_.size()));
  }
  auto column = [&](double Trial::*member) {
    std::vector<double> values;
    for (const Trial& trial : trials_) values.push_back(trial.*member);
    return values;
  };
  // √(mean square) and the standard error of that root by the delta method.
  auto root = [](const std::vector<double>& mean_squares, double* standard_error) {
    const double rms = std::sqrt(Mean(mean_squares));
    if (standard_error) *standard_error = StandardErrorOfMean(mean_squares) / (2.0 * rms);
    return rms;
  };
  PointPrecision result;
  result.trials = static_cast<int>(trials_.size());
  result.points = trials_.front().points;
  result.empirical.rms_m =
      root(column(&Trial::mean_square), &result.empirical.rms_standard_error_m);
  result.empirical.rms_z_m =
      root(column(&Trial::mean_square_z), &result.empirical.rms_z_standard_error_m);
  result.predicted.rms_m = root(column(&Trial::predicted_mean_square), nullptr);
  result.predicted.rms_z_m = root(column(&Trial::predicted_mean_square_z), nullptr);
  // Every compared coordinate held (z alone may be, by levelling): no ratio to state, rather
  // than a NaN or an infinity in the tables.
  if (!(result.predicted.rms_m > 0.0) || !(result.predicted.rms_z_m > 0.0)) {
    throw InvalidArgumentError("the compared targets",
                               "coordinates the adjustment estimates (a predicted error > 0)",
                               fmt::format("predicted RMS {:.3g} m, along z {:.3g} m",
                                           result.predicted.rms_m, result.predicted.rms_z_m));
  }
  // The predictions hardly vary between trials; the ratio's uncertainty is the empirical one's.
  result.ratio = result.empirical.rms_m / result.predicted.rms_m;
  result.ratio_standard_error = result.empirical.rms_standard_error_m / result.predicted.rms_m;
  result.ratio_z = result.empirical.rms_z_m / result.predicted.rms_z_m;
  result.ratio_z_standard_error =
      result.empirical.rms_z_standard_error_m / result.predicted.rms_z_m;
  result.mean_sigma0 = Mean(column(&Trial::sigma0));
  int passed = 0;
  for (const Trial& trial : trials_) passed += trial.chi_square_passed ? 1 : 0;
  result.chi_square_passed = static_cast<double>(passed) / static_cast<double>(trials_.size());
  result.object_size_m = Mean(column(&Trial::object_size_m));
  return result;
}

PointPrecision MeasurePointPrecision(const TrialPlan& plan, Alignment alignment,
                                     const Reporter& reporter) {
  // Trials arrive in any order; they are added in trial order, so the figures are reproducible.
  std::vector<std::optional<PointPrecisionAccumulator>> per_trial(
      static_cast<std::size_t>(std::max(plan.trials, 0)));
  RunTrials(
      plan,
      [&](int trial, const pipeline::ProjectRun& run, const sim::Truth& truth) {
        PointPrecisionAccumulator one(alignment);
        one.Add(run, truth);
        per_trial[static_cast<std::size_t>(trial)] = std::move(one);
      },
      reporter);
  PointPrecisionAccumulator all(alignment);
  for (const auto& one : per_trial) {
    if (one) all.Merge(*one);
  }
  return all.Result();
}

void MakeFreeNetwork(io::Project& project, const sim::Truth& truth) {
  project.control.clear();
  project.control_path.clear();
  project.distances.clear();
  project.surface.reset();
  project.adjustment.datum.kind = adjust::DatumKind::kInnerConstraints;
  project.adjustment.datum.inner_constraint_points.clear();
  for (const sim::TruePoint& point : truth.points) {
    if (point.role == sim::PointRole::kTarget) {
      project.adjustment.datum.inner_constraint_points.push_back(point.id);
    }
  }
}

}  // namespace rtcal::study
