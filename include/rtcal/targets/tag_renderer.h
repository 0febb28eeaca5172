#pragma once

/// \file
/// Synthetic images of AprilTags with known truth, for tests and studies: flat square tags
/// placed in a world scene (on a plane, or tangent to a paraboloid), seen through a
/// `camera::CollinearityModel` with its distortion on a `camera::DigitalSensor`, anti-aliased,
/// then blurred, unevenly lit, noisy and quantised.
///
/// ## How the truth is known to 1e-6 px
/// The truth is not measured from the picture: a corner's (or centre's) pixel position is the
/// 3-D corner projected through the same model the picture is drawn with (`ImageFromCam`, then
/// `PixelFromImage`), in double precision — its error is rounding, about 1e-9 px. The picture
/// is drawn by inverse mapping: every sample position in a pixel is taken back through the
/// model (`CamFromImage`, converged to rounding) to its ray, intersected with the tag's plane
/// and looked up in the tag's bitmap, so the edges in the picture are where the model puts
/// them. Each pixel is the mean of its samples (box filter over the pixel's area): pixels whose
/// four corners and centre fall in one cell take that cell's value, the others are sampled at
/// S² points of a Fibonacci lattice (`TagRenderOptions::supersampling` = S), each with its own
/// column and row, so that the coverage of a straight edge, and with it the edge position each
/// pixel encodes, is off by at most 1/(2·S²) px (0.008 px at S = 8) even for an edge along a
/// pixel row, and averages out further along an edge at a general angle.
/// Blur (a symmetric Gaussian, cv::GaussianBlur) moves no edge; noise is zero-mean; uneven
/// illumination multiplies by a smooth field (a gradient across one edge shifts its centroid by
/// a second-order amount, measurable in the tests as its own condition).
///
/// Conventions: world frame right-handed metres; poses cam_from_world; tag frame and corner
/// numbering as in tag_detector.h (x right and y down as printed, z = x × y into the face: the
/// printed face is seen from the side z points away from).
///
///     TagRenderCamera camera{model, sensor, cam_from_world};
///     RenderedTags out = RenderTags(TagsOnPlane(...), camera, options);
///     out.image;  out.tags[i].corners_px;  // truth

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/targets/grey_image.h"

namespace rtcal::targets {

/// One flat square tag in the world.
struct RTCAL_EXPORT SceneTag {
  int id = 0;
  Eigen::Vector3d centre_in_world = Eigen::Vector3d::Zero();  ///< Metres.
  /// Columns: the tag's x (printed right), y (printed down) and z = x × y axes in the world;
  /// orthonormal, right-handed.
  Eigen::Matrix3d axes_in_world = Eigen::Matrix3d::Identity();
  double size_m = 0.0;  ///< Edge of the black square (tag_detector.h), > 0.
  /// Corner k (0…3) in the world: centre ± size/2 along x and y as tag_detector.h numbers them.
  Eigen::Vector3d CornerInWorld(int k) const;
};

/// A board: `columns` × `rows` tags, ids row by row from `first_id`, centres `pitch_m` apart,
/// all upright in the board frame (x along a row, y down the columns, z = x × y into the board,
/// origin at the centre of tag `first_id`), placed into the world by `world_from_board`.
RTCAL_EXPORT std::vector<SceneTag> TagsOnPlane(int columns, int rows, int first_id, double pitch_m,
                                               double size_m, const Rigid3d& world_from_board = {});

/// Tags tangent to the paraboloid x² + y² = 4 f z (vertex at the origin, axis +z, concave side
/// towards +z) at the plan positions `xy_m` (ids `ids`, same length): centre on the surface
/// (plus `dz_m[i]` along z when given), z axis along the inward normal of the concave face
/// (into the dish), x axis along the world x projected onto the tangent plane. Throws
/// `InvalidArgumentError` for mismatched lengths or f ≤ 0.
RTCAL_EXPORT std::vector<SceneTag> TagsOnParaboloid(double focal_length_m,
                                                    const std::vector<Eigen::Vector2d>& xy_m,
                                                    const std::vector<int>& ids, double size_m,
                                                    const std::vector<double>& dz_m = {});

struct TagRenderCamera {
  camera::CollinearityModel model;
  camera::DigitalSensor sensor{1, 1, 1.0, 1.0};
  Rigid3d cam_from_world;
};

struct TagRenderOptions {
  std::string family = "tag36h11";  ///< Bitmaps from apriltag's family (tag_detector.h names).
  int supersampling = 8;            ///< S: S² samples in a pixel an edge crosses, 1 … 32.
  double black = 0.08;              ///< Grey values of the tag's cells and the background.
  double white = 0.92;
  double background = 0.45;
  double blur_sigma_px = 0.0;  ///< Gaussian blur (optics, motion averaged), px, ≥ 0.
  /// Illumination field 1 + gradient·(u − u_c)/width − vignetting·r², r the distance from the
  /// image centre over half the diagonal; values times this field. Both ≥ 0, and < 1.
  double illumination_gradient = 0.0;
  double vignetting = 0.0;
  double noise_sigma = 0.0;  ///< Gaussian noise, in units of full scale (0.01: 1 % of 255), ≥ 0.
  std::uint64_t seed = 1;    ///< Of the noise (std::mt19937_64, Box–Muller).
  int bit_depth = 8;         ///< Quantisation: 8, 16, or 0 for none (floats kept).
};

/// A tag's true image positions.
struct TagTruth {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners_px{};
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  /// The whole tag (white border included) lies inside the image, in front of the camera, and
  /// its printed face is towards the camera: what a detector can be asked to find.
  bool visible = false;
};

struct RenderedTags {
  GreyImage image;
  std::vector<TagTruth> tags;  ///< One per scene tag, in the scene's order.
};

/// The imaging after the drawing: blur, illumination, noise and quantisation of `options`, in
/// place (what `RenderTags` does to its drawing). Apart so that one drawing serves several
/// conditions. Throws `InvalidArgumentError` for an option outside its range.
RTCAL_EXPORT void DegradeImage(GreyImage& image, const TagRenderOptions& options);

/// Draws the scene as the file comment describes. Throws `InvalidArgumentError` for an option
/// outside its range, an unknown family, or a tag id the family does not have.
RTCAL_EXPORT RenderedTags RenderTags(const std::vector<SceneTag>& tags,
                                     const TagRenderCamera& camera,
                                     const TagRenderOptions& options = {});

}  // namespace rtcal::targets
