// The eccentricity of a circular target's image (dot_detector.h). The image of a circle under
// central projection is a conic whose centre is not the image of the circle's centre; with lens
// distortion it is not exactly a conic either. What a detector's ellipse fit (or its centroid,
// which for an ellipse is the same point) measures is the ellipse that best fits the imaged
// boundary, so the offset is computed the same way: the boundary projected through the model,
// an ellipse fitted to it (cv::fitEllipseDirect), its centre minus the projected centre.

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/error.h"
#include "rtcal/targets/dot_detector.h"

namespace rtcal::targets {
namespace {

constexpr int kBoundarySamples = 96;

Eigen::Vector2d PixelOf(const camera::CollinearityModel& model, const camera::DigitalSensor& sensor,
                        const Rigid3d& cam_from_world, const Eigen::Vector3d& point_in_world) {
  const std::optional<Eigen::Vector2d> xy = model.ImageFromCam(cam_from_world * point_in_world);
  if (!xy) {
    throw GeometryError(fmt::format(
        "eccentricity of a circular target: a point of it ({:.4f}, {:.4f}, {:.4f}) m lies "
        "behind the camera",
        point_in_world.x(), point_in_world.y(), point_in_world.z()));
  }
  return sensor.PixelFromImage(*xy);
}

}  // namespace

Eigen::Vector2d EccentricityOffsetPx(const camera::CollinearityModel& model,
                                     const camera::DigitalSensor& sensor,
                                     const Rigid3d& cam_from_world,
                                     const Eigen::Vector3d& centre_in_world,
                                     const Eigen::Vector3d& normal_in_world, double diameter_m) {
  if (!(diameter_m > 0) || !std::isfinite(diameter_m)) {
    throw InvalidArgumentError("dot diameter", "> 0 m", fmt::format("{} m", diameter_m));
  }
  const double norm = normal_in_world.norm();
  if (!(std::abs(norm - 1.0) < 1e-6)) {
    throw InvalidArgumentError("dot normal", "a unit vector", fmt::format("length {}", norm));
  }
  const Eigen::Vector3d camera_centre = cam_from_world.OriginOfBInA();
  const Eigen::Vector3d to_camera = (camera_centre - centre_in_world).normalized();
  // Seen this close to edge-on the image is a line segment: no centre to correct.
  if (std::abs(to_camera.dot(normal_in_world)) < 1e-3) {
    throw GeometryError(fmt::format(
        "eccentricity of a circular target at ({:.4f}, {:.4f}, {:.4f}) m: it is seen edge-on",
        centre_in_world.x(), centre_in_world.y(), centre_in_world.z()));
  }
  const Eigen::Vector2d centre_px = PixelOf(model, sensor, cam_from_world, centre_in_world);

  // Any orthonormal pair in the circle's plane.
  const Eigen::Vector3d e1 = normal_in_world.unitOrthogonal();
  const Eigen::Vector3d e2 = normal_in_world.cross(e1);
  const double radius = 0.5 * diameter_m;
  std::vector<Eigen::Vector2d> boundary(kBoundarySamples);
  double extent = 0.0;
  for (int k = 0; k < kBoundarySamples; ++k) {
    const double angle = 2.0 * M_PI * k / kBoundarySamples;
    const Eigen::Vector3d p =
        centre_in_world + radius * (std::cos(angle) * e1 + std::sin(angle) * e2);
    boundary[k] = PixelOf(model, sensor, cam_from_world, p) - centre_px;
    extent = std::max(extent, boundary[k].norm());
  }
  if (!(extent > 0)) {
    throw GeometryError("eccentricity of a circular target: its image has no extent");
  }
  // Relative to the projected centre and scaled to about 1, so that OpenCV's single-precision
  // points lose nothing that matters (1e-7 of the dot's radius).
  std::vector<cv::Point2f> points;
  points.reserve(boundary.size());
  for (const Eigen::Vector2d& b : boundary) {
    points.emplace_back(static_cast<float>(b.x() / extent), static_cast<float>(b.y() / extent));
  }
  cv::RotatedRect ellipse;
  try {
    ellipse = cv::fitEllipseDirect(points);
  } catch (const cv::Exception& e) {
    throw GeometryError(
        fmt::format("eccentricity of a circular target: no ellipse fits its image ({})", e.what()));
  }
  const Eigen::Vector2d offset(ellipse.center.x * extent, ellipse.center.y * extent);
  if (!offset.allFinite()) {
    throw GeometryError("eccentricity of a circular target: the fitted ellipse has no centre");
  }
  return offset;
}

}  // namespace rtcal::targets
