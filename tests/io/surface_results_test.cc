#include "rtcal/io/surface_results.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rtcal/core/error.h"
#include "rtcal/io/points_file.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/report/surface_report.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBundled =
    fs::path(RTCAL_SOURCE_DIR) / "calib/projects/ohio-state-1959/surface.yaml";

// Every number in the document is finite: nlohmann writes NaN and infinity as null, so a null
// where a number belongs would show here as a type change; count nulls outside the known optional
// fields instead.
void ExpectNoNumericNulls(const json& j, const std::string& where, int* nulls) {
  if (j.is_null()) {
    ++*nulls;
    ADD_FAILURE() << "null at " << where;
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      // Ruze's figures are null where the formula does not hold; the published comparison is null
      // without a published value.
      const bool optional = key == "focal_length_m" || key == "centre_m" || key == "failure" ||
                            key == "gain_factor" || key == "aperture_efficiency" ||
                            key == "vs_published" || key == "panels";
      if (!(optional && value.is_null())) ExpectNoNumericNulls(value, where + "." + key, nulls);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      ExpectNoNumericNulls(j[i], where + "[" + std::to_string(i) + "]", nulls);
  } else if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  }
}

// The bundled job, its points in metres (right-handed) and its construction vertex with them.
struct Bundled {
  Bundled() {
    job.analysis.construction_axes.given.vertex_m =
        ToRightHandedMetres(*job.given_vertex_in_file, table.unit, job.points_options);
  }
  SurfaceJob job = ReadSurfaceJob(kBundled);
  PointsTable table = ReadPointsTable(job.points_file, job.points_options);
  MeasuredPoints points = ToRightHandedMetres(table);
};

TEST(SurfaceResults, BundledJobWritesEveryOutputWithTheAnalysisValues) {
  Bundled bundled;
  SurfaceJob& job = bundled.job;
  const PointsTable& table = bundled.table;
  const MeasuredPoints& points = bundled.points;
  const surface::SurfaceAnalysis analysis = surface::AnalyseSurface(points, job.analysis);
  const PaperModeResult paper = RunPaperMode(table);

  const fs::path dir = fs::temp_directory_path() / "rtcal_surface_results_test";
  fs::remove_all(dir);
  const auto written = report::WriteSurfaceResults(dir, job, points, analysis, paper);
  // surface.json, deviations.csv, both maps as SVG and PNG, report.md and report.html.
  ASSERT_EQ(written.size(), 8u);
  for (const auto& path : written) EXPECT_GT(fs::file_size(path), 100u) << path;

  std::ifstream in(dir / "surface.json");
  const json doc = json::parse(in);
  EXPECT_EQ(doc["schema"], "rtcal.surface/1");
  EXPECT_EQ(doc["units"]["length"], "m");
  EXPECT_DOUBLE_EQ(doc["paraboloid"]["focal_length_m"].get<double>(),
                   analysis.best_fit.paraboloid.focal_length_m);
  EXPECT_DOUBLE_EQ(doc["focal_length"]["best_fit_se_m"].get<double>(),
                   analysis.best_fit.standard_errors[surface::kFocalLength]);
  EXPECT_EQ(doc["blunders"].get<std::vector<std::string>>(), analysis.best_fit.blunders);
  ASSERT_EQ(doc["points"].size(), points.size());
  int flagged = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const json& p = doc["points"][i];
    EXPECT_EQ(p["id"], points[i].id);
    EXPECT_DOUBLE_EQ(p["best_fit"]["normal_m"].get<double>(),
                     analysis.best_fit.points[i].deviation.normal_m);
    flagged += p["blunder"].get<bool>();
  }
  EXPECT_EQ(flagged, static_cast<int>(analysis.best_fit.blunders.size()));
  EXPECT_EQ(doc["ruze"].size(), 3u);
  EXPECT_EQ(doc["paper_mode"]["table_iii"].size(), 10u);
  EXPECT_EQ(doc["paper_mode"]["unit"], "mm");
  EXPECT_FALSE(doc["quadric"]["shape_decides_type"].get<bool>());
  int nulls = 0;
  ExpectNoNumericNulls(doc, "", &nulls);
  EXPECT_EQ(nulls, 0);

  // The CSV has a header with its unit and one row per point.
  std::ifstream csv(dir / "deviations.csv");
  std::string line;
  int rows = 0;
  bool unit_in_header = false;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (rows++ == 0) unit_in_header = line.find("mm") != std::string::npos;
  }
  EXPECT_TRUE(unit_in_header);
  EXPECT_EQ(rows - 1, static_cast<int>(points.size()));
  fs::remove_all(dir);
}

TEST(SurfaceResults, APanelAnalysisAddsItsFilesAndItsJson) {
  Bundled bundled;
  SurfaceJob& job = bundled.job;
  const MeasuredPoints& points = bundled.points;
  surface::PanelOptions panels;
  panels.layout = surface::RingSectorLayout({0, 3.05, 6.1}, {4, 8});  // the 40-ft aperture
  panels.thread_pitch_m = 1.5e-3;
  job.analysis.panels = panels;
  const surface::SurfaceAnalysis analysis = surface::AnalyseSurface(points, job.analysis);
  ASSERT_TRUE(analysis.panels);
  const fs::path dir = fs::temp_directory_path() / "rtcal_surface_results_panels_test";
  fs::remove_all(dir);
  const auto written = report::WriteSurfaceResults(dir, job, points, analysis, std::nullopt);
  // The 8 files of a job without panels and the panels' 3, after the maps.
  ASSERT_EQ(written.size(), 11u);
  EXPECT_EQ(written[6].filename(), "panel-corrections.csv");
  EXPECT_EQ(written[8].filename(), "panel-map.svg");
  std::ifstream md(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("### Panels and adjusters"), std::string::npos);
  std::ifstream in(dir / "surface.json");
  const json doc = json::parse(in);
  const json& p = doc["panels"];
  ASSERT_EQ(p["panels"].size(), 12u);
  EXPECT_EQ(p["reference"], "best_fit");
  EXPECT_DOUBLE_EQ(p["predicted"]["rms_normal_m"].get<double>(),
                   analysis.panels->predicted.rms_normal_m);
  int nulls = 0;
  ExpectNoNumericNulls(p, "panels", &nulls);
  EXPECT_EQ(nulls, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rtcal::io
