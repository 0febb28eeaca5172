#include "rtcal/orient/intersection.h"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/sigma.h"
#include "rtcal/core/units.h"

#include "orient/least_squares.h"

namespace rtcal::orient {
namespace {

std::string RayName(const std::vector<IntersectionRay>& rays, std::size_t i) {
  return rays[i].label.empty() ? fmt::format("rays[{}]", i) : rays[i].label;
}

}  // namespace

IntersectionResult IntersectPoint(const std::vector<IntersectionRay>& rays,
                                  const IntersectionOptions& options) {
  if (rays.size() < 2) {
    throw GeometryError(
        fmt::format("forward intersection needs at least 2 rays, got {}", rays.size()));
  }
  // Rays in the world: centre and unit direction.
  std::vector<Eigen::Vector3d> centres;
  std::vector<Eigen::Vector3d> directions;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    RequireSigma(rays[i].image.sigma_m, RayName(rays, i) + " image point sigma_m");
    const camera::RayResult ray = rays[i].camera.CamFromImage(rays[i].image.point_in_image_m);
    if (!ray.ok()) {
      throw GeometryError(fmt::format("{}: the image point has no ray ({})", RayName(rays, i),
                                      camera::UndistortStatusName(ray.status)));
    }
    centres.push_back(rays[i].cam_from_world.OriginOfBInA());
    directions.push_back(
        (rays[i].cam_from_world.rotation.conjugate() * ray.ray_in_cam).normalized());
  }
  const double max_angle_rad = LargestAngleBetween(directions);
  if (max_angle_rad < options.min_intersection_angle_rad) {
    throw GeometryError(fmt::format(
        "near-parallel rays: the largest intersection angle is {:.6g} deg, below the limit of "
        "{:.6g} deg (IntersectionOptions::min_intersection_angle_rad)",
        max_angle_rad / kDegree, options.min_intersection_angle_rad / kDegree));
  }

  // Linear start: the point nearest to all rays (not cv::triangulatePoints, which takes exactly
  // two views and works on projection matrices without the distortion model).
  Eigen::Vector3d point_in_world = NearestPointToRays(centres, directions);

  // Refinement on the collinearity equations; the cameras are held.
  std::vector<Eigen::Quaterniond> rotations;
  rotations.reserve(rays.size());
  for (const IntersectionRay& ray : rays) rotations.push_back(ray.cam_from_world.rotation);
  ceres::Problem problem;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!((rays[i].cam_from_world * point_in_world).z() > 0.0)) {
      throw GeometryError(
          fmt::format("the intersected point lies behind the camera of {}", RayName(rays, i)));
    }
    problem.AddResidualBlock(internal::CollinearityError::Create(rays[i].camera, rays[i].image),
                             nullptr, rotations[i].coeffs().data(), centres[i].data(),
                             point_in_world.data());
    problem.SetParameterBlockConstant(rotations[i].coeffs().data());
    problem.SetParameterBlockConstant(centres[i].data());
  }
  IntersectionResult result;
  result.summary = internal::Solve(options.least_squares, &problem);
  result.point_in_world = point_in_world;
  result.max_intersection_angle_rad = max_angle_rad;
  result.covariance_m2 = internal::CovarianceBlocks(
      &problem, {{point_in_world.data(), point_in_world.data()}}, "forward intersection")[0];
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto projected = rays[i].camera.ImageFromCam(rays[i].cam_from_world * point_in_world);
    result.residuals_m.push_back(projected
                                     ? Eigen::Vector2d(rays[i].image.point_in_image_m - *projected)
                                     : Eigen::Vector2d::Constant(std::nan("")));
  }
  return result;
}

}  // namespace rtcal::orient
