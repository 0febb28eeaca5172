#include "rtcal/orient/network_initialisation.h"

#include <map>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/orient/absolute_orientation.h"
#include "rtcal/orient/intersection.h"
#include "rtcal/orient/relative_orientation.h"
#include "rtcal/orient/resection.h"

namespace rtcal::orient {
namespace {

constexpr std::size_t kResectionMinimum = 4;
constexpr std::size_t kIntersectionMinimum = 2;

// Resects `image` on the points of `known` it sees; false (reason set) when it cannot.
bool TryResect(const NetworkImage& image, const std::map<std::string, Eigen::Vector3d>& known,
               Rigid3d* cam_from_world, std::string* reason) {
  std::vector<ResectionPoint> points;
  for (const ImageMeasurement& m : image.measurements) {
    const auto it = known.find(m.point_id);
    if (it != known.end()) points.push_back({m.point_id, it->second, m.image});
  }
  if (points.size() < kResectionMinimum) {
    *reason = fmt::format("sees {} known points, needs {}", points.size(), kResectionMinimum);
    return false;
  }
  try {
    ResectionOptions options;
    options.max_sigma0 = kNetworkStartMaxSigma0;
    *cam_from_world = Resect(image.camera, points, options).cam_from_world;
    return true;
  } catch (const Error& e) {
    *reason = e.what();
    return false;
  }
}

}  // namespace

NetworkInitialisation InitialiseNetwork(const std::vector<NetworkImage>& images,
                                        const std::vector<NetworkControlPoint>& control) {
  std::set<std::string> image_ids;
  for (const NetworkImage& image : images) {
    if (!image_ids.insert(image.id).second) {
      throw InvalidArgumentError("images", "unique ids", "'" + image.id + "' twice");
    }
  }
  NetworkInitialisation result;
  for (const NetworkControlPoint& point : control) {
    result.points_in_world[point.id] = point.point_in_world;
  }

  // 1. Images resected on control.
  std::map<std::string, std::string> image_reasons;
  for (const NetworkImage& image : images) {
    Rigid3d pose;
    std::string reason;
    if (TryResect(image, result.points_in_world, &pose, &reason)) {
      result.cam_from_world[image.id] = pose;
    }
  }

  // 2. Without any, the pair with the most common points, oriented relatively.
  if (result.cam_from_world.empty()) {
    std::size_t best_count = 0;
    std::size_t best_left = 0;
    std::size_t best_right = 0;
    for (std::size_t a = 0; a < images.size(); ++a) {
      std::set<std::string> seen;
      for (const ImageMeasurement& m : images[a].measurements) seen.insert(m.point_id);
      for (std::size_t b = a + 1; b < images.size(); ++b) {
        std::size_t count = 0;
        for (const ImageMeasurement& m : images[b].measurements) count += seen.count(m.point_id);
        if (count > best_count) {
          best_count = count;
          best_left = a;
          best_right = b;
        }
      }
    }
    if (best_count == 0) {
      throw GeometryError(
          "network initialisation: no image sees 4 control points and no two images share a "
          "point; nothing can be oriented");
    }
    const NetworkImage& left = images[best_left];
    const NetworkImage& right = images[best_right];
    std::map<std::string, ImagePoint> left_points;
    for (const ImageMeasurement& m : left.measurements) left_points[m.point_id] = m.image;
    std::vector<PointPair> pairs;
    for (const ImageMeasurement& m : right.measurements) {
      const auto it = left_points.find(m.point_id);
      if (it != left_points.end()) pairs.push_back({m.point_id, it->second, m.image});
    }
    const RelativeOrientationResult model = OrientRelatively(left.camera, right.camera, pairs);
    // Into the world when ≥ 3 non-collinear control points are in the model.
    std::vector<Eigen::Vector3d> in_model;
    std::vector<Eigen::Vector3d> in_world;
    for (const ModelPoint& point : model.model_points) {
      const auto it = result.points_in_world.find(point.id);
      if (it == result.points_in_world.end()) continue;
      in_model.push_back(point.point_in_model);
      in_world.push_back(it->second);
    }
    Similarity3d world_from_model;
    try {
      world_from_model = SimilarityClosedForm(in_model, in_world);
    } catch (const GeometryError&) {
      result.model_frame_only = true;
      result.points_in_world.clear();  // control that cannot be used would mix two frames
    }
    result.cam_from_world[left.id] = world_from_model.MapPose(Rigid3d{});
    result.cam_from_world[right.id] = world_from_model.MapPose(model.right_from_left);
    for (const ModelPoint& point : model.model_points) {
      if (!result.points_in_world.count(point.id)) {
        result.points_in_world[point.id] = world_from_model * point.point_in_model;
      }
    }
  }

  // 3. Intersect and resect until nothing changes.
  std::map<std::string, std::string> point_reasons;
  for (bool changed = true; changed;) {
    changed = false;
    std::map<std::string, std::vector<IntersectionRay>> rays;
    for (const NetworkImage& image : images) {
      const auto pose = result.cam_from_world.find(image.id);
      if (pose == result.cam_from_world.end()) continue;
      for (const ImageMeasurement& m : image.measurements) {
        rays[m.point_id].push_back({image.camera, pose->second, m.image, "image " + image.id});
      }
    }
    for (const NetworkImage& image : images) {
      for (const ImageMeasurement& m : image.measurements) {
        if (result.points_in_world.count(m.point_id)) continue;
        const std::vector<IntersectionRay>& point_rays = rays[m.point_id];
        if (point_rays.size() < kIntersectionMinimum) {
          point_reasons[m.point_id] = fmt::format("seen in {} oriented images, needs {}",
                                                  point_rays.size(), kIntersectionMinimum);
          continue;
        }
        try {
          result.points_in_world[m.point_id] = IntersectPoint(point_rays).point_in_world;
          point_reasons.erase(m.point_id);
          changed = true;
        } catch (const Error& e) {
          point_reasons[m.point_id] = e.what();
        }
      }
    }
    for (const NetworkImage& image : images) {
      if (result.cam_from_world.count(image.id)) continue;
      Rigid3d pose;
      std::string reason;
      if (TryResect(image, result.points_in_world, &pose, &reason)) {
        result.cam_from_world[image.id] = pose;
        image_reasons.erase(image.id);
        changed = true;
      } else {
        image_reasons[image.id] = reason;
      }
    }
  }
  for (const auto& [id, reason] : image_reasons) {
    result.undetermined.push_back({Undetermined::Kind::kImage, id, reason});
  }
  for (const auto& [id, reason] : point_reasons) {
    result.undetermined.push_back({Undetermined::Kind::kPoint, id, reason});
  }
  return result;
}

}  // namespace rtcal::orient
