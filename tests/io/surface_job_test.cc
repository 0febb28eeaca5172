#include "rtcal/io/surface_job.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kBundled =
    fs::path(RTCAL_SOURCE_DIR) / "calib/projects/ohio-state-1959/surface.yaml";

TEST(SurfaceJob, ReadsTheBundledOhioStateJob) {
  const SurfaceJob job = ReadSurfaceJob(kBundled);
  EXPECT_DOUBLE_EQ(job.analysis.design_focal_length_m, 18 * kFoot);  // k = 72 ft = 4f
  EXPECT_EQ(job.points_options.scale_denominator, 60);
  EXPECT_EQ(job.points_options.handedness, Handedness::kLeft);
  EXPECT_TRUE(fs::exists(job.points_file));
  ASSERT_TRUE(job.given_vertex_in_file.has_value());
  EXPECT_EQ(*job.given_vertex_in_file, Eigen::Vector3d(200, 200, 166.70));
  EXPECT_EQ(job.analysis.construction_axes.kind, surface::ConstructionAxes::Kind::kGiven);
  EXPECT_EQ(job.analysis.ruze_frequencies_hz.size(), 3u);
  EXPECT_DOUBLE_EQ(job.analysis.ruze_frequencies_hz[0], 1.42e9);
  EXPECT_DOUBLE_EQ(job.error_map_interval_m, 0.010);
  EXPECT_TRUE(job.paper_mode);
  EXPECT_EQ(job.output_directory, kBundled.parent_path() / "results");
  // The taper weights the figures, not the fit, unless asked.
  EXPECT_EQ(job.analysis.figures_taper.edge_taper_db, 10);
  EXPECT_TRUE(job.analysis.best_fit.taper.IsUniform());
  EXPECT_EQ(job.analysis.best_fit.snooping_level, SnoopingLevel::kPerTest);
}

class BadSurfaceJob : public ::testing::Test {
 protected:
  InputError ErrorFor(const std::string& yaml) {
    const fs::path path = fs::temp_directory_path() / "rtcal_bad_surface_job.yaml";
    std::ofstream(path) << yaml;
    try {
      ReadSurfaceJob(path);
    } catch (const InputError& e) {
      fs::remove(path);
      return e;
    }
    fs::remove(path);
    ADD_FAILURE() << "no InputError for:\n" << yaml;
    return InputError("none", {});
  }
};

constexpr const char* kMinimal =
    "rtcal_surface: 1\npoints: {file: p.tsv}\ndesign: {focal_length: {value: 5, unit: m}}\n";

TEST_F(BadSurfaceJob, EveryProblemNamesItsFieldAndLine) {
  InputError e = ErrorFor(std::string(kMinimal) + "snooping_alfa: 0.01\n");
  EXPECT_THAT(e.what(), HasSubstr("snooping_alfa is not a known field"));
  EXPECT_EQ(e.location().line, 4);

  e = ErrorFor("rtcal_surface: 2\npoints: {file: p.tsv}\ndesign: {k: {value: 1, unit: m}}\n");
  EXPECT_THAT(e.what(), HasSubstr("rtcal_surface must be 1"));

  e = ErrorFor("rtcal_surface: 1\npoints: {file: p.tsv}\n");
  EXPECT_THAT(e.what(), HasSubstr("missing the required field 'design'"));

  e = ErrorFor(
      "rtcal_surface: 1\npoints: {file: p.tsv}\ndesign: {focal_length: {value: 5, unit: "
      "furlong}}\n");
  EXPECT_THAT(e.what(), HasSubstr("design.focal_length.unit must be one of m, mm"));
  EXPECT_EQ(e.location().line, 3);

  e = ErrorFor(
      "rtcal_surface: 1\npoints: {file: p.tsv}\ndesign: {focal_length: {value: 5, unit: "
      "m}, k: {value: 20, unit: m}}\n");
  EXPECT_THAT(e.what(), HasSubstr("exactly one of focal_length or k"));

  e = ErrorFor(
      "rtcal_surface: 1\npoints: {file: p.tsv}\ndesign: {focal_length: {value: -5, unit: "
      "m}}\n");
  EXPECT_THAT(e.what(), HasSubstr("focal length > 0"));

  e = ErrorFor(std::string(kMinimal) + "snooping_alpha: 2\n");
  EXPECT_THAT(e.what(), HasSubstr("snooping_alpha must be 0 (no snooping) or in [1e-12, 0.5)"));
  // Positive but too small for a critical value: refused here, not after the fit as
  // "probability must be in (0, 1), got 1".
  e = ErrorFor(std::string(kMinimal) + "snooping_alpha: 1e-300\n");
  EXPECT_THAT(e.what(), HasSubstr("snooping_alpha must be 0 (no snooping) or in [1e-12, 0.5)"));
  EXPECT_EQ(e.location().field, "snooping_alpha");

  e = ErrorFor(std::string(kMinimal) + "snooping_level: all\n");
  EXPECT_THAT(e.what(), HasSubstr("snooping_level"));
  EXPECT_THAT(e.what(), HasSubstr("test"));
  EXPECT_THAT(e.what(), HasSubstr("family"));
  EXPECT_EQ(e.location().field, "snooping_level");

  e = ErrorFor(std::string(kMinimal) + "construction_axes: {kind: given, vertex: [1, 2]}\n");
  EXPECT_THAT(e.what(), HasSubstr("construction_axes.vertex must be a list of 3 numbers"));

  e = ErrorFor(std::string(kMinimal) + "points: {file: q.tsv}\n");
  EXPECT_THAT(e.what(), HasSubstr("points is given twice"));
  EXPECT_EQ(e.location().line, 4);

  e = ErrorFor(
      "rtcal_surface: 1\npoints: {file: p.tsv, handedness: upside}\ndesign: {k: {value: "
      "1, unit: m}}\n");
  EXPECT_THAT(e.what(), HasSubstr("points.handedness must be one of right, left, got 'upside'"));

  e = ErrorFor("rtcal_surface: 1\npoints: [unclosed\n");
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));

  e = ErrorFor(std::string(kMinimal) + "focal_zones: many\n");
  EXPECT_THAT(e.what(), HasSubstr("focal_zones must be a whole number, got 'many'"));

  // A mistyped count once allocated its zones: 2·10⁹ of them is about 130 GB.
  e = ErrorFor(std::string(kMinimal) + "focal_zones: 2000000000\n");
  EXPECT_THAT(e.what(), HasSubstr("focal_zones must be at most 1000"));
  EXPECT_EQ(e.location().line, 4);
}

TEST(SurfaceJob, MissingFileIsAnInputError) {
  EXPECT_THROW(ReadSurfaceJob("/no/such/job.yaml"), InputError);
}

}  // namespace
}  // namespace rtcal::io
