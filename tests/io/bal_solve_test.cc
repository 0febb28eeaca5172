#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"
#include "rtcal/io/bal_file.h"
#include "rtcal/io/bal_network.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;

const fs::path kShrunkLadybug =
    fs::path(RTCAL_SHARED_DATA_DIR) / "bal" / "bal-ladybug-problem-49-7776-pre-shrink-1800.txt.bz2";

// Two threads, as the machines that run the tests have; the same for both solves compared, so
// that their sums run in the same order.
constexpr int kThreads = 2;

TEST(BalAdjustmentOptions, AreAFreeNetworkWithoutCovarianceOrSnooping) {
  BalSolveOptions options;
  options.num_threads = 3;
  options.max_iterations = 17;
  options.function_tolerance = 1e-5;
  options.parameter_tolerance = 1e-7;
  options.gradient_tolerance = 1e-9;
  options.linear_solver = adjust::LinearSolver::kSparseSchur;
  const adjust::AdjustmentOptions adjustment = BalAdjustmentOptions(options);
  EXPECT_EQ(adjustment.datum.kind, adjust::DatumKind::kInnerConstraints);
  EXPECT_TRUE(adjustment.datum.inner_constraint_points.empty());  // all points
  EXPECT_FALSE(adjustment.compute_covariance);
  EXPECT_FALSE(adjustment.data_snooping.enabled);
  EXPECT_FALSE(adjustment.estimate_variance_components);
  EXPECT_EQ(adjustment.robust_loss, adjust::RobustLoss::kNone);
  EXPECT_EQ(adjustment.linear_solver, adjust::LinearSolver::kSparseSchur);
  EXPECT_EQ(adjustment.num_threads, 3);
  EXPECT_EQ(adjustment.max_iterations, 17);
  EXPECT_EQ(adjustment.function_tolerance, 1e-5);
  EXPECT_EQ(adjustment.parameter_tolerance, 1e-7);
  EXPECT_EQ(adjustment.gradient_tolerance, 1e-9);
}

TEST(KeptObservations, AreTheNetworksImagePointsInTheirOrder) {
  const BalProblem problem = ReadBalProblem(kShrunkLadybug);
  BalNetwork converted = ToNetwork(problem);
  // Leave some out, as ToNetwork does for points behind their camera.
  converted.observation_index = {7, 3, 10000};
  const BalProblem kept = KeptObservations(problem, converted);
  ASSERT_EQ(kept.observations.size(), 3u);
  EXPECT_EQ(kept.observations[1].point_index, problem.observations[3].point_index);
  EXPECT_EQ(kept.observations[1].camera_index, problem.observations[3].camera_index);
  EXPECT_EQ(kept.observations[2].xy_px, problem.observations[10000].xy_px);
  EXPECT_EQ(kept.cameras, problem.cameras);
  EXPECT_EQ(kept.points, problem.points);

  converted.observation_index.push_back(static_cast<int>(problem.observations.size()));
  EXPECT_THROW(KeptObservations(problem, converted), InvalidArgumentError);
}

// The cost over a list of observations is the cost of a problem holding only those, to the bit
// (the solution's kept costs are computed so), and names an index out of range.
TEST(BalCost, OverAListIsTheCostOfTheKeptProblemToTheBit) {
  const BalProblem problem = ReadBalProblem(kShrunkLadybug);
  BalNetwork converted = ToNetwork(problem);
  EXPECT_EQ(BalCost(problem, converted.observation_index),
            BalCost(KeptObservations(problem, converted)));
  std::vector<int> all(problem.observations.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  EXPECT_EQ(BalCost(problem, all), BalCost(problem));
  converted.observation_index = {7, 3, 10000};
  EXPECT_EQ(BalCost(problem, converted.observation_index),
            BalCost(KeptObservations(problem, converted)));
  EXPECT_EQ(BalCost(problem, {}), 0.0);
  try {
    BalCost(problem, {0, -1});
    FAIL() << "no exception";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("[1]"), std::string::npos) << e.what();
  }
}

