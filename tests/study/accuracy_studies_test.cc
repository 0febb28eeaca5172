// The accuracy studies in their reduced, seeded forms: the geometry helpers against closed-form
// answers, and each study's empirical/predicted ratio within its Monte Carlo tolerance. The full
// studies are `rtcal_ba study all` (docs/accuracy-studies.md).

#include "rtcal/study/accuracy_studies.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/study/study_report.h"

#include "../sim/sim_test_util.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

const fs::path kCalib = fs::path(RTCAL_SOURCE_DIR) / "calib";

camera::CameraCalibration P30() {
  return camera::LoadCameraCalibration((kCalib / "cameras" / "wild-p30.yaml").string());
}

sim::ScenarioCamera WideAngle() {
  sim::ScenarioCamera camera;
  camera.id = "wide";
  camera.calibration_path = kCalib / "cameras" / "wide-angle-plate.yaml";
  camera.calibration = camera::LoadCameraCalibration(camera.calibration_path.string());
  return camera;
}

// A ratio of empirical to predicted error is consistent with 1 when within `k` of its Monte Carlo
// standard errors — and the test means something only when that standard error is small.
void ExpectConsistentWithOne(double ratio, double standard_error, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_LT(standard_error, 0.06);
  EXPECT_GT(standard_error, 0.0);
  EXPECT_LE(std::abs(ratio - 1.0), 3.5 * standard_error)
      << "ratio " << ratio << " ± " << standard_error;
}

// Both stereo-normal stations looking down the axis (as sim::SimulateProject places them).
Eigen::Vector2d ImageOf(const camera::CameraCalibration& camera,
                        const study::StereoNormalGeometry& geometry, int station,
                        const Eigen::Vector3d& point) {
  const Eigen::Vector3d centre((station == 0 ? -0.5 : 0.5) * geometry.base_m, 0.0,
                               geometry.distance_m);
  const Eigen::Vector3d d = point - centre;
  return *camera.model.ImageFromCam(Eigen::Vector3d(d.x(), -d.y(), -d.z()));
}

TEST(FillFormat, TheRimTouchesTheFormatLessItsMarginInBothImages) {
  const sim::Scenario ohio = sim::ReadScenario(kCalib / "ohio40.yaml");
  const camera::CameraCalibration p30 = P30();
  const study::StereoNormalGeometry geometry = study::FillFormat(p30, ohio.reflector, 1e-3);
  // The bundled scenario's hand computation: 25.0 m and 6.8 m.
  EXPECT_NEAR(geometry.distance_m, ohio.stations.distance_m, 0.05);
  EXPECT_NEAR(geometry.base_m, ohio.stations.base_m, 0.05);
  // The rim's extremes land exactly 1 mm inside the format: on y from either station, on x at
  // the far side from each.
  const double r = 0.5 * ohio.reflector.diameter_m;
  const double h = r * r / (4.0 * ohio.reflector.focal_length_m);
  const Eigen::Vector2d half = 0.5 * p30.format_size_m();
  EXPECT_NEAR(std::abs(ImageOf(p30, geometry, 0, {-0.5 * geometry.base_m, r, h}).y()),
              half.y() - 1e-3, 1e-12);
  EXPECT_NEAR(ImageOf(p30, geometry, 0, {r, 0, h}).x(), half.x() - 1e-3, 1e-12);
  EXPECT_NEAR(ImageOf(p30, geometry, 1, {-r, 0, h}).x(), -(half.x() - 1e-3), 1e-12);
}

TEST(FillFormat, RefusesADigitalCameraAndADishTooWideForTheBase) {
  const sim::Scenario ohio = sim::ReadScenario(kCalib / "ohio40.yaml");
  const camera::CameraCalibration digital =
      camera::LoadCameraCalibration((kCalib / "cameras" / "fullframe-24mm.yaml").string());
  EXPECT_THROW(study::FillFormat(digital, ohio.reflector), InvalidArgumentError);
  // A format as wide as it is high leaves no base for a whole rim in both images.
  camera::CameraCalibration square = P30();
  square.plate->format_height_m = square.plate->format_width_m;
  EXPECT_THROW(study::FillFormat(square, ohio.reflector), InvalidArgumentError);
}

