// The elevation series: a simulated campaign with a known homologous gravity deformation is
// recovered within its σ, the σ are honest over many seeds, and degenerate series are refused.

#include "rtcal/surface/elevation_series.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"

#include "elevation_dish.h"

namespace rtcal::surface {
namespace {

using ::testing::AllOf;
using testing::DefaultElevationTruth;
using testing::ElevationTruth;
using ::testing::HasSubstr;
using testing::SimulateElevationSeries;
using testing::TrueFamilyIn;

// Normalised errors of the 18 family coefficients against the truth, and their Mahalanobis χ².
struct FamilyErrors {
  Eigen::Matrix<double, 6, 3> normalised;
  double chi_square = 0;
};

FamilyErrors ErrorsOf(const ElevationSeries& series, const ElevationTruth& truth) {
  const Eigen::Matrix<double, 6, 3> expected = TrueFamilyIn(truth, series.reference_axes);
  FamilyErrors errors;
  Eigen::Matrix<double, 18, 1> difference;
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < 3; ++j) {
      difference[3 * k + j] = series.family.coefficients(k, j) - expected(k, j);
      errors.normalised(k, j) = difference[3 * k + j] / series.family.StandardError(k, j);
    }
  }
  errors.chi_square = difference.dot(series.family.covariance.ldlt().solve(difference));
  return errors;
}

TEST(ElevationSeries, RecoversTheHomologousDriftWithinItsSigma) {
  ElevationTruth truth = DefaultElevationTruth();
  truth.dish.points = 2000;  // a survey's targets: enough to resolve the millimetre drifts
  std::mt19937 rng(20240622);
  const ElevationSeries series = AnalyseElevationSeries(SimulateElevationSeries(truth, rng));
  EXPECT_EQ(series.family.model, ElevationModel::kHomologous);
  EXPECT_EQ(series.reference_id, "E45");  // nearest the 45° rigging elevation
  EXPECT_EQ(series.distinct_elevations, 7);
  EXPECT_EQ(series.family.redundancy, 7 * 6 - 18);
  const FamilyErrors errors = ErrorsOf(series, truth);
  const Eigen::Matrix<double, 6, 3> expected = TrueFamilyIn(truth, series.reference_axes);
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < 3; ++j) {
      std::printf("%-12s %s  true %+.4e  fitted %+.4e ± %.1e  (%+.2f σ)\n",
                  ParaboloidParameterName(k),
                  j == 0   ? "p_r"
                  : j == 1 ? "a  "
                           : "b  ",
                  expected(k, j), series.family.coefficients(k, j),
                  series.family.StandardError(k, j), errors.normalised(k, j));
      EXPECT_LT(std::abs(errors.normalised(k, j)), 3.0)
          << ParaboloidParameterName(k) << " coefficient " << j;
    }
  }
  // The drifts are resolved, not just bounded: the focal-length and axial-sag coefficients (mm)
  // are many σ from zero.
  EXPECT_GT(std::abs(series.family.coefficients(kFocalLength, 1)) /
                series.family.StandardError(kFocalLength, 1),
            5.0);
  EXPECT_GT(
      std::abs(series.family.coefficients(kVertexZ, 1)) / series.family.StandardError(kVertexZ, 1),
      5.0);
  // σ0 of the family fit: the model holds (χ² within its 99.9 % range).
  EXPECT_LT(series.family.chi_square, ChiSquareQuantile(0.9995, series.family.redundancy));
  EXPECT_GT(series.family.chi_square, ChiSquareQuantile(0.0005, series.family.redundancy));
  // The reference survey is the origin of the reference axes.
  for (const SurveyResult& s : series.surveys) {
    if (s.id != series.reference_id) continue;
    EXPECT_NEAR(s.parameters.values.head<5>().norm(), 0.0, 1e-12);
  }
  // The prediction at a surveyed elevation is the family there, with a σ below the survey's own.
  const FamilyPrediction at_60 = series.family.Predict(60 * kDegree);
  const Eigen::Matrix<double, 6, 1> true_at_60 =
      ParametersInAxes(TruthOf(testing::DishAt(truth, 60 * kDegree)), series.reference_axes);
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(std::abs(at_60.values[k] - true_at_60[k]), 3 * at_60.StandardError(k))
        << ParaboloidParameterName(k);
    EXPECT_LT(at_60.StandardError(k), series.surveys[4].parameters.StandardError(k));
  }
}

