#include "rtcal/orient/relative_orientation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Dense>
#include <ceres/sphere_manifold.h>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/sigma.h"
#include "rtcal/orient/intersection.h"

#include "orient/least_squares.h"

namespace rtcal::orient {
namespace {

// Five parameters need five pairs; one more gives the redundancy that makes σ0 and the standard
// errors meaningful.
constexpr std::size_t kMinPairs = 6;

void CheckAgreeing(std::size_t agreeing, std::size_t pairs) {
  if (agreeing < kMinPairs) {
    throw GeometryError(fmt::format(
        "relative orientation: only {} of {} pairs agree with one orientation (need {})", agreeing,
        pairs, kMinPairs));
  }
}

// y-parallax: the distance of each right ray from the epipolar line x2ᵀ·E·x1 = 0 of its left
// ray, E = [t]×·R, scaled to the right image by its principal distance.
std::vector<double> YParallax(const Rigid3d& right_from_left,
                              const std::vector<Eigen::Vector3d>& left_rays,
                              const std::vector<Eigen::Vector3d>& right_rays, double right_c_m) {
  const Eigen::Matrix3d essential =
      Skew(right_from_left.translation) * right_from_left.rotation.toRotationMatrix();
  std::vector<double> parallax;
  for (std::size_t i = 0; i < left_rays.size(); ++i) {
    const Eigen::Vector3d line = essential * left_rays[i];
    parallax.push_back(right_rays[i].dot(line) / line.head<2>().norm() * right_c_m);
  }
  return parallax;
}

}  // namespace

RelativeOrientationResult OrientRelatively(const camera::CollinearityModel& left_camera,
                                           const camera::CollinearityModel& right_camera,
                                           const std::vector<PointPair>& pairs,
                                           const RelativeOrientationOptions& options) {
  if (pairs.size() < kMinPairs) {
    throw GeometryError(fmt::format("relative orientation needs at least {} point pairs, got {}",
                                    kMinPairs, pairs.size()));
  }
  std::vector<Eigen::Vector3d> left_rays;
  std::vector<Eigen::Vector3d> right_rays;
  std::vector<cv::Point2d> left_points;
  std::vector<cv::Point2d> right_points;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    RequireSigma(pairs[i].left.sigma_m, fmt::format("pairs[{}].left.sigma_m", i));
    RequireSigma(pairs[i].right.sigma_m, fmt::format("pairs[{}].right.sigma_m", i));
    const camera::RayResult left = left_camera.CamFromImage(pairs[i].left.point_in_image_m);
    const camera::RayResult right = right_camera.CamFromImage(pairs[i].right.point_in_image_m);
    if (!left.ok() || !right.ok()) {
      throw GeometryError(fmt::format("pairs[{}] ('{}'): an image point has no ray ({}, {})", i,
                                      pairs[i].id, camera::UndistortStatusName(left.status),
                                      camera::UndistortStatusName(right.status)));
    }
    left_rays.push_back(left.ray_in_cam);
    right_rays.push_back(right.ray_in_cam);
    left_points.emplace_back(left.ray_in_cam.x(), left.ray_in_cam.y());
    right_points.emplace_back(right.ray_in_cam.x(), right.ray_in_cam.y());
  }

  // Start: five-point RANSAC on normalised coordinates (identity camera matrix, so OpenCV never
  // sees rtcal's distortion model), then the cheirality test of recoverPose.
  cv::Mat inlier_mask;
  cv::Mat rotation_cv;
  cv::Mat translation_cv;
  int good = 0;
  try {
    const cv::Mat essential = cv::findEssentialMat(
        left_points, right_points, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC,
        options.ransac_confidence, options.ransac_threshold_m / left_camera.c_m(), inlier_mask);
    if (essential.rows != 3 || essential.cols != 3) {
      throw GeometryError(fmt::format(
          "relative orientation: the five-point algorithm found no essential matrix for the {} "
          "pairs (no base, or the points lie on a critical surface)",
          pairs.size()));
    }
    good = cv::recoverPose(essential, left_points, right_points, cv::Mat::eye(3, 3, CV_64F),
                           rotation_cv, translation_cv, inlier_mask);
  } catch (const cv::Exception& e) {
    // OpenCV asserts on degenerate input; for rtcal's callers that is a geometry fault.
    throw GeometryError(
        fmt::format("relative orientation: the five-point start failed: {}", e.what()));
  }
  CheckAgreeing(static_cast<std::size_t>(std::max(good, 0)), pairs.size());
  Eigen::Matrix3d rotation_matrix;
  cv::cv2eigen(rotation_cv, rotation_matrix);
  Eigen::Vector3d translation;
  cv::cv2eigen(translation_cv, translation);

