// The elevation-series file: a valid file is read whole; every kind of bad input is an
// InputError naming the file, the line and the field.

#include "rtcal/io/elevation_series_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

class ElevationSeriesFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/rtcal-elevation-file-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "E30");
    Write("E30/surface.yaml",
          "rtcal_surface: 1\npoints: {file: points.csv}\n"
          "design: {focal_length: {value: 4.8, unit: m}}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  // A series file whose surveys section is `surveys` and whose other fields are `extra`.
  fs::path Series(const std::string& surveys, const std::string& extra = "") {
    Write("series.yaml",
          "rtcal_elevation_series: 1\nname: test\n" + extra + "surveys:\n" + surveys);
    return dir_ / "series.yaml";
  }
  // The message of the InputError reading `path` throws.
  std::string ErrorOf(const fs::path& path) {
    try {
      ReadElevationSeriesFile(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

constexpr const char* kOne =
    "  - {id: A, elevation: {value: 30, unit: deg}, surface: E30/surface.yaml}\n";

TEST_F(ElevationSeriesFileTest, ReadsAValidFile) {
  const fs::path path = Series(std::string(kOne) +
                                   "  - {elevation: {value: 1.2, unit: rad}, surface: "
                                   "E30/surface.yaml}\n",
                               "rigging_elevation: {value: 50, unit: deg}\nmodel: linear\n"
                               "reference: A\noutput: {directory: out}\n");
  const ElevationSeriesFile file = ReadElevationSeriesFile(path);
  EXPECT_EQ(file.name, "test");
  EXPECT_DOUBLE_EQ(file.options.rigging_elevation_rad, 50 * kDegree);
  EXPECT_EQ(file.options.model, surface::ElevationModel::kLinear);
  EXPECT_EQ(file.options.reference_id, "A");
  EXPECT_EQ(file.output_directory, dir_ / "out");
  ASSERT_EQ(file.surveys.size(), 2u);
  EXPECT_DOUBLE_EQ(file.surveys[0].elevation_rad, 30 * kDegree);
  EXPECT_DOUBLE_EQ(file.surveys[1].elevation_rad, 1.2);
  EXPECT_EQ(file.surveys[1].id, fmt::format("E{:g}", 1.2 / kDegree));  // the default id
  ASSERT_TRUE(file.surveys[0].surface_job.has_value());
  EXPECT_EQ(file.surveys[0].surface_job->points_file, dir_ / "E30" / "points.csv");
  const auto inputs = ElevationSeriesInputFiles(file);
  EXPECT_THAT(inputs, ::testing::Contains(dir_ / "E30" / "points.csv"));
  EXPECT_THAT(inputs, ::testing::Contains(path));
}

TEST_F(ElevationSeriesFileTest, DefaultsAreRiggingAt45AndAutoModel) {
  const ElevationSeriesFile file = ReadElevationSeriesFile(Series(kOne));
  EXPECT_DOUBLE_EQ(file.options.rigging_elevation_rad, 45 * kDegree);
  EXPECT_EQ(file.options.model, surface::ElevationModel::kAuto);
  EXPECT_TRUE(file.options.reference_id.empty());
  EXPECT_EQ(file.output_directory, dir_ / "elevation");
}

TEST_F(ElevationSeriesFileTest, EachBadInputNamesFileLineAndField) {
  struct Case {
    std::string surveys, extra, message, line;
  };
  const std::vector<Case> cases = {
      {"  - {id: A, elevation: {value: 30, unit: grad}, surface: E30/surface.yaml}\n", "",
       "surveys[0].elevation.unit must be one of deg, rad, got 'grad'", "line 4"},
      {"  - {id: A, elevation: {value: 95, unit: deg}, surface: E30/surface.yaml}\n", "",
       "surveys[0].elevation must be within 0 … 90°, got 95°", "line 4"},
      {"  - {id: A, elevation: 30, surface: E30/surface.yaml}\n", "",
       "surveys[0].elevation must be an angle", "line 4"},
      {"  - {id: A, elevation: {value: 30, unit: deg}}\n", "",
       "surveys[0] must give exactly one of 'surface'", "line 4"},
      {"  - {id: A, elevation: {value: 30, unit: deg}, surface: E30/surface.yaml, project: "
       "p.yaml}\n",
       "", "surveys[0] must give exactly one of", "line 4"},
      {std::string(kOne) + kOne, "", "surveys[1] has the id 'A' of an earlier survey", "line 5"},
      {kOne, "reference: B\n", "reference is 'B', which is no survey of the series", "line 3"},
      {kOne, "model: cubic\n", "model must be one of auto, homologous, linear, constant", "line 3"},
      {kOne, "rigging: 45\n", "rigging is not a known field", "line 3"},
      {"  - {id: A, elevation: {value: 30, unit: deg}, surface: E30/surface.yaml, tilt: 1}\n", "",
       "surveys[0].tilt is not a known field", "line 4"},
      {"[]\n", "", "surveys must be a list of surveys", "line 4"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(Series(c.surveys, c.extra));
    EXPECT_THAT(message, AllOf(HasSubstr(c.message), HasSubstr("series.yaml"), HasSubstr(c.line)))
        << c.surveys << c.extra;
  }
}

TEST_F(ElevationSeriesFileTest, WrongVersionAndMissingFilesAreNamed) {
  Write("v2.yaml", "rtcal_elevation_series: 2\nsurveys: []\n");
  EXPECT_THAT(ErrorOf(dir_ / "v2.yaml"),
              AllOf(HasSubstr("rtcal_elevation_series must be 1"), HasSubstr("v2.yaml: line 1")));
  EXPECT_THAT(ErrorOf(dir_ / "none.yaml"), HasSubstr("cannot open the elevation series file"));
  // A survey's job that does not exist: the job reader's own error, naming the job file.
  EXPECT_THAT(ErrorOf(Series("  - {id: A, elevation: {value: 30, unit: deg}, surface: x.yaml}\n")),
              AllOf(HasSubstr("cannot open the surface job file"), HasSubstr("x.yaml")));
}

}  // namespace
}  // namespace rtcal::io
