#include "rtcal/orient/resection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/sigma.h"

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

/// A PnP start: OpenCV's rotation and translation vectors (world → camera).
struct Start {
  cv::Mat rvec;
  cv::Mat tvec;
};

/// RMS of the normalised image residuals of `start` over the points `use` selects; infinite when
/// a point lies behind the camera or a value is not finite.
double StartMisfit(const Start& start, const std::vector<cv::Point3d>& object_points,
                   const std::vector<cv::Point2d>& normalised_points,
                   const std::vector<bool>& use) {
  cv::Mat rotation;
  cv::Rodrigues(start.rvec, rotation);
  const cv::Matx33d r(rotation);
  const cv::Vec3d t(start.tvec);
  double square_sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < object_points.size(); ++i) {
    if (!use[i]) continue;
    const cv::Vec3d in_cam = r * cv::Vec3d(object_points[i]) + t;
    if (!(in_cam[2] > 0.0)) return INFINITY;
    const cv::Point2d residual(in_cam[0] / in_cam[2] - normalised_points[i].x,
                               in_cam[1] / in_cam[2] - normalised_points[i].y);
    square_sum += residual.dot(residual);
    ++count;
  }
  const double rms = std::sqrt(square_sum / std::max(count, 1));
  return std::isfinite(rms) ? rms : INFINITY;
}

/// The candidate starts: SQPnP and EPnP on the points `use` selects, and the up to four P3P
/// solutions of each of (at most 40, seeded) three-point subsets. One solver alone is not to be
/// trusted: OpenCV 4.6's SQPnP on four points depends on their order and can return a pose
/// metres off (63 px RMS). Each candidate is judged by its residuals over all the points.
std::vector<Start> CandidateStarts(const std::vector<cv::Point3d>& object_points,
                                   const std::vector<cv::Point2d>& normalised_points,
                                   const std::vector<bool>& use) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < use.size(); ++i) {
    if (!use[i]) continue;
    object.push_back(object_points[i]);
    image.push_back(normalised_points[i]);
  }
  const cv::Matx33d identity = cv::Matx33d::eye();
  std::vector<Start> starts;
  const auto solve = [&](const std::vector<cv::Point3d>& o, const std::vector<cv::Point2d>& p,
                         int method) {
    std::vector<cv::Mat> rvecs;
    std::vector<cv::Mat> tvecs;
    try {
      cv::solvePnPGeneric(o, p, identity, cv::noArray(), rvecs, tvecs, false,
                          static_cast<cv::SolvePnPMethod>(method));
    } catch (const cv::Exception&) {
      return;  // a degenerate subset: the other candidates stand
    }
    for (std::size_t k = 0; k < rvecs.size(); ++k) starts.push_back({rvecs[k], tvecs[k]});
  };
  solve(object, image, cv::SOLVEPNP_SQPNP);
  solve(object, image, cv::SOLVEPNP_EPNP);
  const int n = static_cast<int>(object.size());
  // At most kMaxSubsets three-point subsets: every one for a few points, otherwise distinct ones
  // drawn at random (seeded: a resection is reproducible). Listing every triple first costs
  // n³/6: 1.3e9 of them for an image of 2,000 points.
  constexpr std::size_t kMaxSubsets = 40;
  std::vector<std::array<int, 3>> subsets;
  if (static_cast<double>(n) * (n - 1) * (n - 2) / 6.0 <= kMaxSubsets) {
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        for (int c = b + 1; c < n; ++c) subsets.push_back({a, b, c});
      }
    }
  } else {
    std::mt19937 random(20261217);
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::set<std::array<int, 3>> drawn;
    while (drawn.size() < kMaxSubsets) {
      std::array<int, 3> subset{pick(random), pick(random), pick(random)};
      std::sort(subset.begin(), subset.end());
      if (subset[0] != subset[1] && subset[1] != subset[2]) drawn.insert(subset);
    }
    subsets.assign(drawn.begin(), drawn.end());
  }
  for (const auto& [a, b, c] : subsets) {
    solve({object[a], object[b], object[c]}, {image[a], image[b], image[c]}, cv::SOLVEPNP_AP3P);
  }
  return starts;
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
    RequireSigma(points[i].image.sigma_m, fmt::format("points[{}].image.sigma_m", i));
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
  // never sees rtcal's distortion model; with RANSAC for the inliers when asked, then the
  // candidate with the smallest residuals over them.
  std::vector<bool> inliers(points.size(), true);
  std::vector<Start> candidates;
  try {
    if (options.use_ransac) {
      Start ransac;
      std::vector<int> inlier_indices;
      const bool found =
          cv::solvePnPRansac(object_points, normalised_points, cv::Matx33d::eye(), cv::noArray(),
                             ransac.rvec, ransac.tvec, false, options.ransac_max_iterations,
                             static_cast<float>(options.ransac_threshold_m / camera.c_m()),
                             options.ransac_confidence, inlier_indices, cv::SOLVEPNP_SQPNP);
      if (!found || inlier_indices.size() < kMinPoints) {
        throw GeometryError(fmt::format("resection: PnP found no start from the {} points (RANSAC)",
                                        points.size()));
      }
      inliers.assign(points.size(), false);
      for (const int index : inlier_indices) inliers[static_cast<std::size_t>(index)] = true;
      candidates.push_back(ransac);
    }
    const std::vector<Start> more = CandidateStarts(object_points, normalised_points, inliers);
    candidates.insert(candidates.end(), more.begin(), more.end());
  } catch (const cv::Exception& e) {
    // OpenCV asserts on degenerate configurations; for rtcal's callers that is a geometry fault.
    throw GeometryError(
        fmt::format("resection: PnP failed on the {} points: {}", points.size(), e.what()));
  }
  const Start* best = nullptr;
  double best_misfit = INFINITY;
  for (const Start& candidate : candidates) {
    const double misfit = StartMisfit(candidate, object_points, normalised_points, inliers);
    if (misfit < best_misfit) {
      best_misfit = misfit;
      best = &candidate;
    }
  }
  if (best == nullptr) {
    throw GeometryError(fmt::format("resection: PnP found no start from the {} points{}",
                                    points.size(), options.use_ransac ? " (RANSAC)" : ""));
  }
  const cv::Mat& rvec = best->rvec;
  const cv::Mat& tvec = best->tvec;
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
  // The start checks itself: a pose whose residuals are far beyond the stated sigmas is a wrong
  // solution or a blunder among the points, not an orientation to build a network on. The
  // network initialisation tries the image again once more points are intersected.
  if (options.max_sigma0 > 0.0 && result.summary.sigma0 > options.max_sigma0) {
    throw GeometryError(fmt::format(
        "resection: the best start leaves σ0 = {:.3g} after refinement on the {} points (limit "
        "{:.3g}; 1 when the stated sigmas hold): a wrong point, a blunder or a wrong start",
        result.summary.sigma0, std::count(inliers.begin(), inliers.end(), true),
        options.max_sigma0));
  }
  for (const ResectionPoint& point : points) {
    const auto projected = camera.ImageFromCam(result.cam_from_world * point.point_in_world);
    result.residuals_m.push_back(projected
                                     ? Eigen::Vector2d(point.image.point_in_image_m - *projected)
                                     : Eigen::Vector2d::Constant(std::nan("")));
  }
  return result;
}

}  // namespace rtcal::orient