  Eigen::Quaterniond right_from_left(rotation_matrix);
  Eigen::Vector3d right_centre = -(rotation_matrix.transpose() * translation).normalized();
  Eigen::Quaterniond left_rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d left_centre = Eigen::Vector3d::Zero();

  RelativeOrientationResult result;
  std::vector<bool> candidates(pairs.size(), false);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    candidates[i] = inlier_mask.at<unsigned char>(static_cast<int>(i)) != 0;
  }
  std::vector<Eigen::Vector3d> points(pairs.size(), Eigen::Vector3d::Zero());
  std::unique_ptr<ceres::Problem> problem;
  IntersectionOptions start_options;
  start_options.min_intersection_angle_rad = 0.0;
  start_options.least_squares.max_iterations = 5;
  // Two passes: RANSAC judges the pairs against a minimal-sample orientation, which drops good
  // pairs near the threshold; the second pass re-admits every pair that the refined orientation
  // puts within the threshold of its epipolar line.
  for (int pass = 0; pass < 2; ++pass) {
    result.inliers.assign(pairs.size(), false);
    problem = std::make_unique<ceres::Problem>();
    const Rigid3d start_right = Rigid3d::FromRotationAndCentre(right_from_left, right_centre);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (!candidates[i]) continue;
      try {
        points[i] = IntersectPoint({{left_camera, Rigid3d{}, pairs[i].left, "left image"},
                                    {right_camera, start_right, pairs[i].right, "right image"}},
                                   start_options)
                        .point_in_world;
      } catch (const GeometryError&) {
        continue;  // behind a camera: an outlier
      }
      result.inliers[i] = true;
      problem->AddResidualBlock(internal::CollinearityError::Create(left_camera, pairs[i].left),
                                nullptr, left_rotation.coeffs().data(), left_centre.data(),
                                points[i].data());
      problem->AddResidualBlock(internal::CollinearityError::Create(right_camera, pairs[i].right),
                                nullptr, right_from_left.coeffs().data(), right_centre.data(),
                                points[i].data());
    }
    CheckAgreeing(
        static_cast<std::size_t>(std::count(result.inliers.begin(), result.inliers.end(), true)),
        pairs.size());
    problem->SetParameterBlockConstant(left_rotation.coeffs().data());
    problem->SetParameterBlockConstant(left_centre.data());
    problem->SetManifold(right_from_left.coeffs().data(), new ceres::EigenQuaternionManifold);
    // The base is fixed in length (the model's unit), free in direction: two parameters.
    problem->SetManifold(right_centre.data(), new ceres::SphereManifold<3>);
    result.summary = internal::Solve(options.least_squares, problem.get());
    right_from_left.normalize();
    right_centre.normalize();
    if (pass == 1) break;
    const std::vector<double> parallax =
        YParallax(Rigid3d::FromRotationAndCentre(right_from_left, right_centre), left_rays,
                  right_rays, right_camera.c_m());
    std::vector<bool> readmitted(pairs.size(), false);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      readmitted[i] = std::abs(parallax[i]) <= options.ransac_threshold_m;
    }
    if (readmitted == result.inliers) break;
    candidates = readmitted;
  }
  // Ceres' sphere tangent is already in radians of the base direction.
  result.covariance = internal::RotationAndBlockCovariance(
      problem.get(), right_from_left.coeffs().data(), right_centre.data(), "relative orientation");
  result.rotation_sigma_rad = result.covariance.diagonal().head<3>().cwiseSqrt();
  result.base_direction_sigma_rad = result.covariance.diagonal().tail<2>().cwiseSqrt();
  result.right_from_left = Rigid3d::FromRotationAndCentre(right_from_left, right_centre);
  result.right_centre_in_model = right_centre;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (result.inliers[i]) result.model_points.push_back({pairs[i].id, points[i]});
  }
  result.y_parallax_m =
      YParallax(result.right_from_left, left_rays, right_rays, right_camera.c_m());
  return result;
}

}  // namespace rtcal::orient
