// The surface part of the reports: each figure the issue found wrong or misleading, now labelled,
// unit-ed and valued right (issue 22), checked against the analysis that computed it.

#include "rtcal/report/surface_report.h"

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/core/units.h"
#include "rtcal/surface/surface_analysis.h"

#include "synthetic_dish.h"

namespace rtcal::report {
namespace {

using testing::DishScenario;
using testing::MakeDish;
using testing::TruthOf;

struct Case {
  surface::Paraboloid truth;
  MeasuredPoints points;
  surface::SurfaceAnalysisOptions options;
  surface::SurfaceAnalysis analysis;
};

// A 12 m dish built 1 % short of its design focal length, 3 mm of surface error, measured with
// 0.5 mm covariances; the rim gives the construction axes.
Case MakeCase(bool weighted) {
  DishScenario s;
  s.noise_m = 3e-3;
  s.points = 400;
  std::mt19937 rng(17);
  Case c;
  c.points = MakeDish(s, rng);
  for (auto& p : c.points) p.covariance_m2 = Eigen::Matrix3d::Identity() * 0.25e-6;
  const surface::Paraboloid truth = TruthOf(s);
  c.truth = truth;
  for (int k = 0; k < 8; ++k) {
    const double phi = 2 * kPi * k / 8;
    const Eigen::Vector3d on(s.radius_m * std::cos(phi), s.radius_m * std::sin(phi),
                             s.radius_m * s.radius_m / (4 * s.focal_length_m));
    c.points.push_back({"R" + std::to_string(k), truth.vertex_m + truth.data_from_dish * on,
                        Eigen::Matrix3d::Identity() * 0.25e-6});
    c.options.construction_axes.rim_ids.push_back(c.points.back().id);
  }
  c.options.construction_axes.kind = surface::ConstructionAxes::Kind::kRim;
  c.options.design_focal_length_m = s.focal_length_m / 0.99;
  c.options.best_fit.use_point_covariances = weighted;
  c.options.ruze_frequencies_hz = {1.4e9, 30e9};
  c.options.published_focal_length = surface::PublishedFocalLength{s.focal_length_m, 1e-3, "truth"};
  c.analysis = surface::AnalyseSurface(c.points, c.options);
  return c;
}

std::string Markdown(const SurfaceReport& r) {
  Document doc{"t", r.sections};
  return doc.Markdown();
}

SurfaceReport ReportOf(const Case& c, bool show_warnings = true) {
  SurfaceReportInput in{"dish", c.points, c.analysis, c.options};
  in.show_warnings = show_warnings;
  return MakeSurfaceReport(in);
}

const OutputFile* FileNamed(const SurfaceReport& r, const std::string& name) {
  for (const auto& f : r.files) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

TEST(SurfaceReport, TheBestFitsSigma0IsALengthWithUnitWeightsAndAFactorWithCovariances) {
  const Case unit = MakeCase(false);
  ASSERT_FALSE(unit.analysis.best_fit.weighted_by_point_covariances);
  const std::string md = Markdown(ReportOf(unit));
  // Before: "σ0 = 0.011 (variance factor against the points' covariances)" for a unit-weight fit.
  EXPECT_NE(md.find(fmt::format("σ0 = {:.2f} mm (RMS normal residual with unit weights",
                                unit.analysis.best_fit.sigma0 * 1e3)),
            std::string::npos);
  EXPECT_EQ(md.find("variance factor"), std::string::npos);
  const Case weighted = MakeCase(true);
  ASSERT_TRUE(weighted.analysis.best_fit.weighted_by_point_covariances);
  EXPECT_NE(Markdown(ReportOf(weighted))
                .find(fmt::format("σ0 = {:.3g} (dimensionless variance factor",
                                  weighted.analysis.best_fit.sigma0)),
            std::string::npos);
}

TEST(SurfaceReport, EveryWarningOfTheAnalysisIsInTheSection) {
  const Case c = MakeCase(false);
  // A full dish of 400 points on one side of nothing: lateral shift and tilt correlate.
  ASSERT_FALSE(c.analysis.warnings.empty());
  const std::string md = Markdown(ReportOf(c));
  for (const std::string& w : c.analysis.warnings) {
    EXPECT_NE(md.find("> **Warning.** " + w), std::string::npos) << w;
  }
  // Where the report lists every stage's warnings elsewhere (the project's summary), not twice.
  EXPECT_EQ(Markdown(ReportOf(c, false)).find("**Warning.**"), std::string::npos);
}

TEST(SurfaceReport, TheRefocusedRmsIsShownAndSetsRuze) {
  const Case c = MakeCase(false);
  const std::string md = Markdown(ReportOf(c));
  const auto& r = c.analysis.refocused.figures;
  const auto& b = c.analysis.best_fit_axes.figures;
  // The design on the best-fit axes holds the 1 % focus error; the refocused surface does not.
  EXPECT_LT(r.rms_normal_m, 0.5 * b.rms_normal_m);
  EXPECT_NE(
      md.find(fmt::format("| refocused: about the best-fit paraboloid | {} | {:.2f} | {:.2f} |",
                          r.points, r.rms_axial_m * 1e3, r.rms_normal_m * 1e3)),
      std::string::npos);
  EXPECT_NE(md.find(fmt::format("| B: design on the best-fit axes | {} | {:.2f} | {:.2f} |",
                                b.points, b.rms_axial_m * 1e3, b.rms_normal_m * 1e3)),
            std::string::npos);
  EXPECT_NE(md.find("so B can exceed A"), std::string::npos);
  // Ruze from the refocused half-path RMS: valid at 1.4 GHz, beyond the formula at 30 GHz, where
  // no gain is printed (before: "gain loss 217.61 dB" as if it meant something).
  ASSERT_EQ(c.analysis.ruze.size(), 2u);
  const auto& low = c.analysis.ruze[0];
  const auto& high = c.analysis.ruze[1];
  EXPECT_EQ(low.rms_half_path_m, r.rms_half_path_m);
  ASSERT_TRUE(low.valid);
  ASSERT_FALSE(high.valid);
  EXPECT_NE(md.find(fmt::format("| {:.3f} | {:.2f} | {:.3f} | holds |", low.gain_factor,
                                low.loss_db, low.aperture_efficiency)),
            std::string::npos);
  EXPECT_NE(md.find(fmt::format("| – | – | – | not valid: ε > λ/4π = {:.2f} mm |",
                                high.wavelength_m / (4 * kPi) * 1e3)),
            std::string::npos);
  EXPECT_EQ(md.find(fmt::format("{:.2f}", high.loss_db)), std::string::npos);
}

TEST(SurfaceReport, FocalLengthVerdictsAndTheFeed) {
  const Case c = MakeCase(false);
  const std::string md = Markdown(ReportOf(c));
  const auto& d = c.analysis.focal_length_vs_design;
  EXPECT_FALSE(d.consistent);  // 1 % off at sub-millimetre σ
  EXPECT_NE(
      md.find(fmt::format("| {:.2f} | differs ({:.2f} > 1.96) |", d.test_value, d.test_value)),
      std::string::npos);
  ASSERT_TRUE(c.analysis.focal_length_vs_published);
  const auto& p = *c.analysis.focal_length_vs_published;
  EXPECT_NEAR(p.sigma_m,
              std::hypot(c.analysis.best_fit.standard_errors[surface::kFocalLength], 1e-3), 1e-15);
  EXPECT_NE(md.find("| best fit − published (σ combined) |"), std::string::npos);
  ASSERT_TRUE(c.analysis.feed);
  const Eigen::Vector3d move = c.analysis.feed->focus_shift.value * 1e3;
  EXPECT_NE(md.find(fmt::format("**Move the feed's phase centre by ({:.2f}, {:.2f}, {:.2f})",
                                move.x(), move.y(), move.z())),
            std::string::npos);
  // Where the truth puts the feed, in the design axes (the rim's, vertex height estimated for the
  // design f): within 4σ of the figure given.
  const surface::Paraboloid& design = c.analysis.construction_axes->design;
  const Eigen::Vector3d truth_focus = c.truth.vertex_m + c.truth.focal_length_m * c.truth.Axis();
  const Eigen::Vector3d design_focus = design.vertex_m + design.focal_length_m * design.Axis();
  const Eigen::Vector3d expected =
      design.data_from_dish.transpose() * (truth_focus - design_focus) * 1e3;
  const Eigen::Vector3d sigma = c.analysis.feed->focus_shift.Sigmas() * 1e3;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(move[k], expected[k], 4 * sigma[k]) << k;
}

TEST(SurfaceReport, DeviationsCsvStatesFrameUnitAndSignAndReadsBack) {
  const Case c = MakeCase(false);
  const SurfaceReport r = ReportOf(c);
  const OutputFile* csv = FileNamed(r, "deviations.csv");
  ASSERT_NE(csv, nullptr);
  std::istringstream in(csv->content);
  std::string line;
  int comments = 0;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) ++comments;
  EXPECT_GE(comments, 3);
  EXPECT_NE(csv->content.find("lengths in mm"), std::string::npos);
  EXPECT_NE(csv->content.find("construction (A) axes (right-handed; z along the axis towards"),
            std::string::npos);
  EXPECT_NE(csv->content.find("both positive towards the focus"), std::string::npos);
  EXPECT_EQ(line, "id,x_mm,y_mm,r_mm,design_axial_mm,refocused_normal_mm,sigma_mm,test,set_aside");
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << line;
    EXPECT_EQ(cells[0], c.points[rows].id);
    EXPECT_NEAR(std::stod(cells[4]), c.analysis.construction_axes->deviations[rows].axial_m * 1e3,
                1e-6);
    EXPECT_NEAR(std::stod(cells[5]), c.analysis.refocused.deviations[rows].normal_m * 1e3, 1e-6);
    EXPECT_NEAR(std::stod(cells[6]), c.analysis.refocused.sigma_m[rows] * 1e3, 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, c.points.size());
  // The maps say their sign too.
  const std::string md = Markdown(r);
  EXPECT_NE(md.find("positive (red) towards the focus (error-map.svg"), std::string::npos);
  EXPECT_NE(md.find("positive (red) towards the focus (error-map-refocused.svg"),
            std::string::npos);
  ASSERT_NE(FileNamed(r, "error-map-refocused.svg"), nullptr);
  EXPECT_NE(FileNamed(r, "error-map.svg")->content.find("+ towards focus"), std::string::npos);
}

}  // namespace
}  // namespace rtcal::report
