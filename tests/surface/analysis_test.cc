#include "rtcal/surface/analysis.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/surface_analysis.h"

#include "synthetic_dish.h"

namespace rtcal::surface {
namespace {

using testing::DishScenario;
using testing::MakeDish;
using testing::TruthOf;

// The rim: the points of a noise-free dish at the largest radius, on a circle.
MeasuredPoints WithRim(const DishScenario& s, int rim_points, std::vector<std::string>* rim_ids) {
  std::mt19937 rng(3);
  MeasuredPoints points = MakeDish(s, rng);
  const Paraboloid truth = TruthOf(s);
  for (int k = 0; k < rim_points; ++k) {
    const double phi = 2 * kPi * k / rim_points;
    const Eigen::Vector3d on(s.radius_m * std::cos(phi), s.radius_m * std::sin(phi),
                             s.radius_m * s.radius_m / (4 * s.focal_length_m));
    points.push_back(
        {"R" + std::to_string(k), truth.vertex_m + truth.data_from_dish * on, std::nullopt});
    rim_ids->push_back(points.back().id);
  }
  return points;
}

TEST(AxesFromRim, RecoversTheConstructionAxesOfATiltedDish) {
  DishScenario s;
  s.tilt_x_rad = 0.04;
  s.tilt_y_rad = -0.02;
  s.noise_m = 0;
  std::vector<std::string> rim;
  const MeasuredPoints points = WithRim(s, 16, &rim);
  const Paraboloid axes = AxesFromRim(points, rim, s.focal_length_m);
  const Paraboloid truth = TruthOf(s);
  EXPECT_LT((axes.Axis() - truth.Axis()).norm(), 1e-12);
  EXPECT_LT((axes.vertex_m - truth.vertex_m).norm(), 1e-9);
  // On the true axes the noise-free points have no deviation.
  for (const SurfaceDeviation& d : DeviationsFrom(axes, points)) {
    EXPECT_NEAR(d.axial_m, 0, 1e-9);
  }
}

TEST(AxesFromRim, DegenerateRimsAreErrors) {
  DishScenario s;
  std::vector<std::string> rim;
  const MeasuredPoints points = WithRim(s, 8, &rim);
  EXPECT_THROW(AxesFromRim(points, {rim[0], rim[1]}, s.focal_length_m), GeometryError);
  EXPECT_THROW(AxesFromRim(points, {rim[0], rim[1], "nope"}, s.focal_length_m),
               InvalidArgumentError);
  EXPECT_THROW(AxesFromRim(points, rim, -1), InvalidArgumentError);
  MeasuredPoints line = {{"a", {0, 0, 0}, std::nullopt},
                         {"b", {1, 0, 0}, std::nullopt},
                         {"c", {2, 0, 0}, std::nullopt}};
  EXPECT_THROW(AxesFromRim(line, {"a", "b", "c"}, 1.0), GeometryError);
}

TEST(FocalLengths, PerPointAndZonesOfAPerfectParaboloidAreItsFocalLength) {
  DishScenario s;
  s.noise_m = 0;
  std::mt19937 rng(9);
  const MeasuredPoints points = MakeDish(s, rng);
  FocalLengthOptions options;
  options.zones = 5;
  const FocalLengths f = FocalLengthsFrom(TruthOf(s), points, options);
  EXPECT_NEAR(f.mean_m, s.focal_length_m, 1e-9);
  int used = 0;
  for (const FocalZone& zone : f.zones) {
    used += zone.points;
    if (zone.points > 0) {
      EXPECT_NEAR(zone.mean_m, s.focal_length_m, 1e-9);
    }
  }
  EXPECT_EQ(used, f.points);
  // The innermost points (below 20 % of the radius) are left out, not given a meaningless value.
  int inner = 0;
  for (size_t i = 0; i < points.size(); ++i) inner += !f.per_point_m[i].has_value();
  EXPECT_GT(inner, 0);
  EXPECT_EQ(inner + f.points, static_cast<int>(points.size()));
  // A zone count outside 1 … kMaxFocalZones is refused before anything is allocated; the bound
  // itself is taken.
  options.zones = kMaxFocalZones;
  EXPECT_EQ(FocalLengthsFrom(TruthOf(s), points, options).zones.size(),
            static_cast<std::size_t>(kMaxFocalZones));
  for (const int zones : {0, kMaxFocalZones + 1}) {
    options.zones = zones;
    EXPECT_THROW(FocalLengthsFrom(TruthOf(s), points, options), InvalidArgumentError) << zones;
  }
}

TEST(SurfaceFigures, RmsAndTaperWeighting) {
  // Deviations known by construction: axial 3 mm at r = 0 and 1 mm at the rim.
  MeasuredPoints points = {{"c", {}, std::nullopt}, {"e", {}, std::nullopt}};
  std::vector<SurfaceDeviation> d = {{3e-3, 3e-3, 3e-3, 0.0}, {1e-3, 1e-3, 1e-3, 6.0}};
  const SurfaceFigures uniform = FiguresOf(d, points);
  EXPECT_NEAR(uniform.rms_axial_m, std::sqrt((9e-6 + 1e-6) / 2), 1e-15);
  EXPECT_NEAR(uniform.rms_half_path_weighted_m, uniform.rms_half_path_m, 1e-15);
  EXPECT_NEAR(uniform.diameter_m, 12.0, 1e-12);
  // A 10 dB edge taper weights the centre 1 and the edge 10^(-10/20).
  IlluminationTaper taper;
  taper.edge_taper_db = 10;
  const double edge = std::pow(10.0, -0.5);
  const SurfaceFigures weighted = FiguresOf(d, points, taper);
  EXPECT_NEAR(weighted.rms_half_path_weighted_m, std::sqrt((9e-6 + edge * 1e-6) / (1 + edge)),
              1e-15);
  // Excluded points do not count.
  EXPECT_EQ(FiguresOf(d, points, {}, {"c"}).points, 1);
}

TEST(Ruze, GainLossOfTheStandardFormula) {
  // ε = λ / (4π) gives exp(−1), i.e. 4.34 dB.
  const double frequency = 10e9;
  const double wavelength = 299792458.0 / frequency;
  EXPECT_NEAR(RuzeGainFactor(wavelength / (4 * kPi), frequency), std::exp(-1.0), 1e-12);
  EXPECT_EQ(RuzeGainFactor(0, frequency), 1.0);
  // ε = λ/16, the usual "good enough" surface, loses 2.68 dB (factor exp(−π²/16)).
  EXPECT_NEAR(-10 * std::log10(RuzeGainFactor(wavelength / 16, frequency)), 2.68, 0.01);
  EXPECT_THROW(RuzeGainFactor(1e-3, 0), InvalidArgumentError);
  // A surface far too rough for the frequency: the factor underflows to 0, the loss stays finite.
  EXPECT_EQ(RuzeGainFactor(0.1, 100e9), 0.0);
  const double loss_db = RuzeLossDb(0.1, 100e9);
  EXPECT_TRUE(std::isfinite(loss_db));
  EXPECT_NEAR(RuzeLossDb(wavelength / (4 * kPi), frequency), 10 * std::log10(std::exp(1.0)), 1e-12);
}

TEST(TaperEfficiency, KnownAnswersOfParabolicTapers) {
  // Uniform illumination uses the whole aperture.
  EXPECT_EQ(TaperEfficiency({}), 1.0);
  // E = C + (1 − C)(1 − u²): η = 0.75 (1 + C)² / (1 + C + C²) (Silver 1949; Baars 2007, §4.3).
  IlluminationTaper parabolic;
  parabolic.exponent = 1;
  parabolic.edge_taper_db = 10;
  const double c = std::pow(10.0, -0.5);
  EXPECT_NEAR(TaperEfficiency(parabolic), 0.75 * (1 + c) * (1 + c) / (1 + c + c * c), 1e-9);
  // A deep taper tends to the no-pedestal values: 3/4 for p = 1, 5/9 for p = 2.
  parabolic.edge_taper_db = 300;
  EXPECT_NEAR(TaperEfficiency(parabolic), 0.75, 1e-9);
  IlluminationTaper squared = parabolic;
  squared.exponent = 2;
  EXPECT_NEAR(TaperEfficiency(squared), 5.0 / 9.0, 1e-9);
}

TEST(RefocusedSurface, IsWhatIsLeftAboutTheBestFitAndSetsTheRuzeFigures) {
  DishScenario s;
  s.points = 2000;
  s.noise_m = 1e-3;
  std::mt19937 rng(11);
  const MeasuredPoints points = MakeDish(s, rng);
  SurfaceAnalysisOptions options;
  // A design focal length 2 % off the built one: the design surface on the best-fit axes holds
  // that focus error, the refocused surface does not.
  options.design_focal_length_m = 1.02 * s.focal_length_m;
  options.fit_general_quadric = false;
  options.figures_taper.edge_taper_db = 10;
  options.figures_taper.exponent = 1;
  const double sharp = kSpeedOfLight / (4 * kPi * 0.9e-3);  // ε a little below λ/4π
  options.ruze_frequencies_hz = {1e9, sharp, 3 * sharp};
  const SurfaceAnalysis a = AnalyseSurface(points, options);
  const RefocusedSurface& r = a.refocused;
  ASSERT_EQ(r.deviations.size(), points.size());
  ASSERT_EQ(r.sigma_m.size(), points.size());
  // The normal deviations are the noise: their RMS is σ within its sampling error (σ/√(2n)).
  EXPECT_NEAR(r.figures.rms_normal_m, s.noise_m, 4 * s.noise_m / std::sqrt(2.0 * s.points));
  EXPECT_LT(r.figures.rms_normal_m, 0.5 * a.best_fit_axes.figures.rms_normal_m);
  // Each point's σ is its covariance along the normal (isotropic here: the noise σ).
  for (double sigma : r.sigma_m) EXPECT_NEAR(sigma, s.noise_m, 1e-15);
  EXPECT_NEAR(r.taper_efficiency, TaperEfficiency(options.figures_taper), 0);
  ASSERT_EQ(a.ruze.size(), 3u);
  const double eps = r.figures.rms_half_path_m;
  for (const RuzeLoss& loss : a.ruze) {
    EXPECT_EQ(loss.rms_half_path_m, eps);
    EXPECT_NEAR(loss.wavelength_m * loss.frequency_hz, kSpeedOfLight, 1e-6);
    EXPECT_EQ(loss.valid, eps <= loss.wavelength_m / (4 * kPi));
    EXPECT_NEAR(loss.loss_db, RuzeLossDb(eps, loss.frequency_hz), 1e-12);
    if (loss.valid) {
      EXPECT_NEAR(loss.gain_factor, RuzeGainFactor(eps, loss.frequency_hz), 1e-15);
      EXPECT_NEAR(loss.aperture_efficiency, r.taper_efficiency * loss.gain_factor, 1e-15);
    } else {
      EXPECT_EQ(loss.gain_factor, 0.0);
      EXPECT_EQ(loss.aperture_efficiency, 0.0);
    }
  }
  // 1 GHz is well inside the formula's range, 3× the sharpest frequency well outside.
  EXPECT_TRUE(a.ruze[0].valid);
  EXPECT_FALSE(a.ruze[2].valid);
}

TEST(RefocusedSurface, UnitWeightsGiveEveryPointTheFitsSigma0) {
  DishScenario s;
  std::mt19937 rng(5);
  MeasuredPoints points = MakeDish(s, rng);
  for (auto& p : points) p.covariance_m2.reset();
  SurfaceAnalysisOptions options;
  options.design_focal_length_m = s.focal_length_m;
  options.fit_general_quadric = false;
  const SurfaceAnalysis a = AnalyseSurface(points, options);
  for (double sigma : a.refocused.sigma_m) EXPECT_EQ(sigma, a.best_fit.sigma0);
  EXPECT_NEAR(a.best_fit.sigma0, s.noise_m, 0.2 * s.noise_m);
}

}  // namespace
}  // namespace rtcal::surface
