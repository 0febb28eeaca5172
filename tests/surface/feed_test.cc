#include "rtcal/surface/feed.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"

#include "synthetic_dish.h"

namespace rtcal::surface {
namespace {

using testing::DishScenario;
using testing::MakeDish;
using testing::TruthOf;

// The design: a 12 m, f = 4.8 m dish on the site axes. The built one sits 12 mm off in x, 7 mm
// low, its axis turned 2 mrad towards +x and 1 mrad towards −y, f 9 mm short.
DishScenario Built() {
  DishScenario s;
  s.vertex_m = {0.012, 0.0, -0.007};
  s.tilt_y_rad = 2e-3;  // about y: the axis leans towards +x
  s.tilt_x_rad = 1e-3;  // about x: the axis leans towards −y
  s.focal_length_m = 4.791;
  return s;
}

Paraboloid Design() {
  Paraboloid design;
  design.focal_length_m = 4.8;
  return design;
}

ParaboloidFitOptions NoSnooping() {
  ParaboloidFitOptions options;
  options.snooping_alpha = 0;
  return options;
}

TEST(FeedPosition, ExactPointsGiveTheBuiltGeometry) {
  DishScenario s = Built();
  s.noise_m = 1e-9;
  std::mt19937 rng(1);
  const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), NoSnooping());
  const FeedPosition feed = FeedPositionFrom(fit, Design());
  const Paraboloid truth = TruthOf(s);
  const Eigen::Vector3d focus = truth.vertex_m + truth.focal_length_m * truth.Axis();
  EXPECT_LT((feed.vertex_shift.value - s.vertex_m).norm(), 1e-7);
  EXPECT_NEAR(feed.axis_tilt.value[0], std::atan2(truth.Axis().x(), truth.Axis().z()), 1e-8);
  EXPECT_NEAR(feed.axis_tilt.value[1], std::atan2(truth.Axis().y(), truth.Axis().z()), 1e-8);
  EXPECT_NEAR(feed.axis_tilt.value[0], 2e-3, 1e-8);
  EXPECT_LT(feed.axis_tilt.value[1], 0);
  EXPECT_LT((feed.focus_shift.value - (focus - Eigen::Vector3d(0, 0, 4.8))).norm(), 1e-7);
  EXPECT_NEAR(feed.focal_length_change.value[0], -0.009, 1e-8);
  // The design sits on the site axes: both frames give the same shift.
  EXPECT_LT((feed.focus_shift_site.value - feed.focus_shift.value).norm(), 1e-12);
  EXPECT_LT((feed.focus_site.value - focus).norm(), 1e-7);
  EXPECT_LT((feed.design_focus_site - Eigen::Vector3d(0, 0, 4.8)).norm(), 1e-15);
}

TEST(FeedPosition, DesignAxesTurnedAwayFromTheSiteFrameAreUsed) {
  DishScenario s = Built();
  s.noise_m = 1e-9;
  std::mt19937 rng(2);
  const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), NoSnooping());
  // The same geometry seen from a site frame turned 30° about z and shifted: the design-axes
  // figures do not change; the site figures turn with the frame.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d shift(100, -40, 3);
  ParaboloidFit moved = fit;
  moved.paraboloid.vertex_m = turn * fit.paraboloid.vertex_m + shift;
  moved.paraboloid.data_from_dish = turn * fit.paraboloid.data_from_dish;
  Paraboloid design = Design();
  design.vertex_m = shift;
  design.data_from_dish = turn;
  const FeedPosition a = FeedPositionFrom(fit, Design());
  const FeedPosition b = FeedPositionFrom(moved, design);
  EXPECT_LT((a.vertex_shift.value - b.vertex_shift.value).norm(), 1e-9);
  EXPECT_LT((a.focus_shift.value - b.focus_shift.value).norm(), 1e-9);
  EXPECT_LT((a.axis_tilt.value - b.axis_tilt.value).norm(), 1e-12);
  EXPECT_LT((turn * a.focus_shift_site.value - b.focus_shift_site.value).norm(), 1e-9);
  // The covariance is the fit's, carried into the design axes: it does not depend on the site.
  EXPECT_LT((a.covariance - b.covariance).norm(), 1e-6 * a.covariance.norm());
}