// The refocused RMS of pure noise along the normal: the half-path RMS is σ √(E[1/(1 + r²/4f²)])
// over the aperture; the model finds it constant with elevation.
TEST(ElevationSeries, RefocusedRmsOfNoiseIsConstantWithElevation) {
  const ElevationTruth truth = DefaultElevationTruth();
  std::mt19937 rng(7);
  const ElevationSeries series = AnalyseElevationSeries(SimulateElevationSeries(truth, rng));
  ASSERT_TRUE(series.rms.fitted);
  const double f = truth.dish.focal_length_m, radius = truth.dish.radius_m;
  const double u = radius * radius / (4 * f * f);
  const double n = truth.dish.points;
  // RMS about zero of residuals after 6 parameters: the square's expectation is (n − 6)/n of σ².
  const double expected = truth.dish.noise_m * std::sqrt(std::log1p(u) / u * (n - 6) / n);
  for (const SurveyResult& s : series.surveys) {
    EXPECT_NEAR(s.refocused_rms.sigma_m, s.refocused_rms.rms_m / std::sqrt(2 * n),
                0.25 * s.refocused_rms.sigma_m);  // Gaussian deviations: RMS/√(2n), ±kurtosis noise
    EXPECT_LT(std::abs(s.refocused_rms.rms_m - expected), 3.5 * s.refocused_rms.sigma_m) << s.id;
  }
  for (double degrees : {15.0, 45.0, 90.0}) {
    double sigma = 0;
    const double rms = series.rms.Predict(degrees * kDegree, &sigma);
    EXPECT_LT(std::abs(rms - expected), 3 * sigma) << degrees;
  }
}

// 100 campaigns: the normalised errors of the 18 coefficients have RMS 1 and their Mahalanobis χ²
// sum is χ²(100 · 18), so the coefficients' σ are neither optimistic nor pessimistic.
TEST(ElevationSeries, MonteCarloSigmasAreHonest) {
  constexpr int kSeeds = 100;
  ElevationTruth truth = DefaultElevationTruth();
  truth.dish.points = 250;
  double square_sum = 0, chi_square_sum = 0;
  int count = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937 rng(1000 + seed);
    const ElevationSeries series = AnalyseElevationSeries(SimulateElevationSeries(truth, rng));
    const FamilyErrors errors = ErrorsOf(series, truth);
    square_sum += errors.normalised.squaredNorm();
    chi_square_sum += errors.chi_square;
    count += 18;
  }
  const double rms = std::sqrt(square_sum / count);
  std::printf("normalised error RMS %.3f over %d coefficients; Mahalanobis chi2 %.1f on %d\n", rms,
              count, chi_square_sum, count);
  // The χ² sum of independent seeds is exactly χ²(count) when the σ are right: its 99.9 % range.
  EXPECT_GT(chi_square_sum, ChiSquareQuantile(0.0005, count));
  EXPECT_LT(chi_square_sum, ChiSquareQuantile(0.9995, count));
  // The per-coefficient RMS: the 18 of a seed are correlated, so its bound is wider than the
  // χ²'s (3.3σ of √(χ²(count)/count) would be ±0.055 for independent ones; the strongly
  // correlated vertex/tilt pairs count about once).
  EXPECT_NEAR(rms, 1.0, 0.12);
}

std::vector<ElevationSurvey> SurveysAt(std::vector<double> degrees, int seed = 3) {
  ElevationTruth truth = DefaultElevationTruth();
  truth.dish.points = 120;
  truth.elevations_deg = std::move(degrees);
  std::mt19937 rng(seed);
  return SimulateElevationSeries(truth, rng);
}

TEST(ElevationSeries, OneSurveyDeterminesNoElevationDependence) {
  const auto surveys = SurveysAt({45});
  EXPECT_THAT([&] { AnalyseElevationSeries(surveys); },
              ::testing::ThrowsMessage<GeometryError>(AllOf(
                  HasSubstr("elevation dependence is undetermined"), HasSubstr("1 survey at one"),
                  HasSubstr("45°"), HasSubstr("at least 1 more elevation"))));
  // The constant model is a weighted mean: one survey gives its own parameters.
  ElevationSeriesOptions constant;
  constant.model = ElevationModel::kConstant;
  const ElevationSeries series = AnalyseElevationSeries(surveys, constant);
  EXPECT_EQ(series.family.redundancy, 0);
  EXPECT_NEAR(series.family.coefficients(kFocalLength, 0),
              surveys[0].analysis.best_fit.paraboloid.focal_length_m, 1e-12);
  EXPECT_FALSE(series.rms.fitted);
}

