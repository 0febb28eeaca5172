#include "rtcal/report/panel_files.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/document.h"

#include "panel_dish.h"

namespace rtcal::report {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The simulated 12 m dish (tests/surface/panel_dish.h), panel R1S1 without targets.
surface::PanelAnalysis Analysis(unsigned seed, double pitch_m = 1.5e-3) {
  std::mt19937 rng(seed);
  testing::PanelDish d = testing::MakePanelDish(rng, 20);
  std::vector<testing::PanelTarget> kept;
  for (const auto& t : d.targets) {
    if (t.panel != 0) kept.push_back(t);
  }
  d.targets = kept;
  surface::PanelOptions options;
  options.layout = d.layout;
  options.layout_source = "layouts/dish.yaml";
  options.thread_pitch_m = pitch_m;
  const surface::Paraboloid truth = testing::TruthOf(d.dish);
  return surface::AnalysePanels(testing::MeasurePanelDish(d, rng), truth, truth, options, {},
                                {10e9});
}

TEST(PanelCorrectionsCsv, StatesItsConventionsAndReadsBack) {
  const surface::PanelAnalysis a = Analysis(1);
  const std::string csv = PanelCorrectionsCsv(a);
  EXPECT_THAT(csv, HasSubstr("# frame: dish frame of the layout axes"));
  EXPECT_THAT(csv, HasSubstr("positive moves the panel towards the focus"));
  EXPECT_THAT(csv, HasSubstr("# thread pitch: 1.5000 mm"));
  EXPECT_THAT(csv, HasSubstr("# undetermined: R1S1: 0 points inside"));
  const io::TextTable table = io::ParseTextTable(csv, "panel-corrections.csv", "panel corrections");
  // R1S1 has no settings; the other 7 sectors of the inner ring 3 adjusters, the rest 4.
  ASSERT_EQ(table.rows.size(), 7u * 3 + 40 * 4);
  const int panel = table.Require("panel", ""), adjuster = table.Require("adjuster", "");
  const int x = table.Require("x_mm", ""), correction = table.Require("correction_mm", "");
  const int sigma = table.Require("sigma_mm", ""), turns = table.Require("turns", "");
  const int sigma_turns = table.Require("sigma_turns", "");
  std::size_t row = 0;
  for (const surface::PanelFit& fit : a.panels) {
    for (const surface::AdjusterSetting& s : fit.adjusters) {
      const io::TextTable::Row& r = table.rows[row++];
      EXPECT_EQ(table.Text(r, panel), fit.panel_id);
      EXPECT_EQ(table.Text(r, adjuster), s.id);
      // Positions to 0.01 mm, the rest to 4 decimals (half a unit of the last).
      EXPECT_NEAR(table.Number(r, x), s.position_m.x() * 1e3, 0.005);
      EXPECT_NEAR(table.Number(r, correction), s.correction_m * 1e3, 0.5e-4);
      EXPECT_NEAR(table.Number(r, sigma), s.sigma_m * 1e3, 0.5e-4);
      EXPECT_NEAR(table.Number(r, turns), s.correction_m / 1.5e-3, 0.5e-4);
      EXPECT_NEAR(table.Number(r, sigma_turns), s.sigma_m / 1.5e-3, 0.5e-4);
    }
  }
}

TEST(PanelFitsCsv, OneRowPerPanelWithTheReasonForAnUndeterminedOne) {
  const surface::PanelAnalysis a = Analysis(2);
  const io::TextTable table = io::ParseTextTable(PanelFitsCsv(a), "panel-fits.csv", "panel fits");
  ASSERT_EQ(table.rows.size(), 48u);
  const int determined = table.Require("determined", ""), reason = table.Require("reason", "");
  const int piston = table.Require("piston_mm", ""), points = table.Require("points", "");
  EXPECT_EQ(table.Text(table.rows[0], determined), "false");
  EXPECT_THAT(table.Text(table.rows[0], reason), HasSubstr("0 points inside"));
  EXPECT_FALSE(table.HasValue(table.rows[0], piston));
  EXPECT_EQ(table.Text(table.rows[5], determined), "true");
  EXPECT_EQ(table.Number(table.rows[5], points), 20);
  EXPECT_NEAR(table.Number(table.rows[5], piston), a.panels[5].parameters(0) * 1e3, 0.5e-4);
  EXPECT_EQ(table.Find("bending_mm_per_m2"), -1);  // not fitted
  EXPECT_EQ(table.Text(table.rows[5], table.Require("sigma0_source", "")), "a_priori");
}

TEST(PanelMapSvg, DrawsEveryPanelAndAdjusterWithItsValue) {
  const surface::PanelAnalysis a = Analysis(3);
  const std::string svg = PanelMapSvg(a, "12 m dish <test>");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("12 m dish &lt;test&gt;"));
  EXPECT_THAT(svg, HasSubstr("[mm]"));
  const std::regex panel_re(
      "class=\"panel\" data-panel=\"([^\"]+)\"( data-piston-mm=\"([^\"]+)\")?");
  std::map<std::string, std::string> pistons;
  for (std::sregex_iterator it(svg.begin(), svg.end(), panel_re), end; it != end; ++it) {
    pistons[(*it)[1]] = (*it)[3];
  }
  ASSERT_EQ(pistons.size(), 48u);
  EXPECT_EQ(pistons["R1S1"], "");  // undetermined: no value, grey
  EXPECT_NEAR(std::stod(pistons["R2S3"]), a.panels[10].parameters(0) * 1e3, 1e-5);
  const std::regex adjuster_re(
      "class=\"adjuster\" data-panel=\"([^\"]+)\" data-adjuster=\"([^\"]+)\" "
      "data-correction-mm=\"([^\"]+)\"");
  int adjusters = 0;
  for (std::sregex_iterator it(svg.begin(), svg.end(), adjuster_re), end; it != end; ++it) {
    ++adjusters;
    if ((*it)[1] == "R3S24" && (*it)[2] == "A4") {
      EXPECT_NEAR(std::stod((*it)[3]), a.panels[47].adjusters[3].correction_m * 1e3, 1e-5);
    }
  }
  EXPECT_EQ(adjusters, 7 * 3 + 40 * 4);
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PanelFiles, AFailedWriteLeavesTheEarlierFile) {
  const fs::path dir = fs::temp_directory_path() / "rtcal_panel_files_test";
  fs::remove_all(dir);
  const surface::PanelAnalysis first = Analysis(4), second = Analysis(5, 1.0e-3);
  WriteFiles(dir, PanelFiles(first, "first"));
  const std::string earlier_map = ReadAll(dir / "panel-map.svg");
  ASSERT_THAT(earlier_map, HasSubstr("first"));
  // A directory where panel-fits.csv should go: its rename fails, after the corrections file.
  fs::remove(dir / "panel-fits.csv");
  fs::create_directories(dir / "panel-fits.csv" / "child");
  try {
    WriteFiles(dir, PanelFiles(second, "second"));
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.path(), HasSubstr("panel-fits.csv"));
  }
  // The file written before the failure is whole; the one after it is the earlier one, intact.
  EXPECT_EQ(ReadAll(dir / "panel-corrections.csv"), PanelCorrectionsCsv(second));
  EXPECT_EQ(ReadAll(dir / "panel-map.svg"), earlier_map);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rtcal::report
