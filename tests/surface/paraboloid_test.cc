#include "rtcal/surface/paraboloid.h"

#include <limits>
#include <random>
#include <set>

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "surface/paraboloid_model.h"
#include "synthetic_dish.h"

namespace rtcal::surface {
namespace {

using testing::DishScenario;
using testing::MakeDish;
using testing::TruthOf;

// The fitted parameters against the truth, in units of their predicted standard errors.
void ExpectWithinPredictedErrors(const ParaboloidFit& fit, const Paraboloid& truth,
                                 double sigmas = 4.0) {
  const Eigen::Vector3d axis_error = fit.paraboloid.Axis() - truth.Axis();
  const double tilt_error = axis_error.norm();
  const double tilt_se = std::hypot(fit.standard_errors[kTiltX], fit.standard_errors[kTiltY]);
  EXPECT_LT(tilt_error, sigmas * tilt_se + 1e-12) << "axis off by " << tilt_error << " rad";
  EXPECT_LT(std::abs(fit.paraboloid.focal_length_m - truth.focal_length_m),
            sigmas * fit.standard_errors[kFocalLength] + 1e-12);
  // The vertex in the true dish frame, each axis against its standard error.
  const Eigen::Vector3d vertex_error =
      truth.data_from_dish.transpose() * (fit.paraboloid.vertex_m - truth.vertex_m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(vertex_error[k]), sigmas * fit.standard_errors[kVertexX + k] + 1e-12)
        << "vertex axis " << k;
  }
}

struct Case {
  const char* name;
  DishScenario scenario;
};

// gtest names a parameter by its bytes (pointer values among them) unless told.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SyntheticParaboloid : public ::testing::TestWithParam<Case> {};

TEST_P(SyntheticParaboloid, RecoversParametersWithinPredictedErrors) {
  std::mt19937 rng(20261214);
  const DishScenario& s = GetParam().scenario;
  const MeasuredPoints points = MakeDish(s, rng);
  const ParaboloidFit fit = FitParaboloid(points);
  ExpectWithinPredictedErrors(fit, TruthOf(s));
  // Points carry their covariance: σ0 is the a-posteriori variance factor, ≈ 1.
  EXPECT_NEAR(fit.sigma0, 1.0, 0.2);
  // Every planted blunder is found; good points are set aside only at the test's false-alarm
  // rate: at α = 0.1 % on n ≤ 300 points the expected count is ≤ 0.3, and more than 2 has
  // probability below 0.4 %.
  const std::set<std::string> flagged(fit.blunders.begin(), fit.blunders.end());
  int false_alarms = static_cast<int>(flagged.size());
  for (int i = 0; i < s.blunders; ++i) {
    EXPECT_TRUE(flagged.count(points[i].id)) << "planted blunder " << points[i].id << " missed";
    false_alarms -= static_cast<int>(flagged.count(points[i].id));
  }
  EXPECT_LE(false_alarms, 2);
}

DishScenario Full() { return {}; }
DishScenario OffAxis() {
  DishScenario s;
  s.min_x_m = 2.0;  // an off-axis patch of a 12 m dish
  s.points = 200;
  return s;
}
DishScenario Tilted() {
  DishScenario s;
  s.tilt_x_rad = 0.05;
  s.tilt_y_rad = -0.03;
  return s;
}
DishScenario Sideways() {
  // Seen from the side: the axis along the data y axis.
  DishScenario s;
  s.tilt_x_rad = -kPi / 2;
  s.vertex_m = {10, 20, 30};
  return s;
}
DishScenario Noisy() {
  DishScenario s;
  s.noise_m = 5e-3;
  return s;
}
DishScenario WithBlunders() {
  DishScenario s;
  s.blunders = 12;
  return s;
}
DishScenario Annulus() {
  DishScenario s;
  s.inner_radius_m = 1.0;
  return s;
}

INSTANTIATE_TEST_SUITE_P(Dishes, SyntheticParaboloid,
                         ::testing::Values(Case{"full", Full()}, Case{"off_axis", OffAxis()},
                                           Case{"tilted", Tilted()}, Case{"sideways", Sideways()},
                                           Case{"noisy", Noisy()}, Case{"blunders", WithBlunders()},
                                           Case{"annulus", Annulus()}),
                         [](const auto& test) { return std::string(test.param.name); });

// Snooping at the family-wise level: a blunder-free dish of 50,000 points loses about α·n = 50
// good points when each test is made at α, and none (with probability 1 − α) when α is the level
// of all tests together; planted blunders of 60 σ are found either way.
TEST(ParaboloidFit, FamilyLevelSnoopingKeepsGoodPointsOfALargeDish) {
  std::mt19937 rng(31);
  DishScenario s;
  s.points = 50000;
  const MeasuredPoints clean = MakeDish(s, rng);
  ParaboloidFitOptions per_test, family;
  family.snooping_level = SnoopingLevel::kFamily;
  const ParaboloidFit a = FitParaboloid(clean, per_test);
  const ParaboloidFit b = FitParaboloid(clean, family);
  EXPECT_EQ(a.test_alpha, 0.001);
  // Šidák's level: n independent tests at it have the family level α (just above α/n).
  EXPECT_NEAR(1 - std::pow(1 - b.test_alpha, 50000), 0.001, 1e-9);
  EXPECT_GT(b.test_alpha, 0.001 / 50000);
  EXPECT_GT(b.critical_value, a.critical_value);
  // Poisson(50): fewer than 20 has probability 1e-7.
  EXPECT_GE(a.blunders.size(), 20u);
  EXPECT_LE(b.blunders.size(), 2u);
  // The 30 blunders of 30 mm (0.5 mm noise) are found at the family level too, and nothing else.
  s.blunders = 30;
  std::mt19937 again(31);
  const MeasuredPoints dirty = MakeDish(s, again);
  const ParaboloidFit c = FitParaboloid(dirty, family);
  const std::set<std::string> flagged(c.blunders.begin(), c.blunders.end());
  for (int i = 0; i < s.blunders; ++i) EXPECT_TRUE(flagged.count(dirty[i].id)) << dirty[i].id;
  EXPECT_LE(flagged.size(), 32u);
}

// The passes over the points run in fixed chunks summed in order: any number of threads gives the
// same bits (several chunks of 4,096 points, with blunders so that snooping takes rounds).
TEST(ParaboloidFit, ResultDoesNotDependOnTheNumberOfThreads) {
  std::mt19937 rng(11);
  DishScenario s;
  s.points = 20000;
  s.blunders = 40;
  s.tilt_x_rad = 0.02;
  const MeasuredPoints points = MakeDish(s, rng);
  ParaboloidFitOptions one, three;
  one.num_threads = 1;
  three.num_threads = 3;
  const ParaboloidFit a = FitParaboloid(points, one);
  const ParaboloidFit b = FitParaboloid(points, three);
  EXPECT_EQ(a.paraboloid.vertex_m, b.paraboloid.vertex_m);
  EXPECT_EQ(a.paraboloid.data_from_dish, b.paraboloid.data_from_dish);
  EXPECT_EQ(a.paraboloid.focal_length_m, b.paraboloid.focal_length_m);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.blunders, b.blunders);
  EXPECT_GE(a.blunders.size(), 40u);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].test_value, b.points[i].test_value) << a.points[i].id;
  }
}

// The fit's covariance is σ0² (JᵀJ)⁻¹ with the Jacobian of its own parameterisation (vertex
// offset and tilts in the starting frame, focal length); here J comes from automatic
// differentiation of the templated model, with the start at the solution so that the offsets are
// zero: this checks the fit's analytic Jacobian, rotations included, end to end.
TEST(ParaboloidFit, CovarianceMatchesAutomaticDifferentiation) {
  std::mt19937 rng(5);
  DishScenario s;
  s.points = 500;
  s.tilt_x_rad = 0.1;
  s.tilt_y_rad = -0.2;
  const MeasuredPoints points = MakeDish(s, rng);
  for (const ParaboloidResidual kind : {ParaboloidResidual::kNormal, ParaboloidResidual::kAxial}) {
    ParaboloidFitOptions options;
    options.snooping_alpha = 0;
    options.use_point_covariances = false;
    options.minimise = kind;
    options.initial = FitParaboloid(points, options).paraboloid;
    const ParaboloidFit fit = FitParaboloid(points, options);
    using Jet = ceres::Jet<double, 6>;
    Eigen::MatrixXd jacobian(points.size(), 6);
    double square_sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d q = options.initial->ToDish(points[i].position_m);
      const Jet tilts[2] = {Jet(0.0, 3), Jet(0.0, 4)};
      const Jet offset[3] = {Jet(q.x()) - Jet(0.0, 0), Jet(q.y()) - Jet(0.0, 1),
                             Jet(q.z()) - Jet(0.0, 2)};
      Jet dish[3];
      internal::RotateIntoDish(tilts, offset, dish);
      const auto d = internal::DeviationInDish(dish[0], dish[1], dish[2],
                                               Jet(options.initial->focal_length_m, 5));
      const Jet r = kind == ParaboloidResidual::kNormal ? d.normal : d.axial;
      jacobian.row(static_cast<Eigen::Index>(i)) = r.v.transpose();
      square_sum += r.a * r.a;
    }
    const double variance = square_sum / (static_cast<double>(points.size()) - 6);
    const Eigen::MatrixXd expected = variance * (jacobian.transpose() * jacobian).inverse();
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) {
        EXPECT_NEAR(fit.covariance(a, b), expected(a, b),
                    1e-6 * std::sqrt(expected(a, a) * expected(b, b)))
            << ParaboloidParameterName(a) << ", " << ParaboloidParameterName(b);
      }
    }
  }
}

