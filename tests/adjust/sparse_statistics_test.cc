// The statistics through the sparse form of the reduced system (a sparse Cholesky factor and the
// selected inverse on its pattern) against the dense form, on the same adjustments: both must give
// the same covariances, redundancy numbers and rank analysis to rounding. And the selected inverse
// itself against a dense inverse on a random sparse matrix.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"

#include "adjust/reduced_inverse.h"
#include "simulated_network.h"

namespace rtcal::adjust {
namespace {

using ::testing::HasSubstr;

double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// `sparse` against `dense` to 1e-9 relative; both zero for a held block (a fixed control point).
void ExpectSameCovariance(const Eigen::MatrixXd& sparse, const Eigen::MatrixXd& dense,
                          const std::string& what) {
  if (dense.norm() == 0.0) {
    EXPECT_EQ(sparse.norm(), 0.0) << what;
  } else {
    EXPECT_LT(RelativeDifference(sparse, dense), 1e-9) << what;
  }
}

// Solved by Ceres' sparse Schur in both forms, so that the estimates are the same and the start's
// rank analysis runs in the form asked for (rtcal's own minimiser steps through the dense form).
AdjustmentResult Adjust(const Network& network, AdjustmentOptions options, ReducedSystemForm form) {
  options.statistics_form = form;
  options.linear_solver = LinearSolver::kSparseSchur;
  return AdjustBundle(network, options);
}

void ExpectSameStatistics(const AdjustmentResult& dense, const AdjustmentResult& sparse) {
  EXPECT_EQ(dense.solver.statistics_form, "dense");
  EXPECT_EQ(sparse.solver.statistics_form, "sparse");
  EXPECT_EQ(dense.statistics.redundancy, sparse.statistics.redundancy);
  EXPECT_NEAR(dense.statistics.sigma0, sparse.statistics.sigma0, 1e-12 * dense.statistics.sigma0);
  ASSERT_EQ(dense.points.size(), sparse.points.size());
  for (std::size_t p = 0; p < dense.points.size(); ++p) {
    ASSERT_TRUE(sparse.points[p].has_covariance);
    ExpectSameCovariance(sparse.points[p].covariance, dense.points[p].covariance,
                         "point " + dense.points[p].id);
  }
  for (std::size_t i = 0; i < dense.images.size(); ++i) {
    ExpectSameCovariance(sparse.images[i].covariance, dense.images[i].covariance,
                         "image " + dense.images[i].id);
  }
  for (std::size_t c = 0; c < dense.cameras.size(); ++c) {
    if (dense.cameras[c].covariance.size() == 0) continue;
    ExpectSameCovariance(sparse.cameras[c].covariance, dense.cameras[c].covariance,
                         "camera " + std::to_string(c));
  }
  ASSERT_EQ(dense.residuals.size(), sparse.residuals.size());
  double redundancy_numbers = 0;
  for (std::size_t k = 0; k < dense.residuals.size(); ++k) {
    EXPECT_NEAR(sparse.residuals[k].redundancy, dense.residuals[k].redundancy, 1e-9) << k;
    EXPECT_NEAR(sparse.residuals[k].standardised, dense.residuals[k].standardised, 1e-7) << k;
    redundancy_numbers += sparse.residuals[k].redundancy;
  }
  EXPECT_NEAR(redundancy_numbers, sparse.statistics.redundancy,
              1e-6 * sparse.statistics.redundancy);
}

TEST(SparseStatistics, EqualsDenseOnASelfCalibratingNetworkWithControl) {
  test::NetworkSpec spec;
  spec.images = 16;
  spec.targets = 120;
  spec.self_calibration = true;
  spec.control_points = 4;
  spec.control_sigma_m = 0.002;  // weighted control
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  test::KeepNeighbouringRays(5, &simulated);
  const AdjustmentResult dense = Adjust(simulated.network, {}, ReducedSystemForm::kDense);
  const AdjustmentResult sparse = Adjust(simulated.network, {}, ReducedSystemForm::kSparse);
  ASSERT_TRUE(dense.solver.converged);
  ExpectSameStatistics(dense, sparse);
}

// A convergent network (every target in every image) in the sparse form, which the automatic
// choice never takes: its points each connect every image pair, and are computed block by block
// instead of batched against the dense Q_cc.
TEST(SparseStatistics, EqualsDenseOnAConvergentNetwork) {
  test::NetworkSpec spec;
  spec.images = 24;
  spec.targets = 60;
  spec.self_calibration = true;
  const test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  ExpectSameStatistics(Adjust(simulated.network, {}, ReducedSystemForm::kDense),
                       Adjust(simulated.network, {}, ReducedSystemForm::kSparse));
}

// The free network: the sparse rank analysis finds the seven datum directions and the held
// coordinates, and the inner-constraint S-transformation runs through the factor's solves.
TEST(SparseStatistics, EqualsDenseInAFreeNetwork) {
  test::NetworkSpec spec;
  spec.images = 14;
  spec.targets = 100;
  spec.control_points = 0;
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  test::KeepNeighbouringRays(6, &simulated);
  AdjustmentOptions options;
  options.datum.kind = DatumKind::kInnerConstraints;
  const AdjustmentResult dense = Adjust(simulated.network, options, ReducedSystemForm::kDense);
  const AdjustmentResult sparse = Adjust(simulated.network, options, ReducedSystemForm::kSparse);
  EXPECT_THAT(sparse.datum, HasSubstr("defect 7"));
  ExpectSameStatistics(dense, sparse);
}

// A defect that is no datum motion (an image with two points leaves two of its orientation
// parameters free): the sparse factor's check fails and the analysis names the image.
TEST(SparseStatistics, NamesARankDefectBeyondTheDatum) {
  const Network network =
      test::WithImageSeeingTwoPoints(test::SimulateConvergentNetwork(test::NetworkSpec{}), "weak");
  for (const ReducedSystemForm form : {ReducedSystemForm::kDense, ReducedSystemForm::kSparse}) {
    try {
      Adjust(network, {}, form);
      ADD_FAILURE() << "an image with two points was solved";
    } catch (const RankDefectError& e) {
      EXPECT_EQ(e.defect(), 2);
      EXPECT_THAT(e.what(), HasSubstr("image weak"));
    }
  }
}

// The selected inverse on a random sparse symmetric positive-definite matrix with held
// coordinates: every entry on the factor's pattern, the blocks off it (solved for) and the product
// with the whole inverse, against the dense inverse.
TEST(SelectedInverse, EqualsTheDenseInverse) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  constexpr int n = 90;
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      if ((i * 7 + j * 3) % 11 == 0 || j - i == 1) full(i, j) = full(j, i) = uniform(random);
    }
    full(j, j) = 4.0 + std::abs(uniform(random)) * std::pow(10.0, j % 5);  // units apart
  }
  const std::vector<int> held = {5, 40, 77};
  Eigen::SparseMatrix<double> upper =
      full.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  const internal::ReducedInverse dense = internal::ReducedInverse::Dense(full, held, 1);
  const internal::ReducedInverse sparse = internal::ReducedInverse::Sparse(upper, held);
  ASSERT_FALSE(sparse.dense());
  const Eigen::MatrixXd expected = dense.matrix();
  // The entries of the matrix's own pattern are the selected inverse's (on the factor's pattern).
  int selected = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (full(i, j) == 0.0) continue;
      EXPECT_NEAR(sparse.Block(i, 1, j, 1)(0, 0), expected(i, j), 1e-12 * expected.norm())
          << i << ", " << j;
      ++selected;
    }
  }
  EXPECT_GT(selected, 3 * n);
  // The whole matrix holds entries off the pattern: solved for.
  EXPECT_LT(RelativeDifference(sparse.Block(0, n, 0, n), expected), 1e-12);
  EXPECT_EQ(sparse.Block(5, 1, 0, n).norm(), 0.0);  // a held coordinate's row
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(n, 3);
  EXPECT_LT(RelativeDifference(sparse.Apply(rhs), expected * rhs), 1e-12);
  // Without the held coordinates the rest is regular; without them kept, it is not.
  int weakest = -2;
  EXPECT_TRUE(internal::SparseRegularWithout(upper, held, 1e-9, &weakest));
  EXPECT_EQ(weakest, -1);
  // Coordinate 12 nearly undetermined: its pivot is below the limit, and it is the one named.
  Eigen::MatrixXd weak = full;
  weak.row(12) *= 1e-6;
  weak.col(12) *= 1e-6;
  const Eigen::SparseMatrix<double> weak_upper =
      weak.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  EXPECT_FALSE(internal::SparseRegularWithout(weak_upper, held, 1e-9, &weakest));
  EXPECT_EQ(weakest, 12);
  // An exact zero stops the factorisation: not regular, no coordinate to name.
  Eigen::MatrixXd singular = full;
  singular.row(12).setZero();
  singular.col(12).setZero();
  const Eigen::SparseMatrix<double> singular_upper =
      singular.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  EXPECT_FALSE(internal::SparseRegularWithout(singular_upper, held, 1e-9, &weakest));
}

// Every coordinate held: nothing is inverted and the inverse is zero; a matrix that is not
// positive definite after the datum is a SolveError in both forms, never NaNs.
TEST(SelectedInverse, EverythingHeldIsZeroAndAnIndefiniteMatrixIsAnError) {
  Eigen::MatrixXd full(3, 3);
  full << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::SparseMatrix<double> upper =
      full.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  const internal::ReducedInverse held = internal::ReducedInverse::Sparse(upper, {0, 1, 2});
  EXPECT_EQ(held.Block(0, 3, 0, 3).norm(), 0.0);
  EXPECT_EQ(held.Apply(Eigen::MatrixXd::Ones(3, 2)).norm(), 0.0);
  Eigen::MatrixXd indefinite = full;
  indefinite(2, 2) = -5;
  const Eigen::SparseMatrix<double> indefinite_upper =
      indefinite.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  EXPECT_THROW(internal::ReducedInverse::Sparse(indefinite_upper, {}), SolveError);
  EXPECT_THROW(internal::ReducedInverse::Dense(indefinite, {}, 1), SolveError);
}

}  // namespace
}  // namespace rtcal::adjust
