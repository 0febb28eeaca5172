#include "rtcal/surface/panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/surface_analysis.h"

#include "panel_dish.h"

namespace rtcal::surface {
namespace {

using testing::MakePanelDish;
using testing::MeasurePanelDish;
using testing::PanelDish;

// With 144 normalised errors a few beyond 3σ are expected (0.4 on average); none beyond 4.5σ.
constexpr double kFarOut = 4.5;
constexpr int kAllowedBeyondThreeSigma = 2;
// The RMS of N normalised errors has a σ of about 1/√(2N): 0.06 for 144.
constexpr double kUnitRmsTolerance = 0.2;

struct NormalisedErrors {
  std::vector<double> z;
  double Rms() const {
    double sum = 0;
    for (double v : z) sum += v * v;
    return std::sqrt(sum / z.size());
  }
  int Beyond(double k) const {
    return static_cast<int>(
        std::count_if(z.begin(), z.end(), [k](double v) { return std::abs(v) > k; }));
  }
  double MaxAbs() const {
    double m = 0;
    for (double v : z) m = std::max(m, std::abs(v));
    return m;
  }
};

NormalisedErrors ErrorsAgainstTruth(const PanelAnalysis& a, const PanelDish& d, int parameters) {
  NormalisedErrors out;
  for (std::size_t k = 0; k < a.panels.size(); ++k) {
    const PanelFit& fit = a.panels[k];
    EXPECT_TRUE(fit.determined) << fit.panel_id << ": " << fit.undetermined_reason;
    if (!fit.determined) continue;
    const Eigen::Vector4d truth(d.truth[k].piston_m, d.truth[k].tilt.x(), d.truth[k].tilt.y(),
                                d.truth[k].bending_per_m);
    for (int j = 0; j < parameters; ++j) {
      out.z.push_back((fit.parameters(j) - truth(j)) / fit.standard_errors[j]);
    }
  }
  return out;
}

PanelOptions Options(const PanelDish& d, bool bending = false) {
  PanelOptions options;
  options.layout = d.layout;
  options.thread_pitch_m = 1.5e-3;
  options.bending = bending;
  return options;
}

TEST(AnalysePanels, RecoversKnownMisalignmentsWithHonestSigmas) {
  std::mt19937 rng(20261223);
  const PanelDish d = MakePanelDish(rng);
  const MeasuredPoints points = MeasurePanelDish(d, rng);
  const PanelAnalysis a =
      AnalysePanels(points, testing::TruthOf(d.dish), testing::TruthOf(d.dish), Options(d));
  ASSERT_EQ(a.panels.size(), 48u);
  EXPECT_TRUE(a.weighted_by_covariances);
  EXPECT_EQ(a.points_outside, 0);
  const NormalisedErrors e = ErrorsAgainstTruth(a, d, 3);
  ASSERT_EQ(e.z.size(), 144u);
  EXPECT_LE(e.Beyond(3.0), kAllowedBeyondThreeSigma);
  EXPECT_LT(e.MaxAbs(), kFarOut);
  EXPECT_NEAR(e.Rms(), 1.0, kUnitRmsTolerance);
  // A-priori σ of 0.1 mm: the pooled σ0 is a check of it.
  EXPECT_NEAR(a.pooled_sigma0, 1.0, 0.1);
  RecordProperty("normalised_error_rms", std::to_string(e.Rms()));
  std::printf("normalised errors: RMS %.3f, max %.2f, beyond 3σ %d of %zu; pooled σ0 %.3f\n",
              e.Rms(), e.MaxAbs(), e.Beyond(3.0), e.z.size(), a.pooled_sigma0);
  for (const PanelFit& fit : a.panels) {
    EXPECT_EQ(fit.points, 30);
    EXPECT_EQ(fit.redundancy, 27);
    EXPECT_EQ(fit.sigma0_source, Sigma0Source::kAPriori);
    // The inner ring's sectors meet at the centre: one adjuster there for two corners.
    ASSERT_EQ(fit.adjusters.size(), fit.panel_id.rfind("R1", 0) == 0 ? 3u : 4u);
    for (const AdjusterSetting& s : fit.adjusters) {
      const Eigen::Vector2d uv = s.position_m - fit.centre_m;
      EXPECT_DOUBLE_EQ(s.correction_m, -(fit.parameters(0) + fit.parameters(1) * uv.x() +
                                         fit.parameters(2) * uv.y()));
      EXPECT_DOUBLE_EQ(s.turns, s.correction_m / 1.5e-3);
      EXPECT_DOUBLE_EQ(s.sigma_turns, s.sigma_m / 1.5e-3);
      EXPECT_GT(s.sigma_m, 0);
    }
  }
}

TEST(AnalysePanels, UnitWeightsPoolSigma0AndAgreeWithCovariances) {
  std::mt19937 rng(7);
  const PanelDish d = MakePanelDish(rng);
  std::mt19937 noise(8);
  const MeasuredPoints with = MeasurePanelDish(d, noise);
  noise.seed(8);
  const MeasuredPoints without = MeasurePanelDish(d, noise, {}, false);
  const Paraboloid truth = testing::TruthOf(d.dish);
  const PanelAnalysis a = AnalysePanels(with, truth, truth, Options(d));
  const PanelAnalysis b = AnalysePanels(without, truth, truth, Options(d));
  EXPECT_FALSE(b.weighted_by_covariances);
  // Isotropic, equal covariances weight the points alike: the same parameters.
  for (std::size_t k = 0; k < a.panels.size(); ++k) {
    EXPECT_LT((a.panels[k].parameters - b.panels[k].parameters).norm(), 1e-12);
    EXPECT_EQ(b.panels[k].sigma0_source, Sigma0Source::kPooled);
  }
  // The pooled σ0 estimates the 0.1 mm noise (1,296 redundancy: 2% σ).
  EXPECT_NEAR(b.pooled_sigma0, 0.1e-3, 0.01e-3);
  EXPECT_NEAR(b.panels[5].standard_errors[kPiston] / a.panels[5].standard_errors[kPiston],
              b.pooled_sigma0 / 0.1e-3, 1e-9);
  // Per-panel σ0 where the redundancy allows it.
  PanelOptions own = Options(d);
  own.per_panel_sigma0 = true;
  own.min_redundancy_for_own_sigma0 = 27;
  const PanelAnalysis c = AnalysePanels(without, truth, truth, own);
  EXPECT_EQ(c.panels[0].sigma0_source, Sigma0Source::kOwnPanel);
  EXPECT_NEAR(c.panels[0].standard_errors[kPiston] / b.panels[0].standard_errors[kPiston],
              c.panels[0].sigma0 / b.pooled_sigma0, 1e-9);
  own.min_redundancy_for_own_sigma0 = 28;
  EXPECT_EQ(AnalysePanels(without, truth, truth, own).panels[0].sigma0_source,
            Sigma0Source::kPooled);
}

TEST(AnalysePanels, BendingIsFittedButNotCorrected) {
  std::mt19937 rng(11);
  const PanelDish d = MakePanelDish(rng, 40, 0.5e-3);  // up to 0.5 mm/m² of bending
  const MeasuredPoints points = MeasurePanelDish(d, rng);
  const Paraboloid truth = testing::TruthOf(d.dish);
  const PanelAnalysis a = AnalysePanels(points, truth, truth, Options(d, true));
  const NormalisedErrors e = ErrorsAgainstTruth(a, d, 4);
  ASSERT_EQ(e.z.size(), 192u);
  EXPECT_LE(e.Beyond(3.0), kAllowedBeyondThreeSigma);
  EXPECT_LT(e.MaxAbs(), kFarOut);
  EXPECT_NEAR(e.Rms(), 1.0, kUnitRmsTolerance);
  for (const PanelFit& fit : a.panels) EXPECT_EQ(fit.redundancy, 36);
  // The bending stays in the residual after the rigid corrections: more than noise alone.
  const PanelAnalysis rigid_only = AnalysePanels(points, truth, truth, Options(d, false));
  EXPECT_GT(a.residual.rms_normal_m, 1.2 * 0.1e-3);
  EXPECT_GT(rigid_only.pooled_sigma0, 1.2);  // the rigid model misses the bending
  EXPECT_NEAR(a.pooled_sigma0, 1.0, 0.1);
}

TEST(AnalysePanels, UndeterminedPanelsSayWhyAndHaveNoNumbers) {
  std::mt19937 rng(5);
  PanelDish d = MakePanelDish(rng, 20);
  // Panel 0 loses its targets; panel 1's lie on one radial line (collinear).
  std::vector<testing::PanelTarget> kept;
  const RingSector& s1 = d.layout.panels[1].sector;
  const double mid = (s1.start_azimuth_rad + s1.end_azimuth_rad) / 2;
  int on_line = 0;
  for (const auto& t : d.targets) {
    if (t.panel == 0) continue;
    testing::PanelTarget copy = t;
    if (t.panel == 1) {
      const double r = 0.2 + 1.7 * (on_line++) / 20.0;
      const double x = r * std::cos(mid), y = r * std::sin(mid);
      copy.on_surface_in_dish =
          Eigen::Vector3d(x, y, (x * x + y * y) / (4 * d.dish.focal_length_m));
    }
    kept.push_back(copy);
  }
  // Panel 2 keeps 3 points: fewer than parameters + 1.
  std::vector<testing::PanelTarget> final_targets;
  int in_two = 0;
  for (const auto& t : kept) {
    if (t.panel == 2 && in_two++ >= 3) continue;
    final_targets.push_back(t);
  }
  d.targets = final_targets;
  const MeasuredPoints points = MeasurePanelDish(d, rng);
  const PanelAnalysis a =
      AnalysePanels(points, testing::TruthOf(d.dish), testing::TruthOf(d.dish), Options(d));
  EXPECT_FALSE(a.panels[0].determined);
  EXPECT_NE(a.panels[0].undetermined_reason.find("0 points"), std::string::npos)
      << a.panels[0].undetermined_reason;
  EXPECT_FALSE(a.panels[1].determined);
  EXPECT_NE(a.panels[1].undetermined_reason.find("collinear"), std::string::npos)
      << a.panels[1].undetermined_reason;
  EXPECT_NE(a.panels[1].undetermined_reason.find("tilt"), std::string::npos);
  EXPECT_FALSE(a.panels[2].determined);
  EXPECT_NE(a.panels[2].undetermined_reason.find("3 points"), std::string::npos);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(a.panels[k].adjusters.empty());
    EXPECT_EQ(a.panels[k].parameters.size(), 0);
  }
  EXPECT_TRUE(a.panels[3].determined);
  EXPECT_TRUE(std::isfinite(a.predicted.rms_normal_m));
  EXPECT_TRUE(std::isfinite(a.pooled_sigma0));
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings.back().find("3 of 48 panels are undetermined"), std::string::npos);
}

