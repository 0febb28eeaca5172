// rtcal's projection and inverse against OpenCV's, for every digital camera OpenCV can represent.
#include "rtcal/camera/opencv.h"

#include <algorithm>
#include <iostream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "rtcal/core/error.h"

#include "camera_cases.h"

namespace rtcal::camera {
namespace {

using testing::AllCameraCases;
using testing::CameraCase;
using testing::ModelFromMm;

// The bound; both sides compute the same polynomial in a different order, so they agree
// to some 1e-12 px.
constexpr double kPixelTolerance = 1e-9;

// Digital cameras without shear: the ones OpenCV's model covers.
std::vector<CameraCase> OpenCvCameraCases() {
  std::vector<CameraCase> cases;
  for (CameraCase& camera : AllCameraCases()) {
    if (camera.sensor && camera.model.parameters()[CollinearityModel::kB2] == 0.0) {
      cases.push_back(std::move(camera));
    }
  }
  return cases;
}

class OpenCvAgreement : public ::testing::TestWithParam<CameraCase> {};

TEST_P(OpenCvAgreement, ProjectionEqualsProjectPointsOverTheFormatIncludingCorners) {
  const CameraCase& camera = GetParam();
  const DigitalSensor& sensor = *camera.sensor;
  const OpenCvCamera cv_camera = ToOpenCv(camera.model, sensor);

  // A camera pose (world → camera) and world points that image on a grid spanning the sensor,
  // corners included.
  const cv::Vec3d rvec(0.3, -0.2, 0.1);
  const cv::Vec3d tvec(0.5, -0.3, 4.0);
  cv::Matx33d r_cv;
  cv::Rodrigues(rvec, r_cv);
  Eigen::Matrix3d cam_from_world_rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam_from_world_rotation(i, j) = r_cv(i, j);
  }
  const Eigen::Vector3d cam_from_world_translation(tvec[0], tvec[1], tvec[2]);

  std::vector<cv::Point3d> points_in_world;
  std::vector<Eigen::Vector2d> expected_px;
  for (const Eigen::Vector2d& pixel : camera.MeasurementGrid()) {
    const RayResult ray = camera.model.CamFromImage(sensor.ImageFromPixel(pixel));
    ASSERT_TRUE(ray.ok());
    const Eigen::Vector3d point_in_cam = 6.0 * ray.ray_in_cam;
    const Eigen::Vector3d point_in_world =
        cam_from_world_rotation.transpose() * (point_in_cam - cam_from_world_translation);
    points_in_world.emplace_back(point_in_world.x(), point_in_world.y(), point_in_world.z());
    const Eigen::Vector3d reprojected_in_cam =
        cam_from_world_rotation * point_in_world + cam_from_world_translation;
    expected_px.push_back(sensor.PixelFromImage(*camera.model.ImageFromCam(reprojected_in_cam)));
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points_in_world, rvec, tvec, cv_camera.camera_matrix, cv_camera.dist_coeffs,
                    projected);
  double worst = 0.0;
  for (size_t i = 0; i < projected.size(); ++i) {
    const double error = (Eigen::Vector2d(projected[i].x, projected[i].y) - expected_px[i]).norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, kPixelTolerance) << "point " << i;
  }
  std::cout << "[ measured ] " << camera.name << ": max |rtcal - cv::projectPoints| " << worst
            << " px\n";
}

TEST_P(OpenCvAgreement, ImageToRayEqualsUndistortPoints) {
  const CameraCase& camera = GetParam();
  const DigitalSensor& sensor = *camera.sensor;
  const OpenCvCamera cv_camera = ToOpenCv(camera.model, sensor);
  const std::vector<Eigen::Vector2d> grid = camera.MeasurementGrid();
  std::vector<cv::Point2d> distorted;
  for (const auto& pixel : grid) distorted.emplace_back(pixel.x(), pixel.y());
  // OpenCV's fixed-point iteration needs many more than its default 5 steps to reach rounding
  // level in the corners; P = camera matrix returns ideal (undistorted) pixel coordinates.
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(distorted, undistorted, cv_camera.camera_matrix, cv_camera.dist_coeffs,
                      cv::noArray(), cv_camera.camera_matrix,
                      cv::TermCriteria(cv::TermCriteria::COUNT, 500, 0.0));
  const cv::Matx33d k = cv_camera.camera_matrix;
  double worst = 0.0;
  for (size_t i = 0; i < grid.size(); ++i) {
    const RayResult ray = camera.model.CamFromImage(sensor.ImageFromPixel(grid[i]));
    ASSERT_TRUE(ray.ok());
    const Eigen::Vector2d ideal_px(k(0, 0) * ray.ray_in_cam.x() + k(0, 2),
                                   k(1, 1) * ray.ray_in_cam.y() + k(1, 2));
    const double error = (Eigen::Vector2d(undistorted[i].x, undistorted[i].y) - ideal_px).norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, kPixelTolerance) << "pixel " << grid[i].transpose();
  }
  std::cout << "[ measured ] " << camera.name << ": max |rtcal - cv::undistortPoints| " << worst
            << " px (ideal image)\n";
}

TEST_P(OpenCvAgreement, ConversionRoundTripsExactly) {
  const CameraCase& camera = GetParam();
  const OpenCvCamera cv_camera = ToOpenCv(camera.model, *camera.sensor);
  const CollinearityModel back =
      FromOpenCv(cv_camera.camera_matrix, cv_camera.dist_coeffs, *camera.sensor);
  // Exact up to rounding: a few ulp of each parameter, and for the principal point a few ulp of
  // the pixel coordinate cx = centre + x0 / pitch it passes through.
  using M = CollinearityModel;
  for (int i = 0; i < M::kNumParameters; ++i) {
    const double value = camera.model.parameters()[i];
    double tolerance = 1e-14 * std::abs(value);
    if (i == M::kX0 || i == M::kY0) tolerance = 1e-12 * camera.sensor->pitch_x_m();
    if (i == M::kB1) tolerance = 1e-14;
    EXPECT_LE(std::abs(back.parameters()[i] - value), tolerance) << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Cameras, OpenCvAgreement, ::testing::ValuesIn(OpenCvCameraCases()),
                         testing::CaseName);

TEST(OpenCvInterop, ShearHasNoOpenCvCounterpart) {
  const CollinearityModel sheared = ModelFromMm(24.0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-4);
  const DigitalSensor sensor(6000, 4000, 6e-6, 6e-6);
  try {
    ToOpenCv(sheared, sensor);
    FAIL() << "shear accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("shear b2"));
  }
}

TEST(OpenCvInterop, RejectsWhatRtcalCannotRepresent) {
  const DigitalSensor sensor(6000, 4000, 6e-6, 6e-6);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 4000, 0, 3000, 0, 4000, 2000, 0, 0, 1);
  const cv::Mat skewed = (cv::Mat_<double>(3, 3) << 4000, 2, 3000, 0, 4000, 2000, 0, 0, 1);
  const cv::Mat five = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0.001, -0.002, 0.0);
  const cv::Mat eight = (cv::Mat_<double>(1, 8) << -0.1, 0.01, 0.001, -0.002, 0.0, 0.3, 0, 0);
  const cv::Mat four = (cv::Mat_<double>(4, 1) << -0.1, 0.01, 0.001, -0.002);
  const cv::Mat negative_f = (cv::Mat_<double>(3, 3) << -4000, 0, 3000, 0, 4000, 2000, 0, 0, 1);
  EXPECT_NO_THROW(FromOpenCv(k, five, sensor));
  EXPECT_NO_THROW(FromOpenCv(k, four, sensor));
  EXPECT_NO_THROW(FromOpenCv(k, cv::Mat(), sensor));
  EXPECT_THROW(FromOpenCv(skewed, five, sensor), InvalidArgumentError);
  EXPECT_THROW(FromOpenCv(k, eight, sensor), InvalidArgumentError);
  EXPECT_THROW(FromOpenCv(negative_f, five, sensor), InvalidArgumentError);
  EXPECT_THROW(FromOpenCv(cv::Mat::eye(2, 2, CV_64F), five, sensor), InvalidArgumentError);
  // fx ≠ fy becomes the affinity B1, c comes from fy and the pitch.
  const cv::Mat wide = (cv::Mat_<double>(3, 3) << 4002, 0, 3000, 0, 4000, 2000, 0, 0, 1);
  const CollinearityModel model = FromOpenCv(wide, five, sensor);
  EXPECT_NEAR(model.c_m(), 4000 * 6e-6, 1e-15);
  EXPECT_NEAR(model.parameters()[CollinearityModel::kB1], 2.0 / 4000.0, 1e-15);
}

}  // namespace
}  // namespace rtcal::camera
