// The key test of board calibration: OpenCV's stereo chessboard photographs
// (../shared/data/opencv-stereo), each camera and the pair calibrated by rtcal, and by
// cv::calibrateCamera / cv::stereoCalibrate on the very observations rtcal used.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "rtcal/calibrate/board_calibration.h"
#include "rtcal/camera/opencv_intrinsics.h"

namespace rtcal::calibrate {
namespace {

namespace fs = std::filesystem;
using Model = camera::CollinearityModel;

const fs::path kData = fs::path(RTCAL_SHARED_DATA_DIR) / "opencv-stereo";

std::vector<fs::path> Images(const std::string& prefix) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(kData)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".jpg") {
      out.push_back(entry.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

const BoardCalibration& Calibrated() {
  static const BoardCalibration calibration = [] {
    const auto board = targets::ReadCalibrationBoard(fs::path(RTCAL_SOURCE_DIR) /
                                                     "calib/targets/opencv-stereo-board.yaml");
    const auto views =
        DetectBoardViews(board, {{"left", Images("left")}, {"right", Images("right")}});
    return CalibrateCameras(board, views);
  }();
  return calibration;
}

// The observations a camera's adjustment used, per image, in pixels, with their board points.
struct Observations {
  std::vector<std::vector<cv::Point3d>> object;
  std::vector<std::vector<cv::Point2d>> image;
  std::vector<std::vector<std::string>> ids;  // point ids
  std::vector<std::string> image_ids;
};

Observations UsedObservations(const CameraResult& camera) {
  Observations out;
  std::map<std::string, std::size_t> slot;
  std::map<std::string, Eigen::Vector3d> point;
  for (const auto& p : camera.network.points) point[p.id] = p.point_in_world;
  for (const auto& image : camera.network.images) {
    slot[image.id] = out.image_ids.size();
    out.image_ids.push_back(image.id);
  }
  out.object.resize(slot.size());
  out.image.resize(slot.size());
  out.ids.resize(slot.size());
  const camera::DigitalSensor& sensor = *camera.calibration.sensor;
  for (const adjust::Residual& r : camera.adjustment.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint || r.component != 0) continue;
    const adjust::ImagePointObservation& o = camera.network.image_points[r.index];
    const std::size_t k = slot.at(o.image_id);
    const Eigen::Vector3d x = point.at(o.point_id);
    const Eigen::Vector2d px = sensor.PixelFromImage(o.point_in_image_m);
    out.object[k].emplace_back(x.x(), x.y(), x.z());
    out.image[k].emplace_back(px.x(), px.y());
    out.ids[k].push_back(o.point_id);
  }
  return out;
}

// √(Σ|v|² / points), the one residual definition for both (OpenCV's calibrateCamera RMS).
double RtcalRms(const CameraResult& camera, const Observations& obs) {
  const Model& model = camera.adjustment.cameras[0].model;
  const camera::DigitalSensor& sensor = *camera.calibration.sensor;
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < obs.object.size(); ++k) {
    const Rigid3d& pose = camera.adjustment.images[k].cam_from_world;
    for (std::size_t i = 0; i < obs.object[k].size(); ++i) {
      const Eigen::Vector3d x(obs.object[k][i].x, obs.object[k][i].y, obs.object[k][i].z);
      const auto xy = model.ImageFromCam(pose * x);
      const Eigen::Vector2d px = sensor.PixelFromImage(*xy);
      sum += (px - Eigen::Vector2d(obs.image[k][i].x, obs.image[k][i].y)).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

struct OpenCvCamera {
  cv::Mat k, dist;
  double rms = 0;
  Model model;
};

OpenCvCamera CalibrateWithOpenCv(const CameraResult& camera, const Observations& obs) {
  OpenCvCamera out;
  out.k = cv::Mat::eye(3, 3, CV_64F);  // FIX_ASPECT_RATIO keeps its fx/fy = 1 (rtcal's Brown)
  out.dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (std::size_t k = 0; k < obs.object.size(); ++k) {
    object.emplace_back(obs.object[k].begin(), obs.object[k].end());
    image.emplace_back(obs.image[k].begin(), obs.image[k].end());
  }
  const camera::DigitalSensor& sensor = *camera.calibration.sensor;
  cv::calibrateCamera(
      object, image, cv::Size(sensor.width_px(), sensor.height_px()), out.k, out.dist, rvecs, tvecs,
      cv::CALIB_FIX_ASPECT_RATIO,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 500, 1e-15));
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < object.size(); ++k) {
    std::vector<cv::Point2d> projected;
    cv::projectPoints(obs.object[k], rvecs[k], tvecs[k], out.k, out.dist, projected);
    for (std::size_t i = 0; i < projected.size(); ++i) {
      sum += std::pow(projected[i].x - obs.image[k][i].x, 2) +
             std::pow(projected[i].y - obs.image[k][i].y, 2);
      ++n;
    }
  }
  out.rms = std::sqrt(sum / n);
  camera::OpenCvIntrinsics intrinsics;
  intrinsics.fx_px = out.k.at<double>(0, 0);
  intrinsics.fy_px = out.k.at<double>(1, 1);
  intrinsics.cx_px = out.k.at<double>(0, 2);
  intrinsics.cy_px = out.k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) intrinsics.dist_coeffs[i] = out.dist.at<double>(i);
  out.model = camera::ModelFromOpenCvIntrinsics(intrinsics, sensor);
  return out;
}

TEST(OpenCvStereo, EachCameraMatchesCalibrateCameraWithinThreeSigmaAndFitsAsWell) {
  const BoardCalibration& c = Calibrated();
  ASSERT_EQ(c.cameras.size(), 2u);
  for (const CameraResult& camera : c.cameras) {
    const Observations obs = UsedObservations(camera);
    const OpenCvCamera cv = CalibrateWithOpenCv(camera, obs);
    const double ours = RtcalRms(camera, obs);
    const adjust::AdjustedCamera& adjusted = camera.adjustment.cameras[0];
    const Eigen::VectorXd sigma = camera.StandardErrors();
    std::printf(
        "camera %s: %zu images, %zu points used, %zu snooped; sigma0 %.3f (a-priori %.4f px)\n"
        "RMS sqrt(sum|v|^2/points): rtcal %.6f px, cv::calibrateCamera %.6f px\n"
        "| parameter | rtcal | sigma | OpenCV | (rtcal - OpenCV)/sigma |\n|---|---|---|---|---|\n",
        camera.id.c_str(), obs.image_ids.size(),
        camera.network.image_points.size() - camera.adjustment.removed.size(),
        camera.adjustment.removed.size(), camera.adjustment.statistics.sigma0, camera.sigma_px,
        ours, cv.rms);
    // Same observations, same model, same residuals: rtcal's minimum is at least as low (the
    // allowance is the solvers' convergence, far below the 0.1 px scale of the residuals).
    EXPECT_LE(ours, cv.rms + 1e-6) << camera.id;
    for (std::size_t i = 0; i < adjusted.free_parameters.size(); ++i) {
      const Model::Parameter p = adjusted.free_parameters[i];
      const double a = adjusted.model.parameters()[p];
      const double b = cv.model.parameters()[p];
      const double s = sigma[static_cast<int>(i)];
      std::printf("| %s | %.8g | %.3g | %.8g | %+.3f |\n", Model::ParameterName(p), a, s, b,
                  (a - b) / s);
      EXPECT_TRUE(std::isfinite(s) && s > 0) << camera.id << " " << Model::ParameterName(p);
      EXPECT_LT(std::abs(a - b), 3 * s) << camera.id << " " << Model::ParameterName(p);
    }
    const camera::OpenCvIntrinsics ours_cv =
        camera::OpenCvIntrinsicsFrom(adjusted.model, *camera.calibration.sensor);
    std::printf(
        "OpenCV terms: fx %.3f / %.3f, cx %.3f / %.3f, cy %.3f / %.3f, k1 %.5f / %.5f, "
        "k2 %.5f / %.5f, p1 %.6f / %.6f, p2 %.6f / %.6f, k3 %.5f / %.5f (rtcal / OpenCV)\n",
        ours_cv.fx_px, cv.k.at<double>(0, 0), ours_cv.cx_px, cv.k.at<double>(0, 2), ours_cv.cy_px,
        cv.k.at<double>(1, 2), ours_cv.dist_coeffs[0], cv.dist.at<double>(0),
        ours_cv.dist_coeffs[1], cv.dist.at<double>(1), ours_cv.dist_coeffs[2],
        cv.dist.at<double>(2), ours_cv.dist_coeffs[3], cv.dist.at<double>(3),
        ours_cv.dist_coeffs[4], cv.dist.at<double>(4));
  }
}

TEST(OpenCvStereo, RigMatchesStereoCalibrateWithinThreeSigma) {
  const BoardCalibration& c = Calibrated();
  ASSERT_TRUE(c.rig);
  ASSERT_EQ(c.rig->cameras.size(), 1u);
  const RigCameraResult& right = c.rig->cameras[0];
  // OpenCV on the exposures both cameras used, the corners both kept.
  const Observations left_obs = UsedObservations(c.cameras[0]);
  const Observations right_obs = UsedObservations(c.cameras[1]);
  const OpenCvCamera left_cv = CalibrateWithOpenCv(c.cameras[0], left_obs);
  const OpenCvCamera right_cv = CalibrateWithOpenCv(c.cameras[1], right_obs);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_left, image_right;
  for (std::size_t a = 0; a < left_obs.image_ids.size(); ++a) {
    const std::string exposure = left_obs.image_ids[a].substr(4);  // "left07" → "07"
    for (std::size_t b = 0; b < right_obs.image_ids.size(); ++b) {
      if (right_obs.image_ids[b].substr(5) != exposure) continue;
      object.emplace_back();
      image_left.emplace_back();
      image_right.emplace_back();
      for (std::size_t i = 0; i < left_obs.ids[a].size(); ++i) {
        const auto j =
            std::find(right_obs.ids[b].begin(), right_obs.ids[b].end(), left_obs.ids[a][i]);
        if (j == right_obs.ids[b].end()) continue;
        object.back().emplace_back(left_obs.object[a][i]);
        image_left.back().emplace_back(left_obs.image[a][i]);
        image_right.back().emplace_back(right_obs.image[b][j - right_obs.ids[b].begin()]);
      }
    }
  }
  ASSERT_GE(object.size(), 3u);
  cv::Mat k1 = left_cv.k.clone(), d1 = left_cv.dist.clone();
  cv::Mat k2 = right_cv.k.clone(), d2 = right_cv.dist.clone();
  cv::Mat r, t, e, f;
  const auto& sensor = *c.cameras[0].calibration.sensor;
  // The joint adjustment, as rtcal's rig: intrinsics free (from the single calibrations).
  const double rms = cv::stereoCalibrate(
      object, image_left, image_right, k1, d1, k2, d2,
      cv::Size(sensor.width_px(), sensor.height_px()), r, t, e, f,
      cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_ASPECT_RATIO,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 500, 1e-15));
  Eigen::Matrix3d r_cv;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r_cv(i, j) = r.at<double>(i, j);
  }
  const Eigen::Vector3d t_cv(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  // δ with R_rtcal = exp([δ]×)·R_cv: the difference in the covariance's own rotation terms.
  const Eigen::AngleAxisd diff(right.cam_from_ref.rotation.toRotationMatrix() * r_cv.transpose());
  const Eigen::Vector3d delta = diff.axis() * diff.angle();
  const Eigen::VectorXd sigma = right.covariance.diagonal().cwiseSqrt();
  const Eigen::Vector3d t_rtcal = right.cam_from_ref.translation;
  std::printf(
      "rig: %d exposures, sigma0 %.3f, RMS %.4f px; cv::stereoCalibrate on %zu exposures, RMS "
      "%.4f px\nbaseline rtcal %.5f +- %.5f squares, OpenCV %.5f squares\n"
      "| component | rtcal | sigma | OpenCV | (rtcal - OpenCV)/sigma |\n|---|---|---|---|---|\n",
      c.rig->exposures, c.rig->sigma0, c.rig->rms_px, object.size(), rms,
      right.cam_from_ref.OriginOfBInA().norm(),
      std::sqrt((t_rtcal.normalized().transpose() * right.covariance.bottomRightCorner<3, 3>() *
                 t_rtcal.normalized())(0)),
      t_cv.norm());
  const char* names[] = {"rotation x (rad)", "rotation y (rad)", "rotation z (rad)",
                         "t x (squares)",    "t y (squares)",    "t z (squares)"};
  for (int i = 0; i < 6; ++i) {
    const double a = i < 3 ? delta[i] : t_rtcal[i - 3];
    const double b = i < 3 ? 0.0 : t_cv[i - 3];
    std::printf("| %s | %.6f | %.3g | %.6f | %+.3f |\n", names[i], a, sigma[i], b,
                (a - b) / sigma[i]);
    EXPECT_TRUE(std::isfinite(sigma[i]) && sigma[i] > 0) << names[i];
    EXPECT_LT(std::abs(a - b), 3 * sigma[i]) << names[i];
  }
  // The baseline length, the figure a rig is quoted by.
  const double sigma_baseline =
      std::sqrt((t_rtcal.normalized().transpose() * right.covariance.bottomRightCorner<3, 3>() *
                 t_rtcal.normalized())(0));
  EXPECT_LT(std::abs(t_rtcal.norm() - t_cv.norm()), 3 * sigma_baseline);
}

}  // namespace
}  // namespace rtcal::calibrate