// The loop an antenna engineer runs: measure, set the screws, measure again. The re-measured
// refocused RMS must be what the analysis predicted.
TEST(AnalyseSurface, AdjustingByTheSettingsGivesThePredictedRms) {
  std::mt19937 rng(42);
  const PanelDish d = MakePanelDish(rng);
  const MeasuredPoints first = MeasurePanelDish(d, rng);
  SurfaceAnalysisOptions options;
  options.design_focal_length_m = d.dish.focal_length_m;
  options.fit_general_quadric = false;
  // The levelled model: the structure's own axes, on which the layout is given.
  options.construction_axes.kind = ConstructionAxes::Kind::kGiven;
  options.construction_axes.given = testing::TruthOf(d.dish);
  options.ruze_frequencies_hz = {10e9, 100e9, 1000e9};
  options.panels = Options(d);
  const SurfaceAnalysis before = AnalyseSurface(first, options);
  ASSERT_TRUE(before.panels);
  const PanelAnalysis& p = *before.panels;
  EXPECT_EQ(p.reference_kind, PanelReference::kBestFit);
  // Before the adjustment the panels' own figure is the refocused RMS.
  EXPECT_NEAR(p.before.rms_normal_m, before.refocused.figures.rms_normal_m, 1e-9);

  // Each panel moves rigidly by the plane its adjusters' corrections define, in the reference's
  // frame, where the settings were worked out.
  testing::ExtraMotion extra;
  const Paraboloid truth = testing::TruthOf(d.dish);
  for (const testing::PanelTarget& t : d.targets) {
    const PanelFit& fit = p.panels[t.panel];
    Eigen::MatrixXd a(fit.adjusters.size(), 3);
    Eigen::VectorXd c(fit.adjusters.size());
    for (std::size_t k = 0; k < fit.adjusters.size(); ++k) {
      const Eigen::Vector2d uv = fit.adjusters[k].position_m - fit.centre_m;
      a.row(k) << 1, uv.x(), uv.y();
      c(k) = fit.adjusters[k].correction_m;
    }
    const Eigen::Vector3d plane = a.colPivHouseholderQr().solve(c);
    const Eigen::Vector3d in_data = truth.vertex_m + truth.data_from_dish * t.on_surface_in_dish;
    const Eigen::Vector2d uv = p.layout_axes.ToDish(in_data).head<2>() - fit.centre_m;
    extra.push_back(plane.dot(Eigen::Vector3d(1, uv.x(), uv.y())));
  }
  options.panels.reset();
  const SurfaceAnalysis after = AnalyseSurface(MeasurePanelDish(d, rng, extra), options);
  const SurfaceFigures& remeasured = after.refocused.figures;
  // Both figures are RMS of about 1,440 points, each with a sampling σ of RMS/√(2N).
  const double sigma_normal =
      std::hypot(p.predicted.sigma_rms_normal_m, remeasured.rms_normal_m / std::sqrt(2.0 * 1440));
  const double sigma_half_path = std::hypot(p.predicted.sigma_rms_half_path_m,
                                            remeasured.rms_half_path_m / std::sqrt(2.0 * 1440));
  std::printf(
      "RMS before %.4f mm; residual %.4f mm; predicted %.4f ± %.4f mm; re-measured %.4f mm "
      "(normal); half-path predicted %.4f ± %.4f mm, re-measured %.4f mm\n",
      p.before.rms_normal_m * 1e3, p.residual.rms_normal_m * 1e3, p.predicted.rms_normal_m * 1e3,
      p.predicted.sigma_rms_normal_m * 1e3, remeasured.rms_normal_m * 1e3,
      p.predicted.rms_half_path_m * 1e3, p.predicted.sigma_rms_half_path_m * 1e3,
      remeasured.rms_half_path_m * 1e3);
  EXPECT_NEAR(remeasured.rms_normal_m, p.predicted.rms_normal_m, 2 * sigma_normal);
  EXPECT_NEAR(remeasured.rms_half_path_m, p.predicted.rms_half_path_m, 2 * sigma_half_path);
  EXPECT_LT(p.predicted.rms_normal_m, 0.5 * p.before.rms_normal_m);
  // Ruze: valid at 10 and 100 GHz; at 1 THz the unadjusted surface is beyond the formula.
  ASSERT_EQ(p.ruze.size(), 3u);
  EXPECT_TRUE(p.ruze[0].valid_after);
  EXPECT_GT(p.ruze[1].gain_factor_after, p.ruze[1].gain_factor_before);
  EXPECT_DOUBLE_EQ(p.ruze[1].gain_factor_after, RuzeGainFactor(p.predicted.rms_half_path_m, 100e9));
  EXPECT_FALSE(p.ruze[2].valid_before);
  EXPECT_EQ(p.ruze[2].gain_factor_before, 0.0);
  EXPECT_GT(p.ruze[2].loss_db_before, 4.34);
}

TEST(AnalyseSurface, PanelsLeaveOutTheBestFitsBlunders) {
  std::mt19937 rng(3);
  const PanelDish d = MakePanelDish(rng, 25);
  MeasuredPoints points = MeasurePanelDish(d, rng);
  points[10].position_m += 0.02 * testing::TruthOf(d.dish).Axis();  // 20 mm off the surface
  SurfaceAnalysisOptions options;
  options.design_focal_length_m = d.dish.focal_length_m;
  options.fit_general_quadric = false;
  options.construction_axes.kind = ConstructionAxes::Kind::kGiven;
  options.construction_axes.given = testing::TruthOf(d.dish);
  options.panels = Options(d);
  options.panels->reference = PanelReference::kDesign;
  const SurfaceAnalysis a = AnalyseSurface(points, options);
  ASSERT_TRUE(a.panels);
  // The 20 mm blunder and whatever else the best fit set aside are left out of the panel fits.
  ASSERT_FALSE(a.best_fit.blunders.empty());
  EXPECT_EQ(a.best_fit.blunders.front(), "T11");
  int used = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool blunder = a.best_fit.points[i].blunder;
    EXPECT_EQ(a.panels->points[i].used, !blunder) << points[i].id;
    used += !blunder;
  }
  EXPECT_EQ(a.panels->before.points, used);
  EXPECT_EQ(a.panels->reference_kind, PanelReference::kDesign);
  EXPECT_DOUBLE_EQ(a.panels->reference.focal_length_m, d.dish.focal_length_m);
}

TEST(PanelLayout, RingSectorsTileTheApertureAndNameTheirParts) {
  const PanelLayout layout = RingSectorLayout({0, 2, 4, 6}, {8, 16, 24}, 0.1);
  EXPECT_NO_THROW(layout.Validate());
  ASSERT_EQ(layout.panels.size(), 48u);
  EXPECT_EQ(layout.panels[8].id, "R2S1");
  double area = 0;
  for (const Panel& p : layout.panels) area += p.Area();
  EXPECT_NEAR(area, kPi * 36, 1e-9);
  EXPECT_EQ(layout.PanelAt({0.5 * std::cos(0.2), 0.5 * std::sin(0.2)}), 0);
  EXPECT_EQ(layout.PanelAt({7, 0}), -1);
  // The corner adjusters of R2S1.
  EXPECT_NEAR(
      (layout.panels[8].adjusters[0].position_m - 2 * Eigen::Vector2d(std::cos(0.1), std::sin(0.1)))
          .norm(),
      0, 1e-12);
  // The centroid of a half disc is 4R/(3π) from the centre.
  Panel half;
  half.id = "half";
  half.sector = {0, 3, 0, kPi};
  EXPECT_NEAR(half.Centre().y(), 4 * 3 / (3 * kPi), 1e-12);
  EXPECT_NEAR(half.Centre().x(), 0, 1e-12);
  Panel square;
  square.shape = Panel::Shape::kPolygon;
  square.polygon_m = {{1, 1}, {3, 1}, {3, 2}, {1, 2}};
  EXPECT_NEAR((square.Centre() - Eigen::Vector2d(2, 1.5)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(square.Area(), 2);
  EXPECT_TRUE(square.Contains({3, 1.5}));
  EXPECT_FALSE(square.Contains({3.01, 1.5}));
  EXPECT_TRUE(square.Contains({3.0005, 1.5}, 1e-3));
}

TEST(PanelLayout, SectorsWiderThanAHalfTurnDoNotOverlapTheCentre) {
  // A half ring's centroid (0.99 m here) lies in its hole, in the central disc; a full ring's at
  // the centre. Neither overlaps the disc. (Adjusters inside the sectors: a full disc's corners
  // are one point at the centre and one on the rim.)
  const std::vector<Eigen::Vector2d> inside{{0.5, 0.1}, {1, 0.4}, {0.5, 0.7}};
  EXPECT_NO_THROW(RingSectorLayout({0, 1, 2}, {1, 2}, 0, inside).Validate());
  EXPECT_NO_THROW(RingSectorLayout({0, 1, 2, 3}, {1, 1, 3}, 0.3, inside).Validate());
  // A half ring reaching into the disc does overlap it.
  PanelLayout layout = RingSectorLayout({0, 1, 2}, {1, 2}, 0, inside);
  layout.panels[2].sector.inner_radius_m = 0.5;
  ASSERT_TRUE(layout.FirstProblem());
  EXPECT_EQ(layout.FirstProblem()->message, "panels 'R1S1' and 'R2S2' overlap");
}

TEST(PanelLayout, SectorsOfATenthOfARadianAtLargeRadiiDoNotOverlapTheirNeighbours) {
  // 1 m sectors at 90–110 m: probes on the chords of an outline drawn in steps of 0.1 rad lay
  // 0.11 m inside the arc, 0.01 m into the ring below even after being drawn 2 % inwards, and
  // the layout was refused as "panels 'R1S1' and 'R2S1' overlap".
  EXPECT_FALSE(RingSectorLayout({90, 100, 110}, {60, 66}, 0.01).FirstProblem());
  PanelLayout layout = RingSectorLayout({90, 100, 110}, {60, 66}, 0.01);
  layout.panels[60].sector.inner_radius_m = 99.5;  // now half a metre into R1S1
  ASSERT_TRUE(layout.FirstProblem());
  EXPECT_EQ(layout.FirstProblem()->message, "panels 'R1S1' and 'R2S1' overlap");
}

// The overlap search compares only panels whose boxes meet: an Arecibo-sized layout (its 38,778
// panels) is checked whole, and a panel laid over it is found against the first panel it covers.
TEST(PanelLayout, LargeLayoutsAreCheckedWholeAndNameTheFirstPanelOverlapped) {
  const std::vector<int> sectors{24, 48, 96, 192, 384, 768, 1536, 3072, 6144, 12288, 15000};
  std::vector<double> radii{0};
  for (std::size_t k = 0; k < sectors.size(); ++k) radii.push_back(10.0 * (k + 1));
  PanelLayout layout = RingSectorLayout(radii, sectors, 0.05);
  ASSERT_EQ(layout.panels.size(), 39552u);
  EXPECT_FALSE(layout.FirstProblem());
  // A square over the sectors of ring 3 (20–30 m) from azimuth 0.05 rad on.
  Panel square;
  square.id = "over";
  square.shape = Panel::Shape::kPolygon;
  const Eigen::Vector2d at = 25 * Eigen::Vector2d(std::cos(0.1), std::sin(0.1));
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                        Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
    square.polygon_m.push_back(at + corner);
    square.adjusters.push_back({fmt::format("a{}", square.adjusters.size()), at + 0.5 * corner});
  }
  int first_covered = -1;
  for (int k = 0; k < static_cast<int>(layout.panels.size()) && first_covered < 0; ++k) {
    const Eigen::Vector2d c = layout.panels[k].Centre();
    if (square.Contains(c) || layout.panels[k].Contains(at)) first_covered = k;
  }
  ASSERT_GE(first_covered, 0);
  layout.panels.push_back(square);
  ASSERT_TRUE(layout.FirstProblem());
  EXPECT_EQ(layout.FirstProblem()->panel, static_cast<int>(layout.panels.size()) - 1);
  EXPECT_EQ(layout.FirstProblem()->message,
            fmt::format("panels '{}' and 'over' overlap", layout.panels[first_covered].id));
}

TEST(PanelLayout, RingsTimesSectorsAreBoundedBeforeAnyPanelIsMade) {
  const auto message = [](auto&& make) {
    try {
      make();
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Two billion panels would be made, and their overlaps searched, before this bound.
  EXPECT_NE(message([] {
              RingSectorLayout({0, 1, 2}, {8, 2000000000});
            }).find("2000000008 panels of 4 adjusters each"),
            std::string::npos);
  EXPECT_NE(message([] {
              RingSectorLayout({0, 1}, {kMaxLayoutPanels + 1});
            }).find("at most"),
            std::string::npos);
  const std::vector<Eigen::Vector2d> many(kMaxSectorAdjusters + 1, Eigen::Vector2d(0.5, 0.5));
  EXPECT_NE(message([&] {
              RingSectorLayout({1, 2}, {4}, 0, many);
            }).find("adjuster fractions"),
            std::string::npos);
  EXPECT_NO_THROW(RingSectorLayout({0, 1}, {kMaxLayoutPanels}));
  PanelLayout layout;
  layout.panels.resize(kMaxLayoutPanels + 1);
  ASSERT_TRUE(layout.FirstProblem());
  EXPECT_EQ(layout.FirstProblem()->panel, -1);
  EXPECT_NE(layout.FirstProblem()->message.find("at most"), std::string::npos);
}

TEST(PanelLayout, ValidateNamesWhatIsWrong) {
  const auto message = [](const PanelLayout& layout) {
    try {
      layout.Validate();
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PanelLayout layout = RingSectorLayout({1, 2}, {4});
  layout.panels[1].adjusters.pop_back();
  layout.panels[1].adjusters.pop_back();
  EXPECT_NE(message(layout).find("panel 'R1S2' has 2 adjusters"), std::string::npos);
  layout = RingSectorLayout({1, 2}, {4}, 0, {{0, 0.5}, {0.5, 0.5}, {1, 0.5}});
  EXPECT_NE(message(layout).find("on one line"), std::string::npos) << message(layout);
  layout = RingSectorLayout({1, 2}, {4});
  layout.panels[2].adjusters[0].position_m = {5, 5};
  EXPECT_NE(message(layout).find("adjuster 'A1'"), std::string::npos);
  EXPECT_NE(message(layout).find("outside"), std::string::npos);
  layout = RingSectorLayout({1, 2}, {4});
  layout.panels[3].sector.start_azimuth_rad -= 0.3;
  EXPECT_NE(message(layout).find("panels 'R1S3' and 'R1S4' overlap"), std::string::npos)
      << message(layout);
  layout = RingSectorLayout({1, 2}, {4});
  layout.panels[3].id = "R1S1";
  EXPECT_NE(message(layout).find("'R1S1' is given twice"), std::string::npos);
  // The first repeat in the panel's order ('B' at the third adjuster), not the first in sorted
  // order ('A').
  layout = RingSectorLayout({1, 2}, {4});
  const std::string ids = "BABA";
  for (std::size_t k = 0; k < ids.size(); ++k) layout.panels[1].adjusters[k].id = ids.substr(k, 1);
  EXPECT_NE(message(layout).find("panel 'R1S2' lists adjuster 'B' twice"), std::string::npos)
      << message(layout);
  layout = RingSectorLayout({1, 2}, {4});
  layout.panels[0].sector.outer_radius_m = 1;
  EXPECT_NE(message(layout).find("inner radius < outer radius"), std::string::npos);
  EXPECT_THROW(RingSectorLayout({2, 1}, {4}), InvalidArgumentError);
  EXPECT_THROW(RingSectorLayout({0, 1}, {0}), InvalidArgumentError);
  EXPECT_THROW(AnalysePanels({}, Paraboloid{}, Paraboloid{}, PanelOptions{}), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::surface
