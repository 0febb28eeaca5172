#include "rtcal/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal {
namespace {

// Reference values from the standard tables (Abramowitz & Stegun 26.2, 26.7, 26.4), which tabulate
// the distributions to more digits than these tests need.
TEST(NormalQuantile, MatchesTables) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.9995), 3.290526731491926, 1e-11);  // Baarda's α0 = 0.1 %
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-9);
}

TEST(NormalQuantile, InvertsTheDistributionFunction) {
  for (double p : {1e-8, 0.001, 0.02, 0.1, 0.3, 0.6, 0.9, 0.99, 0.99999}) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)), p, 1e-13 + 1e-11 * p) << p;
  }
}

// Šidák's level: n independent tests at α0 reject none with probability (1 − α0)^n = 1 − α.
TEST(SidakLevel, KeepsTheFamilyWiseLevel) {
  EXPECT_DOUBLE_EQ(SidakLevel(0.05, 1), 0.05);
  for (const int n : {2, 38, 344, 100000}) {
    const double level = SidakLevel(0.05, n);
    EXPECT_NEAR(std::pow(1.0 - level, n), 0.95, 1e-12) << n;
    EXPECT_GT(level, 0.05 / n);  // above Bonferroni's
    EXPECT_LT(level, 0.05 / n * 1.03);
  }
  EXPECT_THROW(SidakLevel(0.0, 10), InvalidArgumentError);
  EXPECT_THROW(SidakLevel(0.05, 0), InvalidArgumentError);
}

TEST(StudentTQuantile, MatchesTables) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706204736, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.302652730, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 5), 2.570581836, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.995, 10), 3.169272673, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.9995, 30), 3.645958635, 1e-5);
  EXPECT_NEAR(StudentTQuantile(0.025, 20), -2.085963447, 1e-6);
  // Large ν tends to the normal quantile.
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), NormalQuantile(0.975), 1e-6);
}

TEST(ChiSquareQuantile, MatchesTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.95, 10), 18.307038, 18.307 * 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.05, 10), 3.940299, 3.94 * 3e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 100), 129.561197, 129.56 * 1e-4);
}

TEST(ChiSquare, DistributionFunctionMatchesClosedForms) {
  // χ²(2): 1 − e^(−x/2); χ²(1): erf(√(x/2)); χ²(3): erf(√(x/2)) − √(2x/π)·e^(−x/2).
  for (const double x : {0.1, 1.0, 3.0, 7.8, 20.0}) {
    EXPECT_NEAR(ChiSquareCdf(x, 2), 1.0 - std::exp(-0.5 * x), 1e-12) << x;
    EXPECT_NEAR(ChiSquareCdf(x, 1), std::erf(std::sqrt(0.5 * x)), 1e-12) << x;
    EXPECT_NEAR(ChiSquareCdf(x, 3),
                std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / kPi) * std::exp(-0.5 * x), 1e-12)
        << x;
  }
}

TEST(ChiSquare, QuantileInvertsTheDistributionFunction) {
  // Exact up to kExactChiSquareDof; the Wilson–Hilferty branch above it within its stated 3e-4.
  // Relative to the nearer tail, down to tails of 1e-9.
  for (const double dof : {0.5, 1.0, 2.0, 3.0, 10.0, 75.0, kExactChiSquareDof}) {
    for (const double p : {1e-9, 0.005, 0.01, 0.5, 0.95, 0.999, 1.0 - 1e-9}) {
      EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, dof), dof), p,
                  1e-9 * std::min(p, 1.0 - p) + 1e-15)
          << dof << " " << p;
    }
  }
  // χ²(1) quantile is the squared normal quantile.
  const double z = NormalQuantile(0.975);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), z * z, 1e-8);
  EXPECT_THROW(ChiSquareQuantile(1.0, 3), InvalidArgumentError);
}

TEST(FisherDistribution, MatchesClosedFormsAndInverts) {
  // F(2, 2): x / (1 + x); F(1, ν) = t(ν)²; F(h, ∞) → χ²(h) / h.
  for (const double x : {0.2, 1.0, 4.0}) {
    EXPECT_NEAR(FisherCdf(x, 2, 2), x / (1.0 + x), 1e-12) << x;
  }
  const double t = StudentTQuantile(0.975, 30);
  EXPECT_NEAR(FisherQuantile(0.95, 1, 30), t * t, 1e-4);  // Hill's t is good to 1e-6
  EXPECT_NEAR(FisherQuantile(0.95, 77, 1e7), ChiSquareQuantile(0.95, 77) / 77, 1e-4);
  for (const double p : {0.05, 0.5, 0.99}) {
    EXPECT_NEAR(FisherCdf(FisherQuantile(p, 77, 122), 77, 122), p, 1e-10);
  }
}

TEST(ChiSquare, ApproximationAboveTheExactRangeAgreesWithTheDistributionFunction) {
  for (const double dof : {101.0, 500.0, 5000.0}) {
    for (const double p : {0.005, 0.5, 0.995}) {
      const double q = ChiSquareQuantile(p, dof);
      // dF/dx · Δx: a relative error e in x moves F by about e · x · density ≤ e · √dof.
      EXPECT_NEAR(ChiSquareCdf(q, dof), p, 3e-4 * std::sqrt(dof)) << dof << " " << p;
    }
  }
}

// The median of the magnitudes times 1/Φ⁻¹(¾); on normal deviations of σ 2 with a tenth of them
// blunders of 100σ it stays near σ: the blunders take the median to the magnitudes' 5/9 quantile,
// 1.13 σ, where the plain RMS would be 32 σ.
TEST(Statistics, RobustSigmaIsTheNormalScaleOfTheMedianDeviation) {
  EXPECT_DOUBLE_EQ(RobustSigma({-3.0, 1.0, 2.0, -4.0, 10.0}), 1.4826 * 3.0);
  EXPECT_DOUBLE_EQ(RobustSigma({-1.0, 2.0}), 1.4826 * 1.5);
  EXPECT_EQ(RobustSigma({}), 0.0);
  EXPECT_NEAR(1.4826, 1.0 / NormalQuantile(0.75), 1e-4);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::vector<double> deviations;
  for (int i = 0; i < 20000; ++i) deviations.push_back(i % 10 == 0 ? 200.0 : noise(random));
  EXPECT_NEAR(RobustSigma(deviations), 2.0 * 1.135, 0.05);
}

TEST(Statistics, RejectsImpossibleArguments) {
  EXPECT_THROW(NormalQuantile(0.0), InvalidArgumentError);
  EXPECT_THROW(NormalQuantile(1.0), InvalidArgumentError);
  EXPECT_THROW(StudentTQuantile(0.5, 0), InvalidArgumentError);
  EXPECT_THROW(ChiSquareQuantile(0.5, -1), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal
