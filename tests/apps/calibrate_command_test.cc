// rtcal_ba calibrate end to end on OpenCV's stereo photographs (../shared/data/opencv-stereo):
// the files it writes, read back by rtcal's readers and by cv::FileStorage, and the refusals.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <unistd.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/io/rig_file.h"

#include "run_command.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kData = fs::path(RTCAL_SHARED_DATA_DIR) / "opencv-stereo";
const fs::path kBoard = fs::path(RTCAL_SOURCE_DIR) / "calib/targets/opencv-stereo-board.yaml";

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CalibrateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rtcal-calibrate-cli-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& args) {
    return testing::RunCommand(RTCAL_BA, "calibrate " + args, dir_, &out_, &err_);
  }

  std::string Cameras() const {
    return "--camera 'left=" + (kData / "left*.jpg").string() +
           "' --camera 'right=" + (kData / "right*.jpg").string() + "'";
  }

  fs::path dir_;
  std::string out_, err_;
};

TEST_F(CalibrateCommand, WritesCamerasOpenCvFilesRigAndReport) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("--board '" + kBoard.string() + "' " + Cameras() + " --output '" + out.string() +
                "' --quiet"),
            0)
      << out_ << err_;
  EXPECT_THAT(out_, HasSubstr("camera left: 13 of 13 photographs"));
  EXPECT_THAT(out_, HasSubstr("rig right from left: baseline"));
  for (const char* name : {"left.yaml", "left-opencv.yaml", "right.yaml", "right-opencv.yaml",
                           "rig.yaml", "report.md", "report.html", "residuals.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  }
  EXPECT_THAT(ReadText(out / "report.md"), HasSubstr("## Camera right"));
  EXPECT_THAT(ReadText(out / "residuals.svg"), HasSubstr("<svg"));

  for (const char* id : {"left", "right"}) {
    const camera::CameraCalibration c =
        camera::LoadCameraCalibration((out / (std::string(id) + ".yaml")).string());
    ASSERT_TRUE(c.sensor);
    EXPECT_EQ(c.sensor->width_px(), 640);
    EXPECT_EQ(c.interior_status, camera::ValueStatus::kCalibrated);
    // OpenCV's own reader gives the same intrinsics as the rtcal camera converts to.
    cv::FileStorage fs((out / (std::string(id) + "-opencv.yaml")).string(), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    cv::Mat k, dist;
    fs["camera_matrix"] >> k;
    fs["distortion_coefficients"] >> dist;
    EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
    EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
    ASSERT_EQ(k.rows, 3);
    ASSERT_EQ(dist.total(), 5u);
    const camera::OpenCvIntrinsics expected = camera::OpenCvIntrinsicsFrom(c.model, *c.sensor);
    // 17 significant digits written; the rtcal file's shortest decimals read back exactly.
    const double tolerance = 1e-12;
    EXPECT_NEAR(k.at<double>(0, 0), expected.fx_px, tolerance * expected.fx_px) << id;
    EXPECT_NEAR(k.at<double>(1, 1), expected.fy_px, tolerance * expected.fy_px) << id;
    EXPECT_NEAR(k.at<double>(0, 2), expected.cx_px, tolerance * expected.cx_px) << id;
    EXPECT_NEAR(k.at<double>(1, 2), expected.cy_px, tolerance * expected.cy_px) << id;
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(dist.at<double>(i), expected.dist_coeffs[i],
                  tolerance * std::abs(expected.dist_coeffs[i]) + 1e-300)
          << id << " coefficient " << i;
    }
  }
  const io::Rig rig = io::ReadRigFile(out / "rig.yaml");
  EXPECT_EQ(rig.reference, "left");
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_TRUE(rig.in_squares);
  EXPECT_EQ(camera::LoadCameraCalibration(rig.CalibrationPath(1).string()).name, "right");
  EXPECT_GT(rig.cameras[1].covariance(3, 3), 0.0);
  EXPECT_LT(rig.cameras[1].cam_from_ref.translation.x(), 0.0);  // the right camera is at +x
}

TEST_F(CalibrateCommand, WarnsAboutBadPhotographsAndGoesOn) {
  std::ofstream(dir_ / "broken.jpg") << "not a JPEG";
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("--board '" + kBoard.string() +
                "' --camera 'left=" + (kData / "left0*.jpg").string() + "' --camera 'left=" +
                (dir_ / "broken.jpg").string() + "' --no-rig --output '" + out.string() + "'"),
            0)
      << out_ << err_;
  EXPECT_THAT(out_,
              HasSubstr("warning: camera left: " + (dir_ / "broken.jpg").string() + " left out"));
  EXPECT_TRUE(fs::is_regular_file(out / "left.yaml"));
}

TEST_F(CalibrateCommand, WritesNoOpenCvFileForAShearedCamera) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      Run("--board '" + kBoard.string() + "' --camera 'left=" + (kData / "left*.jpg").string() +
          "' --model brown+affinity --output '" + out.string() + "' --quiet"),
      0)
      << out_ << err_;
  EXPECT_TRUE(fs::is_regular_file(out / "left.yaml"));
  EXPECT_FALSE(fs::exists(out / "left-opencv.yaml"));
  EXPECT_THAT(ReadText(out / "report.md"), HasSubstr("no OpenCV file is written"));
  EXPECT_THAT(ReadText(out / "report.md"), HasSubstr("| B2 |"));
  const camera::CameraCalibration c = camera::LoadCameraCalibration((out / "left.yaml").string());
  EXPECT_NE(c.model.parameters()[camera::CollinearityModel::kB2], 0.0);
}

TEST_F(CalibrateCommand, RefusesAMissingBoardAndAnUnknownModel) {
  EXPECT_EQ(Run("--board '" + (dir_ / "none.yaml").string() + "' " + Cameras() + " --output '" +
                (dir_ / "out").string() + "'"),
            3);
  EXPECT_THAT(err_, HasSubstr("none.yaml"));
  EXPECT_EQ(Run("--board '" + kBoard.string() + "' " + Cameras() + " --model fisheye --output '" +
                (dir_ / "out").string() + "'"),
            3);
  EXPECT_THAT(err_, HasSubstr("--model"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace rtcal
