// The threaded Cholesky factorisation of the reduced system against Eigen's LLT.
#include "adjust/dense_cholesky.h"

#include <cstring>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace rtcal::adjust::internal {
namespace {

// A symmetric positive definite matrix whose condition grows with n, as a camera system's does.
Eigen::MatrixXd SymmetricPositiveDefinite(int n, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd s = a * a.transpose();
  s.diagonal().array() += 1e-3 * n;
  return s;
}

// Sizes below, at and across the block (64 columns), and a camera system's (49 × 9).
TEST(FactorUpper, EqualsEigensFactorAndIsTheSameOnAnyNumberOfThreads) {
  for (const int n : {1, 5, 63, 64, 65, 130, 200, 441}) {
    const Eigen::MatrixXd s = SymmetricPositiveDefinite(n, static_cast<unsigned>(n));
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> eigen(s);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    const Eigen::MatrixXd expected = eigen.matrixU();
    Eigen::MatrixXd one_thread;
    for (const int threads : {1, 2, 3, 8}) {
      Eigen::MatrixXd a = s;
      a.triangularView<Eigen::StrictlyLower>().setConstant(7.0);  // must stay as it is
      ASSERT_TRUE(FactorUpper(a, threads)) << n;
      const Eigen::MatrixXd u = a.triangularView<Eigen::Upper>();
      EXPECT_LT((u - expected).norm(), 1e-12 * expected.norm()) << n << ", " << threads;
      EXPECT_TRUE((a.triangularView<Eigen::StrictlyLower>().toDenseMatrix().array() ==
                   Eigen::MatrixXd(
                       Eigen::MatrixXd::Constant(n, n, 7.0).triangularView<Eigen::StrictlyLower>())
                       .array())
                      .all());
      if (threads == 1) {
        one_thread = u;
      } else {
        EXPECT_EQ(std::memcmp(u.data(), one_thread.data(), sizeof(double) * u.size()), 0)
            << "n = " << n << ": " << threads << " threads changed the factor's bits";
      }
    }
  }
}

// Not positive definite, in the first block or only in a later one: false, as Eigen's info().
TEST(FactorUpper, RefusesAMatrixThatIsNotPositiveDefinite) {
  for (const int bad : {3, 150}) {
    Eigen::MatrixXd s = SymmetricPositiveDefinite(200, 7);
    // Row and column `bad` made a copy of row and column 0 scaled: rank-deficient there.
    s.row(bad) = 2.0 * s.row(0);
    s.col(bad) = 2.0 * s.col(0);
    s(bad, bad) = 4.0 * s(0, 0) - 1.0;
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> eigen(s);
    ASSERT_NE(eigen.info(), Eigen::Success);
    for (const int threads : {1, 2}) {
      Eigen::MatrixXd a = s;
      EXPECT_FALSE(FactorUpper(a, threads)) << "row " << bad << ", " << threads << " threads";
    }
  }
}

TEST(SolveWithUpperFactor, SolvesEachColumnAsEigenDoes) {
  const Eigen::MatrixXd s = SymmetricPositiveDefinite(300, 3);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(300, 37);
  Eigen::MatrixXd factor = s;
  ASSERT_TRUE(FactorUpper(factor, 2));
  for (const int threads : {1, 2, 5}) {
    Eigen::MatrixXd x = b;
    SolveWithUpperFactor(factor, x, threads);
    EXPECT_LT((s * x - b).norm(), 1e-9 * b.norm()) << threads;
    EXPECT_LT((x - s.llt().solve(b)).norm(), 1e-9 * x.norm()) << threads;
  }
  Eigen::VectorXd v = b.col(0);
  SolveWithUpperFactor(factor, v, 1);
  EXPECT_LT((s * v - b.col(0)).norm(), 1e-9 * b.col(0).norm());
}

}  // namespace
}  // namespace rtcal::adjust::internal
