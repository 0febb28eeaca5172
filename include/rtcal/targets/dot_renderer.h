#pragma once

/// \file
/// Synthetic photographs of retro-reflective dots with known truth, for tests, studies and
/// benchmarks: flat circular dots in a world scene, lit by a ring flash at the camera (brightness
/// falling off with distance and angle of incidence), partly hidden by struts (the feed legs of a
/// reflector), with clutter (glints, bright edges that are not targets), drawn into an image the
/// tag renderer (tag_renderer.h) may already hold, then degraded by `DegradeImage`.
///
/// The truth of a dot is the projection of its circle's centre through the same model the
/// picture is drawn with (as for tags, tag_renderer.h), so it differs from the centre of the
/// dot's elliptical image by the eccentricity (dot_detector.h, `EccentricityOffsetPx`).
///
///     GreyImage drawing(width, height, 0.03f);
///     const std::vector<DotTruth> truth = DrawDots(drawing, dots, struts, camera, options);
///     DegradeImage(drawing, degrade);      // blur, noise, quantisation (tag_renderer.h)

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/targets/grey_image.h"
#include "rtcal/targets/tag_renderer.h"

namespace rtcal::targets {

/// One flat circular retro-reflective dot.
struct SceneDot {
  Eigen::Vector3d centre_in_world = Eigen::Vector3d::Zero();   ///< Metres.
  Eigen::Vector3d normal_in_world = Eigen::Vector3d::UnitZ();  ///< Unit; the reflecting side.
  double diameter_m = 0.0;                                     ///< > 0.
};

/// A strut that hides what lies behind it: a cylinder from `a` to `b`, world metres.
struct SceneStrut {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct DotRenderOptions {
  int supersampling = 8;  ///< S² samples in a pixel a dot's edge crosses, 1 … 32.
  /// Grey value of a dot seen square on at `reference_distance_m`; a retro-reflector returns the
  /// flash towards the camera, so the value falls as (reference / distance)² and with the angle
  /// of incidence as cos^`incidence_exponent`.
  double dot_brightness = 0.85;
  double reference_distance_m = 10.0;
  double incidence_exponent = 1.0;
  /// The flash's beam: the value falls with the angle θ of the dot off the camera's axis as
  /// cos^`beam_exponent` θ (0: an even beam; 4 to 8: a ring flash's fall-off to the corners).
  double beam_exponent = 0.0;
  double strut_value = 0.01;  ///< Grey value of the struts (dark).
  /// Clutter: bright blobs and streaks at random places that are not dots (elongated, or too
  /// small, or too large), seeded.
  int clutter_count = 0;
  std::uint64_t seed = 1;
};

/// A dot's truth in one image.
struct DotTruth {
  /// Projection of the circle's centre (the point the bundle adjustment needs), pixel frame.
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  /// Centre of the dot's elliptical image (what a perfect ellipse measurement gives).
  Eigen::Vector2d ellipse_centre_px = Eigen::Vector2d::Zero();
  /// In front of the camera, its reflecting side towards it, wholly inside the image and not
  /// hidden at all: what a detector can be asked to find.
  bool visible = false;
  /// Fraction of the dot's image area hidden by a strut (0 … 1).
  double occluded_fraction = 0.0;
};

/// Draws `dots` (and `struts` over them) as `camera` sees them into `image`, over what it holds
/// (the background, or tags from RenderTags with its degradation off): the dots, then the
/// clutter (away from every dot), then the struts over everything. Returns one truth per dot, in
/// order. Only the struts hide anything: a dot behind another dot or behind the surface it sits
/// on is not modelled. Throws `InvalidArgumentError` for an image of another size than the
/// camera's sensor, an option outside its range, a dot without a positive diameter, unit normal
/// and finite centre, or a strut without a positive radius and two distinct finite end points.
/// docs/dots.md describes the drawing and its accuracy.
RTCAL_EXPORT std::vector<DotTruth> DrawDots(GreyImage& image, const std::vector<SceneDot>& dots,
                                            const std::vector<SceneStrut>& struts,
                                            const TagRenderCamera& camera,
                                            const DotRenderOptions& options = {});

/// Whether any of `struts` crosses the segment from `camera_centre_in_world` to
/// `point_in_world` (the point hidden from the camera), as DrawDots decides it for a dot's
/// samples; for the truth of other things drawn in the scene (tags behind a strut).
RTCAL_EXPORT bool StrutsHide(const Eigen::Vector3d& camera_centre_in_world,
                             const Eigen::Vector3d& point_in_world,
                             const std::vector<SceneStrut>& struts);

}  // namespace rtcal::targets