TEST(ElevationSeries, AllAtOneElevationIsRefused) {
  auto surveys = SurveysAt({30, 30, 30});
  surveys[1].id = "again";
  surveys[2].id = "and again";
  EXPECT_THAT([&] { AnalyseElevationSeries(surveys); },
              ::testing::ThrowsMessage<GeometryError>(
                  AllOf(HasSubstr("3 surveys at one elevation (30°)"), HasSubstr("undetermined"))));
}

TEST(ElevationSeries, TooFewElevationsForTheAskedModelNamesWhatIsMissing) {
  const auto surveys = SurveysAt({20, 70});
  ElevationSeriesOptions homologous;
  homologous.model = ElevationModel::kHomologous;
  EXPECT_THAT([&] { AnalyseElevationSeries(surveys, homologous); },
              ::testing::ThrowsMessage<GeometryError>(
                  AllOf(HasSubstr("homologous model has 3 coefficients"),
                        HasSubstr("has 2 (20°, 70°)"), HasSubstr("survey 1 more elevation"))));
  // Auto falls back to linear in sin ε, with a warning, and no redundancy.
  const ElevationSeries series = AnalyseElevationSeries(surveys);
  EXPECT_EQ(series.family.model, ElevationModel::kLinear);
  EXPECT_EQ(series.family.redundancy, 0);
  EXPECT_THAT(series.warnings, ::testing::Contains(HasSubstr("two elevations only")));
  EXPECT_EQ(series.family.StandardError(kFocalLength, 2), 0.0);
}

TEST(ElevationSeries, ThreeElevationsFitExactlyWithoutRedundancy) {
  const ElevationSeries series = AnalyseElevationSeries(SurveysAt({20, 50, 80}));
  EXPECT_EQ(series.family.model, ElevationModel::kHomologous);
  EXPECT_EQ(series.family.redundancy, 0);
  EXPECT_EQ(series.family.sigma0, 0.0);
  EXPECT_NEAR(series.family.chi_square, 0.0, 1e-9);
  EXPECT_THAT(series.warnings, ::testing::Contains(HasSubstr("no redundancy")));
  EXPECT_FALSE(series.rms.fitted);  // 4 elevations needed
}

TEST(ElevationSeries, BadArgumentsAreRefused) {
  auto surveys = SurveysAt({20, 50, 80});
  ElevationSeriesOptions options;
  options.reference_id = "E99";
  EXPECT_THROW(AnalyseElevationSeries(surveys, options), InvalidArgumentError);
  options = {};
  options.rigging_elevation_rad = 100 * kDegree;
  EXPECT_THROW(AnalyseElevationSeries(surveys, options), InvalidArgumentError);
  surveys[1].id = surveys[0].id;
  EXPECT_THROW(AnalyseElevationSeries(surveys), InvalidArgumentError);
  surveys[1].id = "x";
  surveys[1].elevation_rad = -0.1;
  EXPECT_THROW(AnalyseElevationSeries(surveys), InvalidArgumentError);
  EXPECT_THROW(AnalyseElevationSeries({}), GeometryError);
}

// The covariance in the reference axes is the fit's, propagated: in the fit's own dish frame
// (reference axes = the fitted paraboloid) it is the fit's; rotated axes rotate it.
TEST(ElevationSeries, CovarianceFollowsTheReferenceAxes) {
  const auto surveys = SurveysAt({45});
  const ParaboloidFit& fit = surveys[0].analysis.best_fit;
  const SeriesParameters own = ParametersInAxes(fit, fit.paraboloid);
  const Eigen::Matrix3d own_vertex = own.covariance.block<3, 3>(0, 0);
  EXPECT_TRUE(own_vertex.isApprox(fit.covariance.block(0, 0, 3, 3), 1e-12));
  EXPECT_TRUE(own.covariance.isApprox(fit.covariance, 1e-6));
  EXPECT_NEAR(own.covariance(kFocalLength, kFocalLength),
              fit.covariance(kFocalLength, kFocalLength), 1e-18);
  Paraboloid turned = fit.paraboloid;
  const Eigen::Matrix3d about_z =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turned.data_from_dish = fit.paraboloid.data_from_dish * about_z;
  const SeriesParameters rotated = ParametersInAxes(fit, turned);
  // A quarter turn about the axis swaps x and y (and their tilts).
  EXPECT_NEAR(rotated.covariance(kVertexX, kVertexX), own.covariance(kVertexY, kVertexY),
              1e-9 * own.covariance(kVertexY, kVertexY));
  EXPECT_NEAR(rotated.covariance(kTiltX, kTiltX), own.covariance(kTiltY, kTiltY),
              1e-6 * own.covariance(kTiltY, kTiltY));
}

}  // namespace
}  // namespace rtcal::surface