TEST(HallertForeground, PointsLieOnTheLowerFormatOfBothImagesBetweenCamerasAndDish) {
  const camera::CameraCalibration p30 = P30();
  const study::StereoNormalGeometry geometry{25.0, 6.8};
  const auto points = study::HallertForeground(p30, geometry, 6);
  ASSERT_EQ(points.size(), 6u);
  const Eigen::Vector2d half = 0.5 * p30.format_size_m();
  for (const sim::ForegroundPoint& point : points) {
    SCOPED_TRACE(point.id);
    EXPECT_GT(point.position_m.z(), 0.15 * geometry.distance_m);
    EXPECT_LT(point.position_m.z(), 0.65 * geometry.distance_m);
    for (int station = 0; station < 2; ++station) {
      const Eigen::Vector2d xy = ImageOf(p30, geometry, station, point.position_m);
      EXPECT_LE(std::abs(xy.x()), half.x());
      EXPECT_GT(xy.y(), 0.5 * half.y());  // the lower half: image y points down
      EXPECT_LE(xy.y(), half.y());
    }
  }
  EXPECT_THROW(study::HallertForeground(p30, geometry, 2), InvalidArgumentError);
}

TEST(IntersectionPrecision, MatchesTheNormalCaseFormulas) {
  // One target at the vertex seen from the two stations: σ_X = σ_Y = σ d / (c √2) and
  // σ_Z = √2 σ d² / (c b) (two rays, parallax along the base).
  const camera::CameraCalibration p30 = P30();
  const double d = 20.0, b = 5.0, sigma = 8e-6, c = p30.model.c_m();
  sim::SimulatedProject simulated;
  simulated.truth.points.push_back({"C", sim::PointRole::kTarget, Eigen::Vector3d::Zero(), 0.0});
  simulated.truth.points.push_back(
      {"F", sim::PointRole::kForeground, Eigen::Vector3d(0, 0, 5), 0.0});  // not a target
  simulated.truth.cameras.push_back({"p30", p30.model});
  simulated.project.cameras.push_back({"p30", {}, p30, {}});
  Eigen::Matrix3d looking_down;
  looking_down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d centre((k == 0 ? -0.5 : 0.5) * b, 0.0, d);
    simulated.truth.images.push_back(
        {k == 0 ? "left" : "right",
         "p30",
         Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(looking_down), centre),
         {}});
    io::ProjectImage image;
    image.id = simulated.truth.images.back().id;
    image.camera_id = "p30";
    image.frame = io::MeasurementFrame::kImage;
    image.sigma = sigma;
    image.points = {{"C", Eigen::Vector2d::Zero(), {}}, {"F", Eigen::Vector2d::Zero(), {}}};
    simulated.project.images.push_back(image);
  }
  const study::PooledErrors pooled = study::IntersectionPrecision(simulated);
  const double sigma_xy = sigma * d / (c * std::sqrt(2.0));
  const double sigma_z = std::sqrt(2.0) * sigma * d * d / (c * b);
  EXPECT_NEAR(pooled.rms_z_m, sigma_z, 1e-9 * sigma_z);
  EXPECT_NEAR(pooled.rms_m, std::sqrt((2 * sigma_xy * sigma_xy + sigma_z * sigma_z) / 3.0),
              1e-9 * sigma_z);
}

TEST(PaperStudy, ReducedFormAgreesWithItsPredictions) {
  study::PaperStudyOptions options;
  options.scenario = sim::ReadScenario(kCalib / "ohio40.yaml");
  options.wide_angle_camera = WideAngle();
  options.trials = 30;
  const study::PaperStudy paper = study::RunPaperStudy(options);
  ASSERT_EQ(paper.variants.size(), 4u);
  for (const study::PaperVariant& variant : paper.variants) {
    ExpectConsistentWithOne(variant.precision.ratio, variant.precision.ratio_standard_error,
                            variant.name);
    ExpectConsistentWithOne(variant.precision.ratio_z, variant.precision.ratio_z_standard_error,
                            variant.name + " (z)");
    EXPECT_EQ(variant.precision.trials, 30);
  }
  // The second row's image noise was chosen for a reading error of 1.2 mm per coordinate.
  EXPECT_NEAR(paper.variants[1].reading_error_alone.rms_m, 1.2e-3, 1e-9);
  EXPECT_EQ(paper.variants[2].foreground_points, 6);
  // The wide-angle camera is closer (larger scale) on a relatively longer base.
  const study::PaperVariant& wide = paper.variants[3];
  EXPECT_LT(wide.geometry.distance_m, 0.6 * paper.variants[0].geometry.distance_m);
  EXPECT_GT(wide.geometry.base_m / wide.geometry.distance_m,
            paper.variants[0].geometry.base_m / paper.variants[0].geometry.distance_m);
  EXPECT_LT(wide.precision.predicted.rms_m, paper.variants[0].precision.predicted.rms_m);

  const std::vector<study::StudyFile> files = study::PaperStudyFiles(paper);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_NE(files[0].content.find("| (b) wide-angle"), std::string::npos);
  EXPECT_EQ(std::count(files[1].content.begin(), files[1].content.end(), '\n'), 5);
}

