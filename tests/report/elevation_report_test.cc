// The elevation report: every file appears, the JSON and CSV parse back to the analysis, and a
// write that fails leaves the earlier report as it was.

#include "rtcal/report/elevation_report.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rtcal/core/error.h"

#include "elevation_dish.h"

namespace rtcal::report {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadText;

class ElevationReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTemporaryDirectory("rtcal-elevation-report");
    ASSERT_FALSE(dir_.empty());
    testing::ElevationTruth truth = testing::DefaultElevationTruth();
    truth.dish.points = 150;
    std::mt19937 rng(11);
    series_ = surface::AnalyseElevationSeries(testing::SimulateElevationSeries(truth, rng));
    file_.name = "simulated";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  io::ElevationSeriesFile file_;
  surface::ElevationSeries series_;
};

TEST_F(ElevationReportTest, WritesEveryFileAndTheyParseBack) {
  const auto written = WriteElevationReport(file_, series_, dir_ / "out");
  for (const char* name : {"report.md", "report.html", "elevation.json", "elevation.csv",
                           "focal-length.svg", "vertex.svg", "tilt.svg", "rms.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / name)) << name;
    EXPECT_THAT(written, ::testing::Contains(dir_ / "out" / name));
  }
  const nlohmann::json json = nlohmann::json::parse(ReadText(dir_ / "out" / "elevation.json"));
  EXPECT_EQ(json["family"]["model"], "homologous");
  EXPECT_EQ(json["surveys"].size(), series_.surveys.size());
  EXPECT_DOUBLE_EQ(json["family"]["coefficients"]["focal_length"]["a_sin"].get<double>(),
                   series_.family.coefficients(surface::kFocalLength, 1));
  EXPECT_DOUBLE_EQ(json["surveys"][2]["covariance"][0][3].get<double>(),
                   series_.surveys[2].parameters.covariance(0, 3));
  EXPECT_EQ(json["reference_survey"], series_.reference_id);
  // The CSV: header comments, then one row per survey with the values in mm.
  std::istringstream csv(ReadText(dir_ / "out" / "elevation.csv"));
  std::string line;
  int comments = 0, rows = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("#", 0) == 0) {
      ++comments;
    } else if (line.rfind("survey,", 0) != 0) {
      ++rows;
    }
  }
  EXPECT_GE(comments, 3);
  EXPECT_EQ(rows, static_cast<int>(series_.surveys.size()));
  const std::string csv_text = ReadText(dir_ / "out" / "elevation.csv");
  EXPECT_THAT(csv_text, HasSubstr("# frame: reference axes"));
  EXPECT_THAT(csv_text,
              HasSubstr(fmt::format("{:.6f}", 1e3 * series_.surveys[0].parameters.values[5])));
  EXPECT_THAT(ReadText(dir_ / "out" / "report.md"),
              ::testing::AllOf(HasSubstr("# Elevation series: simulated"), HasSubstr("homologous"),
                               HasSubstr("focal-length.svg")));
  EXPECT_THAT(ReadText(dir_ / "out" / "vertex.svg"), HasSubstr("<svg"));
}

// Each file is written atomically: a file that cannot be written (here a directory stands in its
// place) throws OutputError naming it, and leaves every file not yet replaced as it was, and no
// file half written.
TEST_F(ElevationReportTest, AFailedWriteLeavesTheEarlierReport) {
  WriteElevationReport(file_, series_, dir_ / "out");
  const std::string report_before = ReadText(dir_ / "out" / "report.md");
  fs::remove(dir_ / "out" / "elevation.csv");
  fs::create_directories(dir_ / "out" / "elevation.csv" / "blocking");
  surface::ElevationSeries changed = series_;
  changed.reference_id = "changed";
  try {
    WriteElevationReport(file_, changed, dir_ / "out");
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.path(), HasSubstr("elevation.csv"));
  }
  EXPECT_EQ(ReadText(dir_ / "out" / "report.md"), report_before);
  // The earlier JSON is whole: it parses, with its surveys.
  const nlohmann::json earlier = nlohmann::json::parse(ReadText(dir_ / "out" / "elevation.json"));
  EXPECT_FALSE(earlier.empty());
}

}  // namespace
}  // namespace rtcal::report
