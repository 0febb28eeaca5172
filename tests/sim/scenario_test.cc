// Reading scenario files: a valid one, and errors that name file, line and field.

#include "rtcal/sim/scenario.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

// A scenario in a fresh directory beside a copy of nothing: it names the bundled camera by an
// absolute path, so that it can live in the temporary directory.
class ScenarioFile : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() /
                 ("rtcal_sim_scenario_" +
                  std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path path = directory_ / name;
    std::ofstream(path) << text;
    return path;
  }
  // A valid scenario with `replace` substituted for `original` (must occur).
  fs::path Scenario(const std::string& original = "", const std::string& replacement = "") {
    std::string text = std::string(R"(rtcal_scenario: 1
name: small
seed: 3
reflector:
  focal_length: {value: 18, unit: ft}
  diameter: {value: 40, unit: ft}
  deviations: {kind: table, file: dz.tsv}
targets:
  kind: rings
  rings:
    - {radius: {value: 3, unit: m}, count: 8}
    - {radius: {value: 6, unit: m}, count: 12}
  centre_target: C
cameras:
  - {id: p30, calibration: )") +
                       RTCAL_SOURCE_DIR + R"(/calib/cameras/wild-p30.yaml}
stations:
  kind: stereo_normal
  camera: p30
  base: {value: 7, unit: m}
  distance: {value: 25.5, unit: m}
noise:
  image_sigma: {value: 0.008, unit: mm}
  fiducial_sigma: {value: 0.002, unit: mm}
control:
  rim_levelling: {points: auto, sigma: {value: 1, unit: mm}}
  centre: C
  azimuth: {point: R2-01, axis: y}
  chaining_pins: {from: R2-04, to: R2-10, sigma: {value: 1, unit: mm}}
adjustment:
  data_snooping: {alpha: 0.001}
blunders: {fraction: 0.02, size_sigmas: [10, 50]}
surface:
  ruze_frequencies: {values: [1.42, 5.0], unit: GHz}
  error_map: {interval: {value: 5, unit: mm}, axes: construction}
)";
    if (!original.empty()) {
      const auto at = text.find(original);
      EXPECT_NE(at, std::string::npos) << original;
      if (at != std::string::npos) text.replace(at, original.size(), replacement);
    }
    Write("dz.tsv", "# test\npoint\tdz_mm\nR2-01\t12\nC\t-3\n");
    return Write("scenario.yaml", text);
  }

  // Reads `path` expecting an InputError at `line` in `field`; returns its message.
  std::string ExpectError(const fs::path& path, int line, const std::string& field) {
    try {
      sim::ReadScenario(path);
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().file, path.string()) << e.what();
      EXPECT_EQ(e.location().line, line) << e.what();
      EXPECT_EQ(e.location().field, field) << e.what();
      return e.what();
    }
    return "";
  }

  fs::path directory_;
};

TEST_F(ScenarioFile, ReadsAValidScenario) {
  const sim::Scenario s = sim::ReadScenario(Scenario());
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.reflector.focal_length_m, 18 * 0.3048);
  EXPECT_EQ(s.reflector.deviations, sim::DeviationKind::kTable);
  EXPECT_DOUBLE_EQ(s.reflector.table_dz_m.at("R2-01"), 0.012);
  EXPECT_EQ(sim::PlanTargets(s.targets, s.reflector.diameter_m).size(), 21u);
  EXPECT_EQ(s.stations.layout, sim::StationLayout::kStereoNormal);
  EXPECT_DOUBLE_EQ(s.stations.base_m, 7.0);
  EXPECT_DOUBLE_EQ(s.noise.image_sigma, 8e-6);
  EXPECT_EQ(s.control.azimuth_axis, 1);
  ASSERT_TRUE(s.control.chaining_pins.has_value());
  EXPECT_EQ(s.control.chaining_pins->to, "R2-10");
  EXPECT_TRUE(s.data_snooping);
  EXPECT_DOUBLE_EQ(s.blunders.fraction, 0.02);
  ASSERT_EQ(s.surface.analysis.ruze_frequencies_hz.size(), 2u);
  EXPECT_DOUBLE_EQ(s.surface.analysis.ruze_frequencies_hz[0], 1.42e9);
  EXPECT_DOUBLE_EQ(s.surface.analysis.design_focal_length_m, 18 * 0.3048);
  EXPECT_DOUBLE_EQ(s.surface.error_map_interval_m, 0.005);
  EXPECT_FALSE(s.surface.construction_axes_given);
}

TEST_F(ScenarioFile, SurfaceDesignComesFromTheReflector) {
  const std::string message = ExpectError(
      Scenario("surface:\n", "surface:\n  design: {focal_length: {value: 5, unit: m}}\n"), 33,
      "surface.design");
  EXPECT_NE(message.find("not a known field"), std::string::npos);
}

TEST_F(ScenarioFile, SurfaceRimPointThatIsNoTarget) {
  ExpectError(Scenario("surface:\n",
                       "surface:\n  construction_axes: {kind: rim, rim_points: "
                       "[R2-01, R2-02, X]}\n"),
              33, "surface.construction_axes.rim_points");
}

TEST_F(ScenarioFile, UnknownFieldNamesItsLine) {
  const std::string message = ExpectError(Scenario("seed: 3", "seed: 3\nsede: 4"), 4, "sede");
  EXPECT_NE(message.find("not a known field"), std::string::npos);
}

