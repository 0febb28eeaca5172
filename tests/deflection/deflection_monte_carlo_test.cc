// A zero-load and a loaded epoch against the reference, trial after trial: at zero load the
// per-point tests reject at the rate α and no more and their statistics follow the χ²(3) law;
// under load the errors of the displacements follow their predicted covariance; the undisturbed
// control is found congruent at the rate 1 − α.

#include <cmath>
#include <iostream>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "rtcal/deflection/deflection_analysis.h"
#include "rtcal/deflection/wing_simulation.h"

#include "wing_test_util.h"

namespace rtcal::deflection {
namespace {

// Bounds of a binomial count with n trials at rate p, ±k standard deviations.
std::pair<double, double> BinomialBounds(int n, double p, double k) {
  const double mean = n * p;
  const double sd = std::sqrt(n * p * (1.0 - p));
  return {mean - k * sd, mean + k * sd};
}

TEST(DeflectionMonteCarlo, ZeroLoadRejectsAtTheRateAlphaAndLoadedErrorsMatchCovariance) {
  constexpr int kTrials = 24;
  int tests = 0, rejected = 0, vertical_rejected = 0, congruence_rejected = 0, comparisons = 0;
  double sum_t = 0.0, sum_loaded = 0.0;
  int loaded = 0;
  double alpha = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const SimulatedWing wing = SimulateWing(
        testing::TestScenario({{"ref", 0.0}, {"Z", 0.0}, {"L", -1.0e-3}}, 5000 + 7 * trial));
    const DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
    alpha = analysis.alpha;
    const EpochComparison& zero = analysis.comparisons.at(0);
    for (const EpochComparison& c : analysis.comparisons) {
      ++comparisons;
      congruence_rejected += c.congruence.congruent ? 0 : 1;
    }
    for (const PointDisplacement& d : zero.points) {
      ++tests;
      rejected += d.significant ? 1 : 0;
      vertical_rejected += d.vertical_significant ? 1 : 0;
      sum_t += d.test_statistic;
    }
    const auto truth = testing::TrueDisplacements(wing, 2);
    for (const PointDisplacement& d : analysis.comparisons.at(1).points) {
      const Eigen::Vector3d error = d.displacement_m - truth.at(d.point_id);
      sum_loaded += error.dot(d.covariance.ldlt().solve(error));
      ++loaded;
    }
  }
  std::cout << "zero load: " << rejected << " of " << tests << " 3-D tests and "
            << vertical_rejected << " vertical tests reject at alpha " << alpha << ", mean T "
            << sum_t / tests << "; loaded: mean error form " << sum_loaded / loaded
            << " (3 expected); congruence rejected " << congruence_rejected << " of " << comparisons
            << "\n";
  // The points of one trial share the datum, so their tests are not quite independent; the
  // bounds are the binomial ±3.3σ (99.9 %) widened by √2 for that correlation.
  const auto [low, high] = BinomialBounds(tests, alpha, 3.3 * std::sqrt(2.0));
  EXPECT_GT(rejected, low) << rejected << " of " << tests;
  EXPECT_LT(rejected, high) << rejected << " of " << tests;
  EXPECT_GT(vertical_rejected, low) << vertical_rejected << " of " << tests;
  EXPECT_LT(vertical_rejected, high) << vertical_rejected << " of " << tests;
  // Mean of T: 3 for χ²(3); its standard error √(6 / tests), widened likewise.
  const double mean_t = sum_t / tests;
  EXPECT_NEAR(mean_t, 3.0, 3.3 * std::sqrt(2.0) * std::sqrt(6.0 / tests)) << mean_t;
  // Under load: (d − d_true)ᵀ Q_d⁻¹ (d − d_true) has the χ²(3) mean 3, the same bound.
  EXPECT_NEAR(sum_loaded / loaded, 3.0, 3.3 * std::sqrt(2.0) * std::sqrt(6.0 / loaded));
  // The congruence test, once per comparison: at most the binomial upper bound.
  EXPECT_LE(congruence_rejected, BinomialBounds(comparisons, alpha, 3.3).second);
}

}  // namespace
}  // namespace rtcal::deflection