TEST(AxesStudy, NoiseFreeExactDishGivesTheDesignAxesEveryWay) {
  study::AxesStudyOptions options;
  options.scenario = test::PlatePairScenario();
  options.scenario.reflector.deviations = sim::DeviationKind::kNone;
  options.scenario.noise.noise_free = true;
  options.random_surface_rms_m = 0.0;
  options.trials = 2;
  const study::AxesStudy axes = study::RunAxesStudy(options);
  ASSERT_EQ(axes.cases.size(), 2u);
  for (const study::AxisSpread& method : axes.cases[0].methods) {
    SCOPED_TRACE(method.method);
    EXPECT_EQ(method.trials, 2);
    EXPECT_LT(method.tilt_bias_rad, 1e-7);
    EXPECT_LT(method.vertex_bias_m.norm(), 1e-6);
    EXPECT_LT(method.vertex_lateral_spread_m, 1e-6);
  }
}

TEST(AxesStudy, ReducedFormShowsTheShapeAloneDoesNotFixTheAxes) {
  study::AxesStudyOptions options;
  options.scenario = sim::ReadScenario(kCalib / "ohio40.yaml");
  options.trials = 20;
  const study::AxesStudy axes = study::RunAxesStudy(options);
  for (const study::AxesStudyCase& c : axes.cases) {
    SCOPED_TRACE(c.surface);
    ASSERT_EQ(c.methods.size(), 3u);
    const study::AxisSpread& quadric = c.methods[0];
    const study::AxisSpread& paraboloid = c.methods[1];
    const study::AxisSpread& rim = c.methods[2];
    EXPECT_GE(quadric.trials, 18);
    EXPECT_EQ(rim.trials, 20);
    // Ockert's finding: the levelled rim fixes the axis far better than the fitted shapes.
    EXPECT_LT(5.0 * rim.tilt_spread_rad, quadric.tilt_spread_rad);
    EXPECT_LT(5.0 * rim.tilt_spread_rad, paraboloid.tilt_spread_rad);
    EXPECT_LT(5.0 * rim.vertex_lateral_spread_m, paraboloid.vertex_lateral_spread_m);
    EXPECT_GT(paraboloid.reported_tilt_sigma_rad, 0.0);
    EXPECT_EQ(quadric.reported_tilt_sigma_rad, 0.0);
  }
  // A surface drawn afresh per trial is what the paraboloid fit's a-posteriori standard errors
  // assume: they then match the spread (20 trials: ±12 % for a spread, 3.5 of those allowed).
  const study::AxisSpread& random_fit = axes.cases[1].methods[1];
  EXPECT_NEAR(random_fit.tilt_spread_rad / random_fit.reported_tilt_sigma_rad, 1.0, 0.4);
  EXPECT_NEAR(random_fit.vertex_lateral_spread_m / random_fit.reported_vertex_lateral_sigma_m, 1.0,
              0.4);
  EXPECT_EQ(study::AxesStudyFiles(axes).size(), 2u);
}

