// Camera calibration from rendered images of a tag board, through the project pipeline (the
// photographs detected, the board's corners as held control, the bundle adjustment with
// self-calibration), checked against the truth it was rendered with and against
// cv::calibrateCamera on the same detections.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <unistd.h>

#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/targets/tag_renderer.h"

#include "photo_project.h"
#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

namespace fs = std::filesystem;
using Model = camera::CollinearityModel;

constexpr int kViews = 12;
// The board: 10 × 7 tags of 30 mm at 40 mm pitch.
constexpr int kColumns = 10, kRows = 7;
constexpr double kPitch = 0.040, kSize = 0.030;

// The truth: the tests' camera with a little K3 as well.
Model TrueModel() {
  auto p = testing::TestModel().parameters();
  p[Model::kK3] = -2.0e11;  // −2e-7 mm⁻⁶: 0.4 px at the image corners
  return Model(p);
}

struct Calibration {
  pipeline::ProjectRun run;
  fs::path dir;
};

// Renders the views (seeded: distances 0.55–0.8 m, tilts up to about 35°, any roll, the board
// anywhere in the frame so that the corners of the format are covered) and runs the project.
const Calibration& Calibrated() {
  static const Calibration calibration = [] {
    Calibration out;
    // One directory per process: ctest runs this suite's tests side by side.
    out.dir =
        fs::temp_directory_path() / ("rtcal_targets_calibration_" + std::to_string(::getpid()));
    fs::remove_all(out.dir);
    fs::create_directories(out.dir);
    const auto sensor = testing::TestSensor();
    const std::vector<SceneTag> board = TagsOnPlane(kColumns, kRows, 0, kPitch, kSize);
    const Eigen::Vector3d centre(0.5 * (kColumns - 1) * kPitch, 0.5 * (kRows - 1) * kPitch, 0);
    std::mt19937_64 random(2024);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    TagRenderOptions options;
    options.blur_sigma_px = 0.7;
    options.noise_sigma = 0.01;
    options.supersampling = 4;
    std::string images;
    for (int v = 0; v < kViews; ++v) {
      // One draw per statement: the order in which a compiler evaluates a call's arguments is
      // unspecified, and gcc and clang would otherwise render different views.
      const double distance = 0.675 + 0.125 * uniform(random);
      const double direction_x = 0.6 * uniform(random);
      const double direction_y = 0.6 * uniform(random);
      const double aim_x = 0.12 * uniform(random);
      const double aim_y = 0.09 * uniform(random);
      const double roll = M_PI * uniform(random);
      const Eigen::Vector3d direction(direction_x, direction_y, -1.0);
      const Eigen::Vector3d aim = centre + Eigen::Vector3d(aim_x, aim_y, 0.0);
      TagRenderCamera camera{TrueModel(), sensor,
                             testing::LookAt(aim + distance * direction.normalized(), aim,
                                             -Eigen::Vector3d::UnitY(), roll)};
      options.seed = v + 1;
      const RenderedTags rendered = RenderTags(board, camera, options);
      WriteGreyImage(out.dir / fmt::format("view{:02d}.png", v), rendered.image);
      images += fmt::format(
          "  - {{id: view{0:02d}, camera: cam, image: view{0:02d}.png, "
          "sigma: {{value: 0.025, unit: px}}}}\n",
          v);
    }
    // Start values as a user has them: the nominal lens, no distortion.
    testing::WriteCameraFile(out.dir / "nominal.yaml", "nominal", Model::Ideal(8.2e-3), sensor);
    std::ofstream(out.dir / "board.yaml") << fmt::format(
        "rtcal_targets: 1\nname: board\ntag_size: {{value: 30, unit: mm}}\nmeasure: corners\n"
        "coordinates: {{unit: mm}}\n"
        "board: {{columns: {}, rows: {}, pitch: {{value: 40, unit: mm}}}}\n",
        kColumns, kRows);
    std::ofstream(out.dir / "project.yaml")
        << "rtcal_project: 1\nname: board calibration\n"
           "cameras:\n  - {id: cam, calibration: nominal.yaml,\n"
           "     self_calibration: [c, x0, y0, K1, K2, K3, P1, P2]}\n"
           "targets: board.yaml\nimages:\n"
        << images << "adjustment: {datum: control, data_snooping: false}\n";
    out.run = pipeline::RunProject(io::ReadProject(out.dir / "project.yaml"));
    return out;
  }();
  return calibration;
}

