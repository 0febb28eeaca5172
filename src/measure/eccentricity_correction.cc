// The eccentricity correction of matched dots (automatic_measurement.h).

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/measure/automatic_measurement.h"

namespace rtcal::measure {
namespace {

// The unit normal of the plane through `neighbours` (least squares); empty when they are
// (nearly) collinear.
std::optional<Eigen::Vector3d> PlaneNormal(const std::vector<Eigen::Vector3d>& neighbours) {
  if (neighbours.size() < 3) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(ScatterAboutCentroid(neighbours));
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  if (!(values(1) > 1e-6 * values(2))) return std::nullopt;
  return eigen.eigenvectors().col(0).normalized();
}

}  // namespace

EccentricityCorrection CorrectEccentricity(const std::vector<MeasureImage>& images,
                                           const AutomaticMeasurement& measurement,
                                           double diameter_m, int neighbours) {
  if (!(diameter_m > 0))
    throw InvalidArgumentError("diameter_m", "> 0", fmt::format("{}", diameter_m));
  if (neighbours < 3) throw InvalidArgumentError("neighbours", ">= 3", std::to_string(neighbours));
  if (images.size() != measurement.images.size())
    throw InvalidArgumentError("measurement", fmt::format("{} images", images.size()),
                               std::to_string(measurement.images.size()));

  // Each point's normal: its nearest intersected points' plane, turned towards the mean
  // direction of the cameras that see it.
  std::vector<std::pair<std::string, Eigen::Vector3d>> points(measurement.points_in_world.begin(),
                                                              measurement.points_in_world.end());
  std::map<std::string, Eigen::Vector3d> towards_cameras;
  for (const auto& m : measurement.images) {
    if (!m.cam_from_world) continue;
    const Eigen::Vector3d centre = m.cam_from_world->OriginOfBInA();
    for (const auto& p : m.points) {
      const auto it = measurement.points_in_world.find(p.point_id);
      if (it == measurement.points_in_world.end()) continue;
      towards_cameras.emplace(p.point_id, Eigen::Vector3d::Zero()).first->second +=
          (centre - it->second).normalized();
    }
  }
  EccentricityCorrection out;
  std::vector<std::pair<double, std::size_t>> by_distance(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j)
      by_distance[j] = {(points[j].second - points[i].second).squaredNorm(), j};
    const std::size_t k = std::min<std::size_t>(neighbours, points.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + k, by_distance.end());
    std::vector<Eigen::Vector3d> near;
    for (std::size_t j = 0; j < k; ++j) near.push_back(points[by_distance[j].second].second);
    auto normal = PlaneNormal(near);
    const auto view = towards_cameras.find(points[i].first);
    if (!normal || view == towards_cameras.end()) continue;
    if (normal->dot(view->second) < 0) *normal = -*normal;
    out.normals[points[i].first] = *normal;
  }

  double sum_squares = 0.0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const ImageMatches& m = measurement.images[i];
    std::vector<Eigen::Vector2d> corrected;
    for (const MatchedDot& p : m.points) {
      corrected.push_back(p.pixel);
      const auto normal = out.normals.find(p.point_id);
      if (!m.cam_from_world || normal == out.normals.end()) {
        ++out.skipped;
        continue;
      }
      try {
        const Eigen::Vector2d offset = targets::EccentricityOffsetPx(
            images[i].model, images[i].sensor, *m.cam_from_world,
            measurement.points_in_world.at(p.point_id), normal->second, diameter_m);
        corrected.back() -= offset;
        sum_squares += offset.squaredNorm();
        out.largest_px = std::max(out.largest_px, offset.norm());
        ++out.corrected;
      } catch (const GeometryError&) {
        ++out.skipped;  // behind the camera or edge-on: left as measured
      }
    }
    out.corrected_px.push_back(std::move(corrected));
  }
  if (out.corrected > 0) out.rms_px = std::sqrt(sum_squares / out.corrected);
  return out;
}

}  // namespace rtcal::measure
