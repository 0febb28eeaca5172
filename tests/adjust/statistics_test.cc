// Statistical consistency of the bundle adjustment: Monte Carlo against the predicted precision,
// σ0 and the χ² test's false-alarm rate, data snooping of injected blunders, and variance
// components.

#include "rtcal/core/statistics.h"

#include <cmath>
#include <iostream>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"

#include "simulated_network.h"

namespace rtcal::adjust {
namespace {

/// The two-sided interval holding `count` of `trials` Bernoulli(p) successes with probability
/// ≥ 1 − alpha (each tail ≤ alpha / 2), from the binomial distribution itself.
std::pair<int, int> BinomialInterval(int trials, double p, double alpha) {
  std::vector<double> pmf(static_cast<std::size_t>(trials) + 1);
  for (int k = 0; k <= trials; ++k) {
    pmf[static_cast<std::size_t>(k)] =
        std::exp(std::lgamma(trials + 1.0) - std::lgamma(k + 1.0) - std::lgamma(trials - k + 1.0) +
                 k * std::log(p) + (trials - k) * std::log1p(-p));
  }
  int low = 0;
  double tail = 0.0;
  while (tail + pmf[static_cast<std::size_t>(low)] <= alpha / 2.0)
    tail += pmf[static_cast<std::size_t>(low++)];
  int high = trials;
  tail = 0.0;
  while (tail + pmf[static_cast<std::size_t>(high)] <= alpha / 2.0)
    tail += pmf[static_cast<std::size_t>(high--)];
  return {low, high};
}

struct MonteCarloOutcome {
  double empirical_rms_m = 0.0;  ///< RMS point error against the truth, per coordinate.
  double predicted_rms_m = 0.0;  ///< RMS predicted standard error, per coordinate.
  double mean_variance_factor = 0.0;
  int redundancy_sum = 0;
  int chi_square_rejections = 0;
  double empirical_c_sigma = 0.0;
  double predicted_c_sigma = 0.0;
};

MonteCarloOutcome RunMonteCarlo(const test::NetworkSpec& spec, const AdjustmentOptions& options,
                                int trials) {
  const test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  // Start every trial at the truth (the solution does not depend on the start; this keeps the
  // trials fast) so that the free network's inner constraints refer to the true coordinates.
  Network network = simulated.truth;
  std::mt19937_64 random(spec.seed + 1000);
  MonteCarloOutcome outcome;
  double error_sum = 0.0;
  double variance_sum = 0.0;
  double c_error_sum = 0.0;
  double c_variance_sum = 0.0;
  int coordinates = 0;
  for (int trial = 0; trial < trials; ++trial) {
    test::RedrawImageNoise(simulated, spec.image_sigma_m, random, &network);
    const AdjustmentResult result = AdjustBundle(network, options);
    for (std::size_t p = 0; p < static_cast<std::size_t>(spec.targets); ++p) {
      error_sum += (result.points[p].point_in_world - simulated.true_points[p]).squaredNorm();
      variance_sum += result.points[p].covariance.trace();
      coordinates += 3;
    }
    if (!network.cameras[0].free_parameters.empty()) {
      c_error_sum += std::pow(result.cameras[0].model.c_m() - test::SimulatedCamera().c_m(), 2);
      c_variance_sum += result.cameras[0].covariance(0, 0);
    }
    outcome.mean_variance_factor +=
        result.statistics.sigma0 * result.statistics.sigma0 * result.statistics.redundancy;
    outcome.redundancy_sum += result.statistics.redundancy;
    outcome.chi_square_rejections += result.statistics.chi_square_passed ? 0 : 1;
  }
  outcome.empirical_rms_m = std::sqrt(error_sum / coordinates);
  outcome.predicted_rms_m = std::sqrt(variance_sum / coordinates);
  outcome.mean_variance_factor /= outcome.redundancy_sum;
  outcome.empirical_c_sigma = std::sqrt(c_error_sum / trials);
  outcome.predicted_c_sigma = std::sqrt(c_variance_sum / trials);
  std::cout << "[ monte carlo ] " << trials << " trials: RMS point error "
            << outcome.empirical_rms_m * 1e3 << " mm, predicted " << outcome.predicted_rms_m * 1e3
            << " mm, ratio " << outcome.empirical_rms_m / outcome.predicted_rms_m
            << "; pooled sigma0^2 " << outcome.mean_variance_factor << "; chi-square rejections "
            << outcome.chi_square_rejections << '\n';
  return outcome;
}

test::NetworkSpec SmallNetwork() {
  test::NetworkSpec spec;
  spec.images = 8;
  spec.targets = 40;
  spec.control_points = 4;
  spec.control_sigma_m = 0.0;
  spec.image_sigma_m = 1e-6;
  spec.seed = 11;
  return spec;
}

constexpr int kTrials = 200;

TEST(MonteCarlo, ControlledNetworkScatterMatchesPredictionAndChiSquareHoldsItsAlpha) {
  const test::NetworkSpec spec = SmallNetwork();
  AdjustmentOptions options;
  options.chi_square_alpha = 0.05;
  const MonteCarloOutcome outcome = RunMonteCarlo(spec, options, kTrials);
  EXPECT_NEAR(outcome.empirical_rms_m / outcome.predicted_rms_m, 1.0, 0.10);
  // Pooled σ0² over all trials against its own 99 % interval.
  const double dof = outcome.redundancy_sum;
  EXPECT_GE(outcome.mean_variance_factor, ChiSquareQuantile(0.005, dof) / dof);
  EXPECT_LE(outcome.mean_variance_factor, ChiSquareQuantile(0.995, dof) / dof);
  // The χ² test rejects correct data at its α (within the binomial 99.9 % interval).
  const auto [low, high] = BinomialInterval(kTrials, options.chi_square_alpha, 0.001);
  EXPECT_GE(outcome.chi_square_rejections, low);
  EXPECT_LE(outcome.chi_square_rejections, high);
}

TEST(MonteCarlo, FreeNetworkScatterMatchesTheInnerConstraintCovariance) {
  test::NetworkSpec spec = SmallNetwork();
  spec.control_points = 0;
  AdjustmentOptions options;
  options.datum.kind = DatumKind::kInnerConstraints;
  const MonteCarloOutcome outcome = RunMonteCarlo(spec, options, kTrials);
  EXPECT_NEAR(outcome.empirical_rms_m / outcome.predicted_rms_m, 1.0, 0.10);
}

TEST(MonteCarlo, SelfCalibrationPrincipalDistanceScatterMatchesItsSigma) {
  test::NetworkSpec spec = SmallNetwork();
  spec.self_calibration = true;
  AdjustmentOptions options;
  const MonteCarloOutcome outcome = RunMonteCarlo(spec, options, kTrials);
  EXPECT_NEAR(outcome.empirical_rms_m / outcome.predicted_rms_m, 1.0, 0.10);
  // 200 draws of one parameter: the sample σ has a relative uncertainty of 1/√400 = 5 %.
  EXPECT_NEAR(outcome.empirical_c_sigma / outcome.predicted_c_sigma, 1.0, 0.20);
}

TEST(DataSnooping, FindsInjectedBlundersWithoutFalseRemovals) {
  for (const unsigned seed : {3u, 4u, 5u}) {
    test::NetworkSpec spec;
    spec.seed = seed;
    const test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
    Network network = simulated.network;
    // 3 % of the image points, 10–50 σ in one coordinate.
    std::mt19937_64 random(seed);
    std::uniform_int_distribution<std::size_t> pick(0, network.image_points.size() - 1);
    std::uniform_real_distribution<double> size(10.0, 50.0);
    std::set<std::size_t> blunders;
    while (blunders.size() < network.image_points.size() * 3 / 100) blunders.insert(pick(random));
    for (const std::size_t k : blunders) {
      const double sign = random() % 2 == 0 ? 1.0 : -1.0;
      network.image_points[k].point_in_image_m[static_cast<int>(random() % 2)] +=
          sign * size(random) * spec.image_sigma_m;
    }
    AdjustmentOptions options;
    options.data_snooping.enabled = true;
    // Per-test α for ~2000 tests: a family-wise false-alarm probability of about 2 %.
    options.data_snooping.alpha = 1e-5;
    // One at a time (Baarda), then as many per round as share no image or point: the same
    // blunders, in fewer rounds.
    std::vector<int> solves;
    for (const int per_round : {1, 0}) {
      options.data_snooping.max_per_round = per_round;
      const AdjustmentResult result = AdjustBundle(network, options);
      std::set<std::size_t> removed;
      for (const RemovedObservation& r : result.removed) {
        EXPECT_EQ(r.kind, ObservationKind::kImagePoint);
        removed.insert(static_cast<std::size_t>(r.index));
      }
      EXPECT_EQ(removed, blunders) << "seed " << seed << ", per round " << per_round;
      EXPECT_TRUE(result.statistics.chi_square_passed) << "sigma0 " << result.statistics.sigma0;
      // What is left passes every w-test.
      const double critical = NormalQuantile(1.0 - options.data_snooping.alpha / 2.0);
      EXPECT_DOUBLE_EQ(result.statistics.w_critical, critical);
      for (const Residual& r : result.residuals) EXPECT_LE(std::abs(r.standardised), critical);
      solves.push_back(result.solver.solves);
    }
    EXPECT_EQ(solves[0], static_cast<int>(blunders.size()) + 1) << "seed " << seed;
    EXPECT_LE(2 * solves[1], solves[0]) << "seed " << seed;
  }
}

// A blunder-free network of 24 images and 300 targets (about 14,000 w-tests): at α = 0.001 per
// test snooping removes good observations by the dozen; at α = 0.05 for the family (Šidák) it
// removes none or one, and the χ² test passes.
TEST(DataSnooping, AFamilyWiseLevelLeavesABlunderFreeNetworkAlone) {
  test::NetworkSpec spec;
  spec.images = 24;
  spec.targets = 300;
  spec.seed = 6;
  const Network network = test::SimulateConvergentNetwork(spec).network;
  AdjustmentOptions options;
  options.num_threads = 1;
  options.data_snooping.enabled = true;
  options.data_snooping.max_per_round = 0;
  const AdjustmentResult per_test = AdjustBundle(network, options);
  EXPECT_GE(per_test.removed.size(), 5u);

  options.data_snooping.alpha = 0.05;
  options.data_snooping.level = SnoopingLevel::kFamily;
  const AdjustmentResult family = AdjustBundle(network, options);
  EXPECT_LE(family.removed.size(), 1u);
  EXPECT_TRUE(family.statistics.chi_square_passed) << "sigma0 " << family.statistics.sigma0;
  int tests = 0;
  for (const Residual& r : family.residuals) tests += r.redundancy > 0 ? 1 : 0;
  EXPECT_NEAR(family.statistics.w_alpha, 1.0 - std::pow(0.95, 1.0 / family.residuals.size()),
              1e-12);
  EXPECT_GT(family.statistics.w_critical, 4.5);  // Φ⁻¹(1 − 1.8e-6) for n ≈ 14,000
  EXPECT_GT(tests, 10000);
}

TEST(Residuals, RedundancyNumbersSumToTheRedundancy) {
  const test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(SmallNetwork());
  const AdjustmentResult result = AdjustBundle(simulated.network);
  double sum = 0.0;
  for (const Residual& r : result.residuals) {
    EXPECT_GE(r.redundancy, 0.0);
    EXPECT_LE(r.redundancy, 1.0);
    EXPECT_TRUE(std::isfinite(r.standardised));
    EXPECT_GT(r.minimal_detectable_blunder, r.sigma);
    sum += r.redundancy;
  }
  // trace(Q_vv P) = n − u: an identity of least squares the covariance must satisfy.
  EXPECT_NEAR(sum, result.statistics.redundancy, 1e-6 * result.statistics.redundancy);
}

TEST(VarianceComponents, RecoverAWronglyStatedImageSigma) {
  test::NetworkSpec spec;
  spec.control_points = 8;
  spec.control_sigma_m = 0.003;
  spec.image_sigma_m = 1e-6;
  spec.seed = 21;
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  // The image points are stated twice as good as they are.
  for (ImagePointObservation& o : simulated.network.image_points) o.sigma_m = 0.5e-6;
  AdjustmentOptions options;
  options.estimate_variance_components = true;
  const AdjustmentResult result = AdjustBundle(simulated.network, options);
  ASSERT_GE(result.variance_components.size(), 2u);
  EXPECT_THAT(result.variance_components[0].group, ::testing::HasSubstr("image points"));
  // ~1400 image coordinates: the factor's relative uncertainty is about 1/√(2·r) ≈ 2 %.
  EXPECT_NEAR(result.variance_components[0].factor, 2.0, 0.1);
  EXPECT_EQ(result.variance_components[1].group, "control");
  EXPECT_NEAR(result.statistics.sigma0, 1.0, 0.05);
}

}  // namespace
}  // namespace rtcal::adjust