TEST_F(ScenarioFile, LengthWithoutAKnownUnit) {
  ExpectError(Scenario("{value: 7, unit: m}", "{value: 7, unit: yards}"), 19, "stations.base.unit");
}

TEST_F(ScenarioFile, PinThatIsNoTarget) {
  const std::string message =
      ExpectError(Scenario("to: R2-10", "to: R9-10"), 28, "control.chaining_pins.to");
  EXPECT_NE(message.find("R9-10"), std::string::npos);
}

TEST_F(ScenarioFile, NegativeSigma) {
  ExpectError(Scenario("image_sigma: {value: 0.008", "image_sigma: {value: -0.008"), 22,
              "noise.image_sigma");
}

// Found by fuzzing: a dish of 2·10⁵¹ m made the grid's step count overflow an int (undefined).
TEST_F(ScenarioFile, AGridTooFineForItsDishIsRefusedAtTheTargets) {
  const std::string grid = "kind: grid\n  spacing: {value: 0.01, unit: m}\n  centre_target: C";
  const std::string message = ExpectError(
      Scenario("kind: rings\n  rings:\n    - {radius: {value: 3, unit: m}, count: 8}\n    - "
               "{radius: {value: 6, unit: m}, count: 12}\n  centre_target: C",
               grid),
      9, "targets");
  EXPECT_NE(message.find("at most 250 spacings across the dish's radius"), std::string::npos)
      << message;
  EXPECT_NE(message.find("609.6 (radius 6.096 m, spacing 0.01 m)"), std::string::npos) << message;
}

// Found by fuzzing the panel layouts, the same here: a count mistyped by a few digits planned
// fifty million targets (a timeout) or two billion (out of memory) before anything was refused.
TEST_F(ScenarioFile, RingsOfTooManyTargetsAreRefusedAtTheCountThatExceeds) {
  const std::string message =
      ExpectError(Scenario("count: 12}", "count: 199993}"), 12, "targets.rings[1].count");
  EXPECT_NE(message.find("brings the rings to 200001 targets; at most 200000 in all"),
            std::string::npos)
      << message;
  ExpectError(Scenario("count: 8}", "count: 2000000000}"), 11, "targets.rings[0].count");
  // The library's own bound, for a scenario made in memory.
  sim::TargetSpec spec;
  spec.rings = {{1.0, 150000}, {2.0, 150000}};
  EXPECT_THROW(sim::PlanTargets(spec, 10.0), InvalidArgumentError);
  spec.rings = {{1.0, 100000}, {2.0, 100000}};
  EXPECT_EQ(sim::PlanTargets(spec, 10.0).size(), 200000u);
}

TEST_F(ScenarioFile, ConvergentStationsAreBounded) {
  const std::string convergent =
      "  kind: convergent\n  camera: p30\n  images: 20000\n  elevation_deg: 30\n";
  const std::string message = ExpectError(
      Scenario("  kind: stereo_normal\n  camera: p30\n  base: {value: 7, unit: m}\n", convergent),
      19, "stations.images");
  EXPECT_NE(message.find("must be 2 … 10000"), std::string::npos) << message;
}

TEST_F(ScenarioFile, MissingRequiredField) {
  ExpectError(Scenario("  camera: p30\n", ""), 17, "stations.camera");
}

TEST_F(ScenarioFile, StationCameraNotListed) {
  ExpectError(Scenario("  camera: p30", "  camera: p31"), 18, "stations.camera");
}

TEST_F(ScenarioFile, PixelSigmaForAPlateCamera) {
  ExpectError(Scenario("{value: 0.008, unit: mm}", "{value: 0.3, unit: px}"), 22,
              "noise.image_sigma.unit");
}

TEST_F(ScenarioFile, BadDeviationTableNamesItsFileAndLine) {
  const fs::path path = Scenario();
  Write("dz.tsv", "point\tdz_mm\nR2-01\t12\nC\tabc\n");
  try {
    sim::ReadScenario(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, (directory_ / "dz.tsv").string());
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().field, "dz");
  }
}

TEST_F(ScenarioFile, MissingFileIsAnInputError) { ExpectError(directory_ / "nothing.yaml", 0, ""); }

TEST_F(ScenarioFile, WrongSchemaVersion) {
  ExpectError(Scenario("rtcal_scenario: 1", "rtcal_scenario: 2"), 1, "rtcal_scenario");
}

// The scenarios bundled for end-to-end tests read, and say what the in-memory ones of the
// simulator tests say.
TEST(BundledScenarios, Read) {
  const std::string data = std::string(RTCAL_SOURCE_DIR) + "/tests/sim/data/";
  const sim::Scenario plate = sim::ReadScenario(data + "plate_pair.yaml");
  EXPECT_EQ(plate.stations.layout, sim::StationLayout::kStereoNormal);
  EXPECT_EQ(sim::PlanTargets(plate.targets, plate.reflector.diameter_m).size(), 29u);
  EXPECT_DOUBLE_EQ(plate.blunders.fraction, 0.03);
  const sim::Scenario digital = sim::ReadScenario(data + "convergent_digital.yaml");
  EXPECT_EQ(digital.stations.layout, sim::StationLayout::kConvergent);
  EXPECT_TRUE(digital.noise.image_sigma_in_pixels);
  EXPECT_EQ(digital.control.foreground.size(), 2u);
  EXPECT_DOUBLE_EQ(digital.stations.elevation_rad, 60 * 3.14159265358979323846 / 180);
}

}  // namespace
}  // namespace rtcal