TEST(ModernStudy, ReducedFormAgreesWithItsPredictionsAndScales) {
  const sim::Scenario file = sim::ReadScenario(kCalib / "studies" / "modern-12m.yaml");
  study::ModernStudyOptions options;
  options.scenario = study::ConfigureModernScenario(file, {12, 60, 0.02});
  options.trials = 12;
  options.scaling_trials = 3;
  options.images = {8, 16};
  options.targets = {};
  options.noise_px = {0.02, 0.04};
  const study::ModernStudy modern = study::RunModernStudy(options);
  EXPECT_EQ(modern.main.configuration.images, 12);
  EXPECT_NEAR(modern.main.precision.points, 60, 3);
  ExpectConsistentWithOne(modern.main.precision.ratio, modern.main.precision.ratio_standard_error,
                          "main");
  // The largest distance between targets: at most the outer ring's diameter.
  EXPECT_LE(modern.main.precision.object_size_m, 11.9 + 1e-9);
  EXPECT_GT(modern.main.precision.object_size_m, 11.5);
  EXPECT_GT(modern.main.relative_precision, 1e5);
  // Twice the noise, half the precision: the predictions are linear in the image sigma.
  ASSERT_EQ(modern.by_noise.size(), 2u);
  EXPECT_NEAR(modern.by_noise[0].predicted_relative_precision /
                  modern.by_noise[1].predicted_relative_precision,
              2.0, 1e-3);
  ASSERT_EQ(modern.by_images.size(), 2u);
  EXPECT_GT(modern.by_images[1].predicted_relative_precision,
            1.2 * modern.by_images[0].predicted_relative_precision);
  const std::vector<study::StudyFile> files = study::ModernStudyFiles(modern);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[2].name, "modern-network-scaling.svg");
  const std::string& svg = files[2].content;
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  // Two panels drawn (images, noise; no targets series), each with its prediction line.
  std::size_t lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 2u);
}

TEST(ModernStudy, ConfigurationScalesTheRingsAndRejectsNonsense) {
  const sim::Scenario file = sim::ReadScenario(kCalib / "studies" / "modern-12m.yaml");
  const sim::Scenario more = study::ConfigureModernScenario(file, {20, 577, 0.05});
  EXPECT_EQ(more.stations.images, 20);
  EXPECT_TRUE(more.noise.image_sigma_in_pixels);
  EXPECT_DOUBLE_EQ(more.noise.image_sigma, 0.05);
  EXPECT_EQ(sim::PlanTargets(more.targets, more.reflector.diameter_m).size(), 577u);
  EXPECT_FALSE(more.data_snooping);
  EXPECT_THROW(study::ConfigureModernScenario(file, {1, 100, 0.02}), InvalidArgumentError);
  EXPECT_THROW(study::ConfigureModernScenario(file, {12, 100, 0.0}), InvalidArgumentError);
  EXPECT_THROW(study::ConfigureModernScenario(test::ConvergentDigitalScenario(), {12, 100, 0.02}),
               InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal

namespace rtcal {
namespace {

TEST(HonestPrecisionFile, ListsEveryConfigurationWithItsRatio) {
  study::PaperStudy paper;
  paper.variants.resize(2);
  paper.variants[0].name = "one";
  paper.variants[0].precision.trials = 10;
  paper.variants[0].precision.ratio = 1.012;
  paper.variants[0].precision.ratio_standard_error = 0.02;
  paper.variants[1].name = "two";
  study::AxesStudy axes;
  axes.cases.resize(1);
  axes.cases[0].surface = "random";
  study::AxisSpread fit;
  fit.method = "paraboloid fit";
  fit.trials = 26;  // a spread's relative standard error 1 / √(4 · 25) = 0.1
  fit.tilt_spread_rad = 1.1e-3;
  fit.reported_tilt_sigma_rad = 1e-3;
  fit.vertex_lateral_spread_m = 0.3;
  fit.reported_vertex_lateral_sigma_m = 0.3;
  study::AxisSpread rim;  // reports no σ: no row
  rim.method = "levelled rim";
  rim.trials = 26;
  axes.cases[0].methods = {fit, rim};
  study::ModernStudy modern;
  modern.main.configuration = {40, 289, 0.02};
  modern.by_noise.resize(2);
  const study::StudyFile file = study::HonestPrecisionFile(paper, axes, modern);
  EXPECT_EQ(file.name, "honest-precision.md");
  EXPECT_NE(file.content.find("| paper-1959 | one | 10 | 1.012 ± 0.020 |"), std::string::npos)
      << file.content;
  EXPECT_NE(file.content.find("paraboloid fit: tilt spread / the fit's tilt σ | 26 | 1.100 ± 0.100 "
                              "| vertex across: 1.000 ± 0.100 |"),
            std::string::npos)
      << file.content;
  EXPECT_EQ(file.content.find("levelled rim"), std::string::npos);
  std::size_t rows = 0;
  for (std::size_t at = file.content.find("\n| "); at != std::string::npos;
       at = file.content.find("\n| ", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 1u + 2u + 1u + 1u + 2u);  // header, paper, axes, modern main and noise series
}

}  // namespace
}  // namespace rtcal
