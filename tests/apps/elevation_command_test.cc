// rtcal_ba elevation end to end: a simulated series written as surface jobs and point files, run
// by the command; its outputs, summary and exit codes.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "elevation_dish.h"
#include "run_command.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadText;

class ElevationCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTemporaryDirectory("rtcal-elevation-cli");
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs rtcal_ba with `args`; its exit code, stdout in out_ and stderr in err_.
  int Run(const std::string& args) {
    return testing::RunCommand(RTCAL_BA, args, dir_, &out_, &err_);
  }

  fs::path dir_;
  std::string out_, err_;
};

TEST_F(ElevationCommand, RunsASimulatedSeriesAndWritesTheReport) {
  testing::ElevationTruth truth = testing::DefaultElevationTruth();
  truth.dish.points = 300;
  std::mt19937 rng(5);
  testing::WriteElevationSeries(truth, rng, dir_ / "series");
  const fs::path series = dir_ / "series" / "series.yaml";
  ASSERT_EQ(Run("elevation '" + series.string() + "' --quiet"), 0) << out_ << err_;
  EXPECT_THAT(out_, HasSubstr("simulated 12 m dish: 7 surveys"));
  EXPECT_THAT(out_, HasSubstr("[1/7] E15 at 15°"));
  EXPECT_THAT(out_, HasSubstr("homologous model, rigging elevation 45°, reference axes of E45"));
  EXPECT_THAT(out_, HasSubstr("family fit  chi2"));
  const fs::path out = dir_ / "series" / "elevation";
  for (const char* name : {"report.md", "report.html", "elevation.json", "elevation.csv",
                           "focal-length.svg", "vertex.svg", "tilt.svg", "rms.svg"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const nlohmann::json json = nlohmann::json::parse(ReadText(out / "elevation.json"));
  EXPECT_EQ(json["surveys"].size(), 7u);
  // The drift of the focal length along the axis: 3 mm per unit of sin ε − sin ε_r, recovered.
  const auto& f = json["family"]["coefficients"]["focal_length"];
  EXPECT_LT(std::abs(f["a_sin"].get<double>() - truth.drift(5, 0)),
            3 * f["standard_errors"][1].get<double>());
  // Again without --force: the report is refused (bad input, 3) and left as it was.
  const std::string before = ReadText(out / "elevation.json");
  EXPECT_EQ(Run("elevation '" + series.string() + "' --quiet"), 3);
  EXPECT_THAT(err_, HasSubstr("--force"));
  EXPECT_EQ(ReadText(out / "elevation.json"), before);
  // --output elsewhere, --force over it.
  EXPECT_EQ(Run("elevation '" + series.string() + "' --quiet --output '" +
                (dir_ / "other").string() + "'"),
            0);
  EXPECT_EQ(Run("elevation '" + series.string() + "' --quiet --force --output '" +
                (dir_ / "other").string() + "'"),
            0);
  EXPECT_TRUE(fs::exists(dir_ / "other" / "report.md"));
}

TEST_F(ElevationCommand, BadInputAndDegenerateSeriesExitWithTheirCodes) {
  std::ofstream(dir_ / "bad.yaml") << "rtcal_elevation_series: 1\nsurvey: []\n";
  EXPECT_EQ(Run("elevation '" + (dir_ / "bad.yaml").string() + "'"), 3);
  EXPECT_THAT(err_, HasSubstr("survey is not a known field"));
  // One elevation: the elevation dependence is undetermined, a solve failure (4).
  testing::ElevationTruth truth = testing::DefaultElevationTruth();
  truth.dish.points = 100;
  truth.elevations_deg = {40};
  std::mt19937 rng(6);
  testing::WriteElevationSeries(truth, rng, dir_ / "one");
  std::string text = ReadText(dir_ / "one" / "series.yaml");
  text.replace(text.find("model: homologous"), 17, "model: auto");
  std::ofstream(dir_ / "one" / "series.yaml") << text;
  EXPECT_EQ(Run("elevation '" + (dir_ / "one" / "series.yaml").string() + "' --quiet"), 4);
  EXPECT_THAT(err_, HasSubstr("elevation dependence is undetermined"));
  EXPECT_FALSE(fs::exists(dir_ / "one" / "elevation"));
}

}  // namespace
}  // namespace rtcal
