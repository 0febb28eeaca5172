// The Monte Carlo machinery: trials in parallel give the same figures as in series, a cancel
// stops them, a failing trial names its seed, and the point comparison knows its answers (a
// similarity-transformed copy of the truth has no shape error; covariances scale to metres).

#include "rtcal/study/monte_carlo.h"

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"

#include "../sim/sim_test_util.h"

namespace rtcal {
namespace {

study::TrialPlan PlanOf(const sim::Scenario& scenario, int trials) {
  study::TrialPlan plan;
  plan.scenario = scenario;
  plan.trials = trials;
  return plan;
}

TEST(RunTrials, ParallelTrialsGiveTheFiguresOfSerialOnes) {
  study::TrialPlan plan = PlanOf(test::PlatePairScenario(), 6);
  plan.threads = 1;
  const study::PointPrecision serial = study::MeasurePointPrecision(plan, study::Alignment::kNone);
  plan.threads = 2;
  const study::PointPrecision parallel =
      study::MeasurePointPrecision(plan, study::Alignment::kNone);
  EXPECT_EQ(serial.trials, 6);
  // Equal but for the last bits: Eigen's reductions may sum in another order when the same
  // numbers lie at other addresses.
  EXPECT_NEAR(serial.empirical.rms_m, parallel.empirical.rms_m, 1e-12 * serial.empirical.rms_m);
  EXPECT_NEAR(serial.empirical.rms_standard_error_m, parallel.empirical.rms_standard_error_m,
              1e-9 * serial.empirical.rms_standard_error_m);
  EXPECT_NEAR(serial.predicted.rms_m, parallel.predicted.rms_m, 1e-12 * serial.predicted.rms_m);
  EXPECT_GT(serial.empirical.rms_standard_error_m, 0.0);
}

TEST(RunTrials, ACancelStopsTheRemainingTrials) {
  study::TrialPlan plan = PlanOf(test::PlatePairScenario(), 40);
  plan.threads = 2;
  Reporter reporter;
  reporter.OnProgress([](const Progress& p) {
    return p.done >= 3 ? ProgressAction::kCancel : ProgressAction::kContinue;
  });
  int observed = 0;
  const bool finished = study::RunTrials(
      plan, [&](int, const pipeline::ProjectRun&, const sim::Truth&) { ++observed; }, reporter);
  EXPECT_FALSE(finished);
  EXPECT_EQ(observed, 3);
}

TEST(RunTrials, AFailingTrialIsRethrownAndItsSeedLogged) {
  study::TrialPlan plan = PlanOf(test::PlatePairScenario(), 5);
  plan.first_seed = 100;
  plan.threads = 2;
  plan.label = "broken";
  plan.prepare = [](io::Project& project, const sim::Truth& truth) {
    if (truth.seed == 103) project.control.clear();  // no datum: a rank defect
  };
  std::string log;
  Reporter reporter;
  reporter.OnLog([&](LogLevel, std::string_view text) { log += std::string(text) + "\n"; });
  EXPECT_THROW(study::RunTrials(
                   plan, [](int, const pipeline::ProjectRun&, const sim::Truth&) {}, reporter),
               Error);
  EXPECT_NE(log.find("broken: trial"), std::string::npos) << log;
  EXPECT_NE(log.find("trial 3 (seed 103) failed"), std::string::npos) << log;
}

TEST(RunTrials, RejectsAPlanWithoutTrials) {
  study::TrialPlan plan = PlanOf(test::PlatePairScenario(), 0);
  EXPECT_THROW(study::RunTrials(plan, [](int, const pipeline::ProjectRun&, const sim::Truth&) {}),
               InvalidArgumentError);
}

// A run whose adjusted targets are the truth plus `offsets` (world frame metres), moved by the
// similarity (scale, rotation, shift), each with covariance (scale · sigma)² I.
pipeline::ProjectRun FakeRun(const sim::Truth& truth, double scale, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& shift,
                             const std::vector<Eigen::Vector3d>& offsets, double sigma) {
  pipeline::ProjectRun run;
  for (std::size_t k = 0; k < truth.points.size(); ++k) {
    adjust::AdjustedPoint point;
    point.id = truth.points[k].id;
    point.point_in_world = scale * rotation * (truth.points[k].position_m + offsets[k]) + shift;
    point.covariance = Eigen::Matrix3d::Identity() * std::pow(scale * sigma, 2);
    point.has_covariance = true;
    run.adjustment.points.push_back(point);
  }
  run.adjustment.statistics.sigma0 = 1.0;
  return run;
}

pipeline::ProjectRun MovedRun(const sim::Truth& truth, double scale,
                              const std::vector<Eigen::Vector3d>& offsets, double sigma) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return FakeRun(truth, scale, rotation, Eigen::Vector3d(10, -4, 2), offsets, sigma);
}

TEST(PointPrecisionAccumulator, ASimilarityCopyOfTheTruthHasNoShapeError) {
  sim::Truth truth;
  for (int k = 0; k < 6; ++k) {
    truth.points.push_back({std::to_string(k), sim::PointRole::kTarget,
                            Eigen::Vector3d(std::cos(k), std::sin(2 * k), 0.3 * k), 0.0});
  }
  study::PointPrecisionAccumulator similarity(study::Alignment::kSimilarity);
  const std::vector<Eigen::Vector3d> none(truth.points.size(), Eigen::Vector3d::Zero());
  similarity.Add(MovedRun(truth, 0.25, none, 2e-3), truth);
  similarity.Add(MovedRun(truth, 4.0, none, 2e-3), truth);
  const study::PointPrecision result = similarity.Result();
  EXPECT_NEAR(result.empirical.rms_m, 0.0, 1e-12);
  // Covariances in the adjustment's units come back in metres through the similarity's scale.
  EXPECT_NEAR(result.predicted.rms_m, 2e-3, 1e-12);
  EXPECT_NEAR(result.predicted.rms_z_m, 2e-3, 1e-12);
}

TEST(PointPrecisionAccumulator, DirectComparisonMeasuresTheOffsets) {
  sim::Truth truth;
  for (int k = 0; k < 4; ++k) {
    truth.points.push_back(
        {std::to_string(k), sim::PointRole::kTarget, Eigen::Vector3d(k, k * k, 1.0), 0.0});
  }
  truth.points.push_back({"F", sim::PointRole::kForeground, Eigen::Vector3d(9, 9, 9), 0.0});
  // Offsets of 3 mm along z on every target (and a large one on the foreground point, which is
  // not a target and must not count).
  std::vector<Eigen::Vector3d> offsets(truth.points.size(), Eigen::Vector3d(0, 0, 3e-3));
  offsets.back() = Eigen::Vector3d(1, 1, 1);
  const pipeline::ProjectRun run =
      FakeRun(truth, 1.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), offsets, 1e-3);
  study::PointPrecisionAccumulator direct(study::Alignment::kNone);
  direct.Add(run, truth);
  direct.Add(run, truth);
  const study::PointPrecision result = direct.Result();
  EXPECT_EQ(result.points, 4);
  EXPECT_NEAR(result.empirical.rms_z_m, 3e-3, 1e-15);
  EXPECT_NEAR(result.empirical.rms_m, 3e-3 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(result.ratio, 3.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(result.object_size_m, (Eigen::Vector3d(3, 9, 1) - Eigen::Vector3d(0, 0, 1)).norm(),
              1e-12);
}

TEST(PointPrecisionAccumulator, HeldTargetsGiveNoRatioRatherThanNaN) {
  sim::Truth truth;
  for (int k = 0; k < 4; ++k) {
    truth.points.push_back(
        {std::to_string(k), sim::PointRole::kTarget, Eigen::Vector3d(k, k * k, 1.0), 0.0});
  }
  const std::vector<Eigen::Vector3d> none(truth.points.size(), Eigen::Vector3d::Zero());
  study::PointPrecisionAccumulator held(study::Alignment::kNone);
  for (int trial = 0; trial < 2; ++trial) {
    held.Add(FakeRun(truth, 1.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), none, 0.0),
             truth);
  }
  EXPECT_THROW(held.Result(), InvalidArgumentError);
}

TEST(PointPrecisionAccumulator, NeedsTwoTrialsAndEnoughTargets) {
  sim::Truth truth;
  truth.points.push_back({"A", sim::PointRole::kTarget, Eigen::Vector3d(0, 0, 0), 0.0});
  study::PointPrecisionAccumulator accumulator(study::Alignment::kNone);
  EXPECT_THROW(accumulator.Result(), InvalidArgumentError);
  EXPECT_THROW(accumulator.Add(MovedRun(truth, 1.0, {Eigen::Vector3d::Zero()}, 1e-3), truth),
               InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal
