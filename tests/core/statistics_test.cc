#include "rtcal/core/statistics.h"

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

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

TEST(Statistics, RejectsImpossibleArguments) {
  EXPECT_THROW(NormalQuantile(0.0), InvalidArgumentError);
  EXPECT_THROW(NormalQuantile(1.0), InvalidArgumentError);
  EXPECT_THROW(StudentTQuantile(0.5, 0), InvalidArgumentError);
  EXPECT_THROW(ChiSquareQuantile(0.5, -1), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal
