#include "rtcal/io/panel_layout.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/surface_job.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr const char* kSource = "layout.yaml";

constexpr const char* kRings = R"(rtcal_panels: 1
name: 12 m dish
frame: dish
unit: mm
angle_unit: deg
rings:
  radii: [0, 2000, 4000, 6000]
  sectors: [8, 16, 24]
  start_azimuth: 7.5
  adjusters: corners
)";

constexpr const char* kPanels = R"(rtcal_panels: 1
frame: dish
unit: m
angle_unit: rad
panels:
  - id: square
    polygon: [[1, 1], [3, 1], [3, 2], [1, 2]]
    adjusters: [{id: a, at: [1.1, 1.1]}, {id: b, at: [2.9, 1.1]}, {id: c, at: [2, 1.9]}]
  - id: wedge
    sector: {inner: 4, outer: 5, start: 0, end: 0.5}
    adjusters: [{id: a, at: [4.1, 0.1]}, {id: b, at: [4.9, 0.1]}, {id: c, at: [4.5, 1.0]}]
)";

TEST(PanelLayoutFile, ReadsRingsTimesSectorsInTheFilesUnits) {
  const surface::PanelLayout layout = ParsePanelLayout(kRings, kSource);
  ASSERT_EQ(layout.panels.size(), 48u);
  const surface::Panel& p = layout.panels[8];
  EXPECT_EQ(p.id, "R2S1");
  EXPECT_DOUBLE_EQ(p.sector.inner_radius_m, 2.0);
  EXPECT_DOUBLE_EQ(p.sector.outer_radius_m, 4.0);
  EXPECT_DOUBLE_EQ(p.sector.start_azimuth_rad, 7.5 * kDegree);
  ASSERT_EQ(p.adjusters.size(), 4u);
  EXPECT_NEAR(p.adjusters[3].position_m.norm(), 4.0, 1e-12);
}

TEST(PanelLayoutFile, ReadsPolygonsAndSectorsOneByOne) {
  const surface::PanelLayout layout = ParsePanelLayout(kPanels, kSource);
  ASSERT_EQ(layout.panels.size(), 2u);
  EXPECT_EQ(layout.panels[0].shape, surface::Panel::Shape::kPolygon);
  EXPECT_DOUBLE_EQ(layout.panels[0].Area(), 2.0);
  EXPECT_EQ(layout.panels[1].shape, surface::Panel::Shape::kRingSector);
  EXPECT_DOUBLE_EQ(layout.panels[1].sector.end_azimuth_rad, 0.5);
  EXPECT_EQ(layout.panels[1].adjusters[2].id, "c");
}

InputError ErrorFor(const std::string& yaml) {
  try {
    ParsePanelLayout(yaml, kSource);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return InputError("none", {});
}

// `text` with the first occurrence of `from` replaced by `to`.
std::string With(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(PanelLayoutFile, EveryProblemNamesFileLineAndField) {
  InputError e = ErrorFor(std::string(kRings) + "colour: red\n");
  EXPECT_THAT(e.what(), HasSubstr("colour is not a known field"));
  EXPECT_EQ(e.location().file, kSource);
  EXPECT_EQ(e.location().line, 11);

  e = ErrorFor(With(kRings, "rtcal_panels: 1", "rtcal_panels: 2"));
  EXPECT_THAT(e.what(), HasSubstr("rtcal_panels must be 1"));
  EXPECT_EQ(e.location().line, 1);

  e = ErrorFor(With(kRings, "frame: dish\n", ""));
  EXPECT_THAT(e.what(), HasSubstr("missing the required field 'frame'"));
  e = ErrorFor(With(kRings, "frame: dish", "frame: site"));
  EXPECT_THAT(e.what(), HasSubstr("frame must be one of dish, got 'site'"));
  EXPECT_EQ(e.location().field, "frame");
  EXPECT_EQ(e.location().line, 3);

  e = ErrorFor(With(kRings, "unit: mm", "unit: furlong"));
  EXPECT_EQ(e.location().field, "unit");
  e = ErrorFor(With(kRings, "angle_unit: deg\n", ""));
  EXPECT_THAT(e.what(), HasSubstr("must give angle_unit"));

  e = ErrorFor(std::string(kRings) + "panels: []\n");
  EXPECT_THAT(e.what(), HasSubstr("exactly one of rings"));

  e = ErrorFor(With(kRings, "[0, 2000, 4000, 6000]", "[0, 4000, 2000, 6000]"));
  EXPECT_THAT(e.what(), HasSubstr("ascending"));
  EXPECT_EQ(e.location().field, "rings");
  EXPECT_EQ(e.location().line, 7);

  // Rings × sectors that would make millions of panels: refused before any is made.
  e = ErrorFor(With(kRings, "[8, 16, 24]", "[8, 16, 2400000]"));
  EXPECT_THAT(e.what(), HasSubstr("at most 100000 panels"));
  EXPECT_THAT(e.what(), HasSubstr("got 2400024 panels of 4 adjusters each"));
  EXPECT_EQ(e.location().field, "rings");
  EXPECT_EQ(e.location().line, 7);

  e = ErrorFor(With(kRings, "adjusters: corners", "adjusters: [[0, 0], [1, 1]]"));
  EXPECT_THAT(e.what(), HasSubstr("panel 'R1S1' has 2 adjusters; a rigid panel needs at least 3"));

  e = ErrorFor(With(kRings, "adjusters: corners", "adjusters: [[0, 0], [1.5, 1]]"));
  EXPECT_THAT(e.what(), HasSubstr("must be fractions in [0, 1]"));
  EXPECT_EQ(e.location().field, "rings.adjusters[1]");

  // An adjuster outside its panel: an error at the panel, naming the adjuster.
  e = ErrorFor(With(kPanels, "{id: c, at: [2, 1.9]}", "{id: c, at: [2, 2.9]}"));
  EXPECT_THAT(e.what(), HasSubstr("adjuster 'c' at (2.0000, 2.9000) m lies outside the panel"));
  EXPECT_EQ(e.location().line, 6);
  EXPECT_EQ(e.location().field, "panels[0]");

  e = ErrorFor(With(kPanels, "{id: c, at: [2, 1.9]}", "{id: c, at: [2, 1.1]}"));
  EXPECT_THAT(e.what(), HasSubstr("on one line"));

  e = ErrorFor(With(kPanels, "inner: 4, outer: 5", "inner: 5, outer: 5"));
  EXPECT_THAT(e.what(), HasSubstr("panel 'wedge' needs 0 <= inner radius < outer radius"));
  EXPECT_EQ(e.location().line, 9);
  EXPECT_EQ(e.location().field, "panels[1]");

  e = ErrorFor(
      With(kPanels, "polygon: [[1, 1], [3, 1], [3, 2], [1, 2]]", "polygon: [[1, 1], [3, 1]]"));
  EXPECT_THAT(e.what(), HasSubstr("at least 3 vertices, got 2"));

  e = ErrorFor(With(kPanels, "id: wedge", "id: square"));
  EXPECT_THAT(e.what(), HasSubstr("panel id 'square' is given twice"));
  EXPECT_EQ(e.location().line, 9);

  // A third panel over the square.
  e = ErrorFor(std::string(kPanels) +
               "  - id: copy\n    polygon: [[2, 1.5], [4, 1.5], [4, 2.5]]\n"
               "    adjusters: [{id: a, at: [2.1, 1.5]}, {id: b, at: [3.9, 1.5]}, "
               "{id: c, at: [3.9, 2.4]}]\n");
  EXPECT_THAT(e.what(), HasSubstr("panels 'square' and 'copy' overlap"));
  EXPECT_EQ(e.location().line, 12);

  e = ErrorFor(With(kPanels, "    sector:", "    colour: red\n    sector:"));
  EXPECT_THAT(e.what(), HasSubstr("colour is not a known field"));
  EXPECT_EQ(e.location().line, 10);

  e = ErrorFor(With(kPanels, "{id: a, at: [1.1, 1.1]}", "{id: a, at: [1.1]}"));
  EXPECT_EQ(e.location().field, "panels[0].adjusters[0].at");
}

// The surface job's `panels` key, its layout file relative to the job's directory.
class SurfaceJobPanels : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "layouts");
    std::ofstream(dir_ / "layouts/dish.yaml") << kRings;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Job(const std::string& panels) {
    const fs::path job = dir_ / "job.yaml";
    std::ofstream(job) << "rtcal_surface: 1\npoints: {file: p.tsv}\n"
                          "design: {focal_length: {value: 4.8, unit: m}}\n"
                       << panels;
    return job;
  }
  // One directory per test: ctest runs the tests of this fixture in parallel processes.
  const fs::path dir_ =
      fs::temp_directory_path() / (std::string("rtcal_surface_job_panels_") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(SurfaceJobPanels, ReadsTheLayoutAndItsOptions) {
  const SurfaceJob job = ReadSurfaceJob(
      Job("panels: {layout: layouts/dish.yaml, thread_pitch: {value: 1.25, unit: mm}, "
          "bending: true, reference: design}\n"));
  ASSERT_TRUE(job.analysis.panels);
  const surface::PanelOptions& p = *job.analysis.panels;
  EXPECT_EQ(p.layout.panels.size(), 48u);
  EXPECT_DOUBLE_EQ(p.thread_pitch_m, 1.25e-3);
  EXPECT_TRUE(p.bending);
  EXPECT_EQ(p.reference, surface::PanelReference::kDesign);
  EXPECT_EQ(fs::path(p.layout_source), dir_ / "layouts/dish.yaml");
  // Defaults: no bending, the best fit.
  const SurfaceJob plain = ReadSurfaceJob(
      Job("panels: {layout: layouts/dish.yaml, thread_pitch: {value: 1, unit: mm}}\n"));
  EXPECT_FALSE(plain.analysis.panels->bending);
  EXPECT_EQ(plain.analysis.panels->reference, surface::PanelReference::kBestFit);
}

TEST_F(SurfaceJobPanels, ProblemsNameTheJobsField) {
  const auto error = [&](const std::string& panels) {
    try {
      ReadSurfaceJob(Job(panels));
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << panels;
    return InputError("none", {});
  };
  InputError e = error("panels: {layout: nope.yaml, thread_pitch: {value: 1, unit: mm}}\n");
  EXPECT_THAT(e.what(), HasSubstr("names 'nope.yaml', which is no file"));
  EXPECT_EQ(e.location().field, "panels.layout");
  EXPECT_EQ(e.location().line, 4);
  e = error("panels: {layout: layouts/dish.yaml}\n");
  EXPECT_THAT(e.what(), HasSubstr("missing the required field 'thread_pitch'"));
  e = error("panels: {layout: layouts/dish.yaml, thread_pitch: {value: 0, unit: mm}}\n");
  EXPECT_EQ(e.location().field, "panels.thread_pitch");
  e = error(
      "panels: {layout: layouts/dish.yaml, thread_pitch: {value: 1, unit: mm}, "
      "reference: rim}\n");
  EXPECT_THAT(e.what(), HasSubstr("must be one of best_fit, design"));
  e = error("panels: {layout: layouts/dish.yaml, thread_pitch: {value: 1, unit: mm}, turns: 2}\n");
  EXPECT_THAT(e.what(), HasSubstr("turns is not a known field"));
  // A problem inside the layout names the layout file.
  std::ofstream(dir_ / "layouts/dish.yaml") << With(kRings, "frame: dish", "frame: site");
  e = error("panels: {layout: layouts/dish.yaml, thread_pitch: {value: 1, unit: mm}}\n");
  EXPECT_EQ(fs::path(e.location().file), dir_ / "layouts/dish.yaml");
  EXPECT_EQ(e.location().line, 3);
}

}  // namespace
}  // namespace rtcal::io