TEST(BoardCalibration, RecoversTheCameraWithinItsErrorsAndAgreesWithOpenCv) {
  const Calibration& c = Calibrated();
  // Nothing left out (the χ² test may still note that 0.025 px is not the exact sigma).
  for (const auto& w : c.run.warnings) EXPECT_EQ(w.find("left out"), std::string::npos) << w;
  ASSERT_TRUE(c.run.measured_project);  // the photographs' project, measured
  ASSERT_EQ(c.run.measured_project->images.size(), static_cast<std::size_t>(kViews));
  const adjust::AdjustedCamera& camera = c.run.adjustment.cameras.at(0);
  ASSERT_TRUE(camera.has_covariance);
  const double sigma0 = c.run.adjustment.statistics.sigma0;
  std::printf(
      "sigma0 %.3f, image points %zu\n| parameter | truth | estimate | a-posteriori "
      "sigma | (estimate - truth)/sigma |\n|---|---|---|---|---|\n",
      sigma0, c.run.network.image_points.size());
  const Eigen::VectorXd sigmas = camera.StandardErrors() * sigma0;
  for (std::size_t i = 0; i < camera.free_parameters.size(); ++i) {
    const Model::Parameter p = camera.free_parameters[i];
    const double truth = TrueModel().parameters()[p];
    const double estimate = camera.model.parameters()[p];
    std::printf("| %s | %.6g | %.6g | %.3g | %+.2f |\n", Model::ParameterName(p), truth, estimate,
                sigmas[i], (estimate - truth) / sigmas[i]);
    // 3 σ: a test that holds for any honest set of standard errors with 8 parameters.
    EXPECT_LT(std::abs(estimate - truth), 3 * sigmas[i]) << Model::ParameterName(p);
  }
  // The detections are as good as the 0.025 px the accuracy table gives for these conditions
  // (σ0 within a factor of 2 of 1).
  EXPECT_GT(sigma0, 0.5);
  EXPECT_LT(sigma0, 2.0);

  // cv::calibrateCamera on the same detections (one test: the rendering is the expensive part).
  const auto& field = *c.run.measured_project->targets;
  std::map<std::string, Eigen::Vector3d> board;
  for (const auto& k : field.KnownPoints()) board[k.id] = k.position_m;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const io::ProjectImage& image : c.run.measured_project->images) {
    object_points.emplace_back();
    image_points.emplace_back();
    for (const io::ImagePointRecord& p : image.points) {
      const Eigen::Vector3d& x = board.at(p.point_id);
      object_points.back().emplace_back(x.x(), x.y(), x.z());
      image_points.back().emplace_back(p.xy.x(), p.xy.y());
    }
  }
  const auto sensor = testing::TestSensor();
  const camera::OpenCvIntrinsics start = camera::OpenCvIntrinsicsFrom(Model::Ideal(8.2e-3), sensor);
  cv::Mat k =
      (cv::Mat_<double>(3, 3) << start.fx_px, 0, start.cx_px, 0, start.fy_px, start.cy_px, 0, 0, 1);
  cv::Mat dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  // Same model as rtcal's set: fx = fy (B1 held at 0), k1 k2 p1 p2 k3.
  const double rms = cv::calibrateCamera(
      object_points, image_points, cv::Size(sensor.width_px(), sensor.height_px()), k, dist, rvecs,
      tvecs, cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_ASPECT_RATIO,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-15));
  camera::OpenCvIntrinsics intrinsics;
  intrinsics.fx_px = k.at<double>(0, 0);
  intrinsics.fy_px = k.at<double>(1, 1);
  intrinsics.cx_px = k.at<double>(0, 2);
  intrinsics.cy_px = k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) intrinsics.dist_coeffs[i] = dist.at<double>(i);
  const Model opencv = camera::ModelFromOpenCvIntrinsics(intrinsics, sensor);
  std::printf(
      "cv::calibrateCamera rms %.4f px\n| parameter | rtcal | OpenCV | sigma | "
      "(rtcal - OpenCV)/sigma |\n|---|---|---|---|---|\n",
      rms);
  for (std::size_t i = 0; i < camera.free_parameters.size(); ++i) {
    const Model::Parameter p = camera.free_parameters[i];
    const double ours = camera.model.parameters()[p];
    const double theirs = opencv.parameters()[p];
    std::printf("| %s | %.6g | %.6g | %.3g | %+.3f |\n", Model::ParameterName(p), ours, theirs,
                sigmas[i], (ours - theirs) / sigmas[i]);
    // Both minimise the same squared pixel residuals (one sigma for every point): the two
    // solutions must coincide well inside one standard error.
    EXPECT_LT(std::abs(ours - theirs), 0.25 * sigmas[i]) << Model::ParameterName(p);
  }
  EXPECT_EQ(opencv.parameters()[Model::kB1], 0.0);
}

}  // namespace
}  // namespace rtcal::targets