// Monte Carlo: over many noisy surveys of the same dish, each figure's scatter about the truth
// matches its predicted σ (normalised errors of unit RMS within their sampling bounds).
TEST(FeedPosition, StandardErrorsMatchTheScatterOfRepeatedSurveys) {
  DishScenario s = Built();
  s.points = 200;
  s.noise_m = 1e-3;
  const Paraboloid truth = TruthOf(s);
  const Eigen::Vector3d focus = truth.vertex_m + truth.focal_length_m * truth.Axis();
  Eigen::Matrix<double, 8, 1> true_figures;
  true_figures << s.vertex_m, std::atan2(truth.Axis().x(), truth.Axis().z()),
      std::atan2(truth.Axis().y(), truth.Axis().z()), focus - Eigen::Vector3d(0, 0, 4.8);
  constexpr int kRuns = 300;
  Eigen::Matrix<double, 8, 1> square_sum = Eigen::Matrix<double, 8, 1>::Zero();
  std::mt19937 rng(7);
  for (int run = 0; run < kRuns; ++run) {
    const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), NoSnooping());
    const FeedPosition feed = FeedPositionFrom(fit, Design());
    Eigen::Matrix<double, 8, 1> value;
    value << feed.vertex_shift.value, feed.axis_tilt.value, feed.focus_shift.value;
    const Eigen::Matrix<double, 8, 1> sigma = feed.covariance.diagonal().cwiseSqrt();
    square_sum += ((value - true_figures).cwiseQuotient(sigma)).cwiseAbs2();
  }
  // Σ z² ~ χ²(kRuns): the RMS of z lies within the two-sided 0.1 % bounds of √(χ²/n).
  const double lower = std::sqrt(ChiSquareQuantile(0.0005, kRuns) / kRuns);
  const double upper = std::sqrt(ChiSquareQuantile(0.9995, kRuns) / kRuns);
  for (int k = 0; k < 8; ++k) {
    const double rms = std::sqrt(square_sum[k] / kRuns);
    EXPECT_GT(rms, lower) << FeedFigureName(k);
    EXPECT_LT(rms, upper) << FeedFigureName(k);
  }
}

TEST(FeedPosition, ARefusedDesign) {
  DishScenario s = Built();
  std::mt19937 rng(3);
  const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), NoSnooping());
  Paraboloid flat = Design();
  flat.focal_length_m = 0;
  EXPECT_THROW(FeedPositionFrom(fit, flat), InvalidArgumentError);
  Paraboloid upside_down = Design();
  upside_down.data_from_dish = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_THROW(FeedPositionFrom(fit, upside_down), InvalidArgumentError);
}

TEST(FocalLengthComparison, DifferenceOverTheCombinedSigma) {
  // Ohio State: 17.687 ± 0.043 ft against the published 17.70 ± 0.02 ft.
  const double ft = 0.3048;
  const FocalLengthComparison c =
      CompareFocalLengths(17.687 * ft, 0.043 * ft, 17.70 * ft, 0.02 * ft);
  EXPECT_NEAR(c.difference_m, -0.013 * ft, 1e-12);
  EXPECT_NEAR(c.sigma_m, std::hypot(0.043, 0.02) * ft, 1e-12);
  EXPECT_NEAR(c.test_value, 0.013 / std::hypot(0.043, 0.02), 1e-9);
  EXPECT_NEAR(c.critical_value, 1.959964, 1e-6);
  EXPECT_TRUE(c.consistent);
  // Against the design (no σ of its own): 0.313 ft off at σ 0.043 ft is 7.3σ.
  const FocalLengthComparison d = CompareFocalLengths(17.687 * ft, 0.043 * ft, 18 * ft, 0);
  EXPECT_NEAR(d.test_value, 0.313 / 0.043, 1e-9);
  EXPECT_FALSE(d.consistent);
  EXPECT_TRUE(CompareFocalLengths(1, 0, 1, 0).consistent);
  EXPECT_FALSE(CompareFocalLengths(1, 0, 1.1, 0).consistent);
  EXPECT_THROW(CompareFocalLengths(1, -1, 1, 0), InvalidArgumentError);
  EXPECT_THROW(CompareFocalLengths(1, 0.1, 1, 0, 0), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::surface
