// Calibration from rendered ChArUco views: the flat board (targets::DrawCharucoBoard) warped into
// views of a known distortion-free camera; rtcal's calibration must recover it within 3 σ. And the
// bad inputs: an unreadable file, a blank image, too few views.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "rtcal/calibrate/board_calibration.h"
#include "rtcal/core/error.h"
#include "rtcal/targets/calibration_board.h"

namespace rtcal::calibrate {
namespace {

namespace fs = std::filesystem;
using Model = camera::CollinearityModel;

constexpr int kWidth = 1280, kHeight = 960;
constexpr double kF = 800.0, kCx = 642.5, kCy = 477.0;  // the truth, pixels
constexpr double kPitch = 5e-6;
constexpr int kViews = 12;

targets::CalibrationBoard Board() {
  return targets::ParseCalibrationBoard(
      "rtcal_board: 1\nname: charuco-test\ntype: charuco\n"
      "inner_corners: {columns: 8, rows: 6}\nsquare: {value: 30, unit: mm}\n"
      "marker: {value: 22, unit: mm}\ndictionary: DICT_4X4_50\n",
      "charuco-test");
}

// A view from `centre_in_board` looking at `target` (board frame), rolled by `roll`.
Rigid3d LookAt(const Eigen::Vector3d& target, const Eigen::Vector3d& centre_in_board, double roll) {
  const Eigen::Vector3d z = (target - centre_in_board).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z;
  x.normalize();
  x = Eigen::AngleAxisd(roll, z) * x;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(r), centre_in_board);
}

targets::GreyImage Render(const targets::FlatBoardImage& flat,
                          const targets::CalibrationBoard& board, const Rigid3d& cam_from_board,
                          std::mt19937_64& random) {
  const Eigen::Matrix3d r = cam_from_board.rotation.toRotationMatrix();
  Eigen::Matrix3d k;
  k << kF, 0, kCx, 0, kF, kCy, 0, 0, 1;
  Eigen::Matrix3d rt;
  rt << r.col(0), r.col(1), cam_from_board.translation;
  const double m = board.square_m / flat.pixels_per_square;  // metres per flat pixel
  Eigen::Matrix3d a;
  a << m, 0, -flat.origin_px.x() * m, 0, m, -flat.origin_px.y() * m, 0, 0, 1;
  const Eigen::Matrix3d h = k * rt * a;
  cv::Mat hm(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) hm.at<double>(i, j) = h(i, j);
  }
  cv::Mat src(flat.image.height_px, flat.image.width_px, CV_32F,
              const_cast<float*>(flat.image.values.data()));
  cv::Mat view;
  cv::warpPerspective(src, view, hm, cv::Size(kWidth, kHeight), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0.6));
  cv::GaussianBlur(view, view, cv::Size(0, 0), 0.7);
  targets::GreyImage image(kWidth, kHeight);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) image.at(u, v) = view.at<float>(v, u) + noise(random);
  }
  return image;
}

TEST(CharucoCalibration, RecoversTheRenderedCameraWithinThreeSigma) {
  const targets::CalibrationBoard board = Board();
  const targets::FlatBoardImage flat = targets::DrawCharucoBoard(board, 60);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  CameraViews camera{"cam", kWidth, kHeight, {}};
  const Eigen::Vector3d middle(0.5 * (board.columns - 1) * board.square_m,
                               0.5 * (board.rows - 1) * board.square_m, 0);
  // Close views (the board fills half the format or more), aimed off its middle so that its
  // corners reach into every part of the format, where the distortion terms are told apart.
  for (int v = 0; v < kViews; ++v) {
    const Eigen::Vector3d direction(0.5 * uniform(random), 0.5 * uniform(random), -1.0);
    const Eigen::Vector3d aim =
        middle + Eigen::Vector3d(0.06 * uniform(random), 0.05 * uniform(random), 0.0);
    const Rigid3d pose = LookAt(aim, aim + (0.33 + 0.05 * uniform(random)) * direction.normalized(),
                                0.4 * uniform(random));
    BoardView view;
    view.image_id = "view" + std::to_string(v);
    view.detection = targets::DetectBoard(Render(flat, board, pose, random), board);
    camera.views.push_back(view);
  }
  int found = 0;
  for (const BoardView& v : camera.views) found += v.detection.found() ? 1 : 0;
  ASSERT_GE(found, kViews - 2);
  CalibrationOptions options;
  options.pixel_pitch_m = kPitch;
  const BoardCalibration result = CalibrateCameras(board, {camera}, options);
  const CameraResult& c = result.cameras.at(0);
  const adjust::AdjustedCamera& adjusted = c.adjustment.cameras[0];
  const Eigen::VectorXd sigma = c.StandardErrors();
  Model::ParameterVector truth{};
  truth[Model::kC] = kF * kPitch;
  truth[Model::kX0] = (kCx - 0.5 * (kWidth - 1)) * kPitch;
  truth[Model::kY0] = (kCy - 0.5 * (kHeight - 1)) * kPitch;
  std::printf(
      "ChArUco: %d of %d views found, sigma0 %.3f, a-priori %.4f px, RMS %.4f px\n"
      "| parameter | truth | estimate | sigma | (estimate - truth)/sigma |\n"
      "|---|---|---|---|---|\n",
      found, kViews, c.adjustment.statistics.sigma0, c.sigma_px, c.rms_px);
  for (std::size_t i = 0; i < adjusted.free_parameters.size(); ++i) {
    const Model::Parameter p = adjusted.free_parameters[i];
    const double estimate = adjusted.model.parameters()[p];
    const double s = sigma[static_cast<int>(i)];
    std::printf("| %s | %.6g | %.6g | %.3g | %+.2f |\n", Model::ParameterName(p), truth[p],
                estimate, s, (estimate - truth[p]) / s);
    EXPECT_TRUE(std::isfinite(s) && s > 0) << Model::ParameterName(p);
    EXPECT_LT(std::abs(estimate - truth[p]), 3 * s) << Model::ParameterName(p);
  }
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rtcal-calibrate-bad-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(BadInput, UnreadableAndBlankImagesAreWarningsAndEmptyViews) {
  const targets::CalibrationBoard board = Board();
  std::ofstream(dir_ / "broken.png") << "not a PNG";
  targets::WriteGreyImage(dir_ / "blank.png", targets::GreyImage(320, 240, 0.5f));
  std::vector<std::string> warnings;
  const auto views = DetectBoardViews(
      board, {{"cam", {dir_ / "missing.png", dir_ / "broken.png", dir_ / "blank.png"}}}, {},
      &warnings);
  ASSERT_EQ(views.size(), 1u);
  ASSERT_EQ(views[0].views.size(), 3u);
  for (const BoardView& v : views[0].views) EXPECT_FALSE(v.detection.found()) << v.path;
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("missing.png left out"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("broken.png left out"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[2].find("not found in"), std::string::npos) << warnings[2];
  // And nothing to calibrate from: a located GeometryError, not a crash.
  try {
    CalibrateCameras(board, views);
    FAIL() << "no error";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 3 photographs"), std::string::npos)
        << e.what();
  }
}

TEST_F(BadInput, DetectBoardRefusesAnEmptyImage) {
  EXPECT_THROW(targets::DetectBoard(targets::GreyImage(), Board()), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::calibrate
