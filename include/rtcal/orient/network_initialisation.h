#pragma once

/// \file
/// Initial values for a bundle adjustment: orientations of every image and coordinates of every
/// object point that the geometry determines, from cameras, image measurements and whatever
/// control exists; and the list of those it could not determine, with the reason.
///
/// The procedure is the classical one, built from the solvers of this module:
///   1. resect every image that sees ≥ 4 non-collinear control points;
///   2. without such an image, orient the pair of images with the most common points relatively
///      (model frame; with ≥ 3 control points among them, taken into the world by the closed-form
///      similarity, otherwise the world frame *is* that model frame: left camera frame, base 1);
///   3. repeat until nothing changes: intersect every point seen in ≥ 2 oriented images, resect
///      every image that sees ≥ 4 known points.
///
///     NetworkInitialisation start = InitialiseNetwork(images, control);
///     for (const Undetermined& u : start.undetermined) { /* u.id, u.reason */ }

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient {

/// One measured point in one image.
struct ImageMeasurement {
  std::string point_id;
  ImagePoint image;
};

/// An image of the network: its camera and its measurements.
struct NetworkImage {
  std::string id;
  camera::CollinearityModel camera;
  std::vector<ImageMeasurement> measurements;
};

/// A control point with known world coordinates (metres).
struct NetworkControlPoint {
  std::string id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
};

/// Something the initialisation could not determine.
struct Undetermined {
  enum class Kind { kImage, kPoint };
  Kind kind = Kind::kPoint;
  std::string id;
  std::string reason;  ///< "seen in 1 oriented image, needs 2", "sees 3 known points, needs 4", …
};

struct NetworkInitialisation {
  std::map<std::string, Rigid3d> cam_from_world;           ///< Per image id.
  std::map<std::string, Eigen::Vector3d> points_in_world;  ///< Per point id (control included).
  /// True when the world frame is a relative-orientation model frame (no usable control).
  bool model_frame_only = false;
  std::vector<Undetermined> undetermined;
};

/// Initialises the network as the file comment describes. Never throws for geometry the
/// procedure cannot use (that goes into `undetermined`); throws `InvalidArgumentError` for
/// duplicate image ids, and `GeometryError` when not even a first image or pair can be oriented.
RTCAL_EXPORT NetworkInitialisation InitialiseNetwork(
    const std::vector<NetworkImage>& images, const std::vector<NetworkControlPoint>& control);

}  // namespace rtcal::orient