// Monte Carlo: the scatter of the estimates over many noisy copies matches the standard errors
// the fit predicts (the statistical consistency a user relies on).
TEST(ParaboloidMonteCarlo, ScatterMatchesPredictedStandardErrors) {
  std::mt19937 rng(1959);
  DishScenario s;
  s.points = 150;
  const int trials = 200;
  std::vector<double> focal;
  double predicted = 0;
  for (int t = 0; t < trials; ++t) {
    ParaboloidFitOptions options;
    options.snooping_alpha = 0;  // pure least squares
    const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), options);
    focal.push_back(fit.paraboloid.focal_length_m);
    predicted += fit.standard_errors[kFocalLength] * fit.standard_errors[kFocalLength];
  }
  predicted = std::sqrt(predicted / trials);
  double mean = 0;
  for (double f : focal) mean += f;
  mean /= trials;
  double ss = 0;
  for (double f : focal) ss += (f - mean) * (f - mean);
  const double observed = std::sqrt(ss / (trials - 1));
  RecordProperty("observed_over_predicted", std::to_string(observed / predicted));
  // With 200 trials the sample standard deviation is within ±15 % of the truth at ~3σ.
  EXPECT_NEAR(observed / predicted, 1.0, 0.15);
  EXPECT_NEAR(mean, s.focal_length_m, 4 * predicted / std::sqrt(trials));
}

// The covariance is in the fitted dish frame (vertex along the dish axes, tilts about them), not
// in the frame the solver started from: on an off-axis patch the start (the patch's best-fit
// plane) is turned some 20° from the axis, and the vertex's scatter along the true dish axes must
// still match vertex_x, _y, _z's standard errors.
TEST(ParaboloidMonteCarlo, CovarianceIsInTheFittedDishFrame) {
  std::mt19937 rng(21);
  DishScenario s;
  s.points = 150;
  s.min_x_m = 2.0;
  s.tilt_x_rad = 0.05;
  const Paraboloid truth = TruthOf(s);
  constexpr int kTrials = 200;
  Eigen::Vector3d square_sum = Eigen::Vector3d::Zero();
  for (int t = 0; t < kTrials; ++t) {
    ParaboloidFitOptions options;
    options.snooping_alpha = 0;
    const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng), options);
    const Eigen::Vector3d error =
        fit.paraboloid.data_from_dish.transpose() * (fit.paraboloid.vertex_m - truth.vertex_m);
    for (int k = 0; k < 3; ++k) {
      square_sum[k] += std::pow(error[k] / fit.standard_errors[kVertexX + k], 2);
    }
  }
  for (int k = 0; k < 3; ++k) {
    // √(χ²(200)/200) lies in [0.85, 1.15] with probability ≈ 0.997.
    EXPECT_NEAR(std::sqrt(square_sum[k] / kTrials), 1.0, 0.15) << "vertex axis " << k;
  }
}

TEST(ParaboloidDeviation, NormalDistanceIsExact) {
  Paraboloid p;
  p.focal_length_m = 2.0;
  p.vertex_m = {1, 2, 3};
  p.data_from_dish =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  for (double r : {0.0, 0.5, 2.0, 5.0}) {
    for (double d : {-0.05, 0.0, 0.01, 0.2}) {
      const double f = p.focal_length_m;
      const Eigen::Vector3d foot(r, 0, r * r / (4 * f));
      const Eigen::Vector3d normal = Eigen::Vector3d(-r / (2 * f), 0, 1).normalized();
      const SurfaceDeviation dev =
          DeviationFrom(p, p.vertex_m + p.data_from_dish * (foot + d * normal));
      EXPECT_NEAR(dev.normal_m, d, 1e-12) << "r " << r << " d " << d;
      // Half-path error = normal · cos(ψ/2), cos(ψ/2) = 1/√(1 + (r/2f)²).
      EXPECT_NEAR(dev.half_path_m, d / std::sqrt(1 + r * r / (4 * f * f)), 1e-12);
      if (d == 0) {
        EXPECT_NEAR(dev.axial_m, 0, 1e-12);
      }
    }
  }
}

