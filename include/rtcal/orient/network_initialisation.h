#pragma once

/// \file
/// Initial values for a bundle adjustment: orientations of every image and coordinates of every
/// object point that the geometry determines, from cameras, image measurements and whatever
/// control exists; and the list of those it could not determine, with the reason.
///
/// The procedure is the classical one, built from the solvers of this module:
///   1. resect every image that sees ≥ 4 non-collinear control points;
///   2. without such an image, orient a start pair relatively (model frame; with ≥ 3 control
///      points among them, taken into the world by the closed-form similarity, otherwise the
///      world frame *is* that model frame: the camera frame of the pair's first image in input
///      order, base 1). The pair is chosen by common points and parallax: the pairs of the
///      best-observed images are ranked by common points × min(1, parallax / 0.5°), the parallax
///      being the median residual of the best pure rotation between their rays (zero for two
///      images from one centre); the best few are oriented until one's points intersect at a
///      median angle of 5° (else the best of them is kept). So a ring of images that all see
///      every target starts from a wide pair, not from two neighbours;
///   3. repeat until nothing changes: intersect every point seen in ≥ 2 oriented images, resect
///      every image that sees ≥ 4 known points — trying again only what gained a ray or a known
///      point, so that the rounds cost what changed, with progress for each image oriented.
///
/// Start values need not be the best estimates, so densely targeted networks are started from
/// samples: a resection uses at most 300 of the image's known points (every k-th in measurement
/// order; all of them when that fails), and a candidate start pair's parallax and relative
/// orientation about 1,000 of its common points (every control point among them kept); every
/// point is then intersected with all its rays (50 images of a dish with 40,000 targets: the
/// whole project job took 42 s with every point in these solves, 30 s with the samples).
///
///     NetworkInitialisation start = InitialiseNetwork(images, control, reporter);
///     for (const Undetermined& u : start.undetermined) { /* u.id, u.reason */ }

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/progress.h"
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
  bool cancelled = false;  ///< The reporter asked to stop; the rest is incomplete.
};

/// Initialises the network as the file comment describes, reporting progress ("network
/// initialisation", images oriented of all, the image's id) for each image it resects. Never throws for geometry the
/// procedure cannot use (that goes into `undetermined`); throws `InvalidArgumentError` for
/// duplicate image ids, and `GeometryError` when not even a first image or pair can be oriented
/// (naming the pairs tried and why each failed).
RTCAL_EXPORT NetworkInitialisation
InitialiseNetwork(const std::vector<NetworkImage>& images,
                  const std::vector<NetworkControlPoint>& control, const Reporter& reporter = {});

}  // namespace rtcal::orient