// The benchmark's path as it was before SolveBalProblem, spelt out: the network adjusted with the
// options the benchmark set field by field (tests/bench/adjust_bench.cc at its defaults), converted
// back, BAL's cost over the observations it kept. SolveBalProblem must reach the same cost.
TEST(SolveBalProblem, ReachesTheBenchmarksFinalCostOnTheShrunkLadybug) {
  const BalProblem problem = ReadBalProblem(kShrunkLadybug);
  const BalNetwork converted = ToNetwork(problem);
  adjust::AdjustmentOptions bench;
  bench.datum.kind = adjust::DatumKind::kInnerConstraints;
  bench.compute_covariance = false;
  bench.linear_solver = adjust::LinearSolver::kDenseSchur;
  bench.num_threads = kThreads;
  bench.max_iterations = 100;
  bench.function_tolerance = 1e-6;
  bench.parameter_tolerance = 1e-8;
  bench.gradient_tolerance = 1e-10;
  const adjust::AdjustmentResult result = adjust::AdjustBundle(converted.network, bench);
  const BalProblem bench_adjusted = FromAdjustment(problem, converted, result);
  const double bench_final_cost = BalCost(KeptObservations(bench_adjusted, converted));

  BalSolveOptions options;
  options.num_threads = kThreads;
  const BalSolution solution = SolveBalProblem(problem, options);
  // The same computation in the same order: equal to the last bits but for rounding the threads'
  // scheduling might bring (none was seen).
  EXPECT_DOUBLE_EQ(solution.final_cost_kept, bench_final_cost);
  EXPECT_EQ(solution.iterations, static_cast<int>(result.solver.iterations.size()) - 1);
  EXPECT_EQ(solution.solver.termination, result.solver.termination);
  EXPECT_TRUE(solution.solver.converged);
  // Its costs are BalCost's of what it returns.
  EXPECT_EQ(solution.initial_cost, BalCost(problem));
  EXPECT_EQ(solution.final_cost, BalCost(solution.adjusted));
  EXPECT_EQ(solution.initial_cost_kept, BalCost(KeptObservations(problem, converted)));
  EXPECT_EQ(solution.kept_observations, static_cast<int>(converted.observation_index.size()));
  EXPECT_EQ(solution.dropped_behind_camera, converted.dropped_behind_camera);
  EXPECT_EQ(solution.dropped_points, converted.dropped_points);
  EXPECT_EQ(solution.dropped_observations_of_dropped_points,
            converted.dropped_observations_of_dropped_points);
  // The solver's own cost is the same sum in its frame (rtcal's y down, σ = 1 px).
  EXPECT_NEAR(solution.solver.final_cost, solution.final_cost_kept,
              1e-9 * solution.final_cost_kept);
  // A solve, not a copy: the cost falls by orders of magnitude.
  EXPECT_LT(solution.final_cost, 0.1 * solution.initial_cost);
  EXPECT_GT(solution.adjustment_seconds, 0.0);
  EXPECT_GE(solution.adjustment_seconds, solution.solver.solve_seconds);
}

// The shrunk Ladybug's observations behind their camera are left out of the adjustment but count
// in BAL's cost over every observation: the two final costs differ by exactly their terms.
TEST(SolveBalProblem, CountsTheObservationsBehindTheirCameraInTheCostOverEveryObservation) {
  const BalProblem problem = ReadBalProblem(kShrunkLadybug);
  BalSolveOptions options;
  options.num_threads = kThreads;
  const BalSolution solution = SolveBalProblem(problem, options);
  EXPECT_GT(solution.dropped_behind_camera, 0);
  EXPECT_EQ(solution.kept_observations + solution.dropped_behind_camera +
                solution.dropped_observations_of_dropped_points,
            static_cast<int>(problem.observations.size()));

  std::vector<bool> kept(problem.observations.size(), false);
  for (const int i : ToNetwork(problem).observation_index) kept[static_cast<std::size_t>(i)] = true;
  double left_out_cost = 0.0;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    if (kept[i]) continue;
    const BalObservation& observation = problem.observations[i];
    left_out_cost += 0.5 * (BalProject(solution.adjusted.cameras[observation.camera_index],
                                       solution.adjusted.points[observation.point_index]) -
                            observation.xy_px)
                               .squaredNorm();
  }
  EXPECT_GT(left_out_cost, 0.0);
  EXPECT_NEAR(solution.final_cost - solution.final_cost_kept, left_out_cost,
              1e-9 * solution.final_cost);
}

}  // namespace
}  // namespace rtcal::io