TEST(ParaboloidDeviation, ImpossibleFocalLengthIsAnError) {
  Paraboloid p;
  p.focal_length_m = 0;
  EXPECT_THROW(DeviationFrom(p, Eigen::Vector3d(1, 2, 3)), InvalidArgumentError);
  p.focal_length_m = std::nan("");
  EXPECT_THROW(DeviationFrom(p, Eigen::Vector3d(1, 2, 3)), InvalidArgumentError);
}

TEST(ParaboloidFit, HeldParametersStayAndAreNotEstimated) {
  std::mt19937 rng(7);
  DishScenario s;
  const MeasuredPoints points = MakeDish(s, rng);
  ParaboloidFitOptions options;
  options.fixed_focal_length_m = 4.0;  // wrong on purpose
  options.fix_tilts = true;
  options.initial = TruthOf(s);
  const ParaboloidFit fit = FitParaboloid(points, options);
  EXPECT_EQ(fit.paraboloid.focal_length_m, 4.0);
  EXPECT_EQ(fit.standard_errors[kFocalLength], 0.0);
  EXPECT_FALSE(fit.estimated[kTiltX]);
  EXPECT_NEAR((fit.paraboloid.Axis() - TruthOf(s).Axis()).norm(), 0, 1e-12);
  EXPECT_EQ(fit.redundancy, fit.observations - 3);
}

TEST(ParaboloidFit, ReportsTheShiftTiltCorrelationOfAShallowDish) {
  std::mt19937 rng(11);
  DishScenario s;
  s.focal_length_m = 20;  // f/D ≈ 1.7: very shallow
  const ParaboloidFit fit = FitParaboloid(MakeDish(s, rng));
  EXPECT_GT(std::abs(fit.correlation(kVertexX, kTiltY)), 0.95);
  EXPECT_FALSE(fit.warnings.empty());
}

TEST(ParaboloidFit, DegenerateInputIsAnError) {
  MeasuredPoints line;
  for (int i = 0; i < 20; ++i) line.push_back({std::to_string(i), {i * 0.1, 0, 0}, std::nullopt});
  EXPECT_THROW(FitParaboloid(line), GeometryError);
  MeasuredPoints plane;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      plane.push_back({std::to_string(i * 10 + j), {i * 0.1, j * 0.1, 0}, std::nullopt});
  EXPECT_THROW(FitParaboloid(plane), GeometryError);
  EXPECT_THROW(FitParaboloid(MeasuredPoints(3)), GeometryError);
  ParaboloidFitOptions bad;
  bad.fixed_focal_length_m = -1;
  std::mt19937 rng(3);
  EXPECT_THROW(FitParaboloid(MakeDish({}, rng), bad), InvalidArgumentError);
}

// Σ r_i over the points used equals their redundancy n − u (the trace of the residuals' projector),
// whatever is set aside, and a set-aside point's redundancy number is 0: the leverages are each
// point's own jᵀ N⁻¹ j, taken in the pass after the solve.
TEST(ParaboloidFit, RedundancyNumbersSumToTheRedundancy) {
  std::mt19937 rng(17);
  DishScenario s;
  s.points = 9000;  // several chunks of points
  s.blunders = 12;
  const MeasuredPoints points = MakeDish(s, rng);
  ParaboloidFitOptions options;
  options.num_threads = 2;
  options.snooping_alpha = 0.001;
  const ParaboloidFit fit = FitParaboloid(points, options);
  ASSERT_GE(fit.blunders.size(), 12u);
  double sum = 0;
  for (const ParaboloidPointResult& point : fit.points) {
    if (point.blunder) {
      EXPECT_EQ(point.redundancy, 0.0) << point.id;
      continue;
    }
    EXPECT_GT(point.redundancy, 0.0) << point.id;
    EXPECT_LE(point.redundancy, 1.0) << point.id;
    sum += point.redundancy;
  }
  EXPECT_EQ(fit.observations, static_cast<int>(points.size() - fit.blunders.size()));
  EXPECT_NEAR(sum, fit.redundancy, 1e-9 * fit.redundancy);
}

// A non-finite coordinate is named by the first such point in input order, wherever the threads'
// ranges split the points.
TEST(ParaboloidFit, NamesTheFirstNonFinitePoint) {
  std::mt19937 rng(19);
  DishScenario s;
  s.points = 10000;
  MeasuredPoints points = MakeDish(s, rng);
  points[3000].position_m.y() = std::nan("");  // the first of two threads' ranges
  points[8000].position_m.x() = std::numeric_limits<double>::infinity();  // the second's
  points[9000].position_m.z() = std::nan("");
  ParaboloidFitOptions options;
  options.num_threads = 2;
  try {
    FitParaboloid(points, options);
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgumentError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("'" + points[3000].id + "'"));
  }
}

}  // namespace
}  // namespace rtcal::surface
