#include "rtcal/orient/resection.h"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "rtcal/core/error.h"

#include "orient/least_squares.h"

namespace rtcal::orient {
namespace {

constexpr std::size_t kMinPoints = 4;

void CheckNotCollinear(const std::vector<Eigen::Vector3d>& points, const char* what) {
  if (internal::IsCollinear(points)) {
    throw GeometryError(
        fmt::format("{}: the {} control points are collinear (or coincide); the "
                    "rotation about their line is undetermined",
                    what, points.size()));
  }
}

}  // namespace

ResectionResult Resect(const camera::CollinearityModel& camera,
                       const std::vector<ResectionPoint>& points, const ResectionOptions& options) {
  if (points.size() < kMinPoints) {
    throw GeometryError(fmt::format("resection needs at least {} control points, got {}",
                                    kMinPoints, points.size()));
  }
  std::vector<Eigen::Vector3d> control;
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> normalised_points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    internal::CheckSigma(points[i].image.sigma_m, fmt::format("points[{}].image.sigma_m", i));
    const camera::RayResult ray = camera.CamFromImage(points[i].image.point_in_image_m);
    if (!ray.ok()) {
      throw GeometryError(fmt::format("points[{}] ('{}'): the image point has no ray ({})", i,
                                      points[i].id, camera::UndistortStatusName(ray.status)));
    }
    control.push_back(points[i].point_in_world);
    object_points.emplace_back(points[i].point_in_world.x(), points[i].point_in_world.y(),
                               points[i].point_in_world.z());
    normalised_points.emplace_back(ray.ray_in_cam.x(), ray.ray_in_cam.y());
  }
  CheckNotCollinear(control, "resection");

  // Start: PnP on undistorted normalised coordinates (identity camera matrix), so that OpenCV
  // never sees rtcal's distortion model.
  const cv::Matx33d identity = cv::Matx33d::eye();
  cv::Mat rvec;
  cv::Mat tvec;
  std::vector<bool> inliers(points.size(), true);
  bool found = false;
  try {
    if (options.use_ransac) {
      std::vector<int> inlier_indices;
      found = cv::solvePnPRansac(object_points, normalised_points, identity, cv::noArray(), rvec,
                                 tvec, false, options.ransac_max_iterations,
                                 static_cast<float>(options.ransac_threshold_m / camera.c_m()),
                                 options.ransac_confidence, inlier_indices, cv::SOLVEPNP_SQPNP);
      inliers.assign(points.size(), false);
      for (const int index : inlier_indices) inliers[static_cast<std::size_t>(index)] = true;
      if (found && inlier_indices.size() < kMinPoints) found = false;
    } else {
      found = cv::solvePnP(object_points, normalised_points, identity, cv::noArray(), rvec, tvec,
                           false, cv::SOLVEPNP_SQPNP);
    }
  } catch (const cv::Exception& e) {
    // OpenCV asserts on degenerate configurations; for rtcal's callers that is a geometry fault.
    throw GeometryError(
        fmt::format("resection: PnP failed on the {} points: {}", points.size(), e.what()));
  }
  if (!found) {
    throw GeometryError(fmt::format("resection: PnP found no start from the {} points{}",
                                    points.size(), options.use_ransac ? " (RANSAC)" : ""));
  }
  cv::Mat rotation_cv;
  cv::Rodrigues(rvec, rotation_cv);
  Eigen::Matrix3d rotation_matrix;
  cv::cv2eigen(rotation_cv, rotation_matrix);
  Eigen::Vector3d translation;
  cv::cv2eigen(tvec, translation);

  Eigen::Quaterniond cam_from_world(rotation_matrix);
  Eigen::Vector3d centre_in_world = -(rotation_matrix.transpose() * translation);
  std::vector<Eigen::Vector3d> held_points = control;

  ceres::Problem problem;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!inliers[i]) continue;
    problem.AddResidualBlock(internal::CollinearityError::Create(camera, points[i].image), nullptr,
                             cam_from_world.coeffs().data(), centre_in_world.data(),
                             held_points[i].data());
    problem.SetParameterBlockConstant(held_points[i].data());
  }
  problem.SetManifold(cam_from_world.coeffs().data(), new ceres::EigenQuaternionManifold);

  ResectionResult result;
  result.summary = internal::Solve(options.least_squares, &problem);
  cam_from_world.normalize();
  result.covariance = internal::RotationAndBlockCovariance(&problem, cam_from_world.coeffs().data(),
                                                           centre_in_world.data(), "resection");
  result.rotation_sigma_rad = result.covariance.diagonal().head<3>().cwiseSqrt();
  result.centre_sigma_m = result.covariance.diagonal().tail<3>().cwiseSqrt();
  result.cam_from_world = Rigid3d::FromRotationAndCentre(cam_from_world, centre_in_world);
  result.centre_in_world = centre_in_world;
  result.inliers = inliers;
  for (const ResectionPoint& point : points) {
    const auto projected = camera.ImageFromCam(result.cam_from_world * point.point_in_world);
    result.residuals_m.push_back(projected
                                     ? Eigen::Vector2d(point.image.point_in_image_m - *projected)
                                     : Eigen::Vector2d::Constant(std::nan("")));
  }
  return result;
}

}  // namespace rtcal::orient
