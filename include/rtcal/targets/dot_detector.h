#pragma once

/// \file
/// Circular retro-reflective targets ("dots"): bright, roughly elliptical blobs on a dark
/// background, found in one grey image and measured to a sub-pixel centre with a precision
/// estimate each, and the eccentricity correction that takes the measured ellipse centre to the
/// image of the circle's centre once the image's orientation is known.
///
/// Conventions: pixel frame of rtcal/camera/conventions.h ((0, 0) the centre of the top-left
/// pixel, u right, v down); world frame right-handed metres; poses cam_from_world.
///
///     const DotDetection found = DetectDots(image);              // defaults: ellipse fit
///     for (const DotObservation& dot : found.dots) dot.centre_px; dot.sigma_px;
///     found.rejected;                                           // each blob left out, and why
///
/// The library never prints; everything left out is in `rejected`, with its reason.

#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/targets/grey_image.h"

namespace rtcal::targets {

/// How a dot's sub-pixel centre is computed.
enum class DotCentreMethod {
  /// Grey-weighted centroid of the blob's pixels above its local background: fast, unbiased for
  /// a symmetric blob, sensitive to uneven background and partial occlusion.
  kGreyCentroid,
  /// Ellipse fitted by least squares to sub-pixel edge points (the grey-value gradient's maxima
  /// across the rim, Devernay's sub-pixel non-maximum suppression): robust to uneven brightness
  /// inside the blob. docs/dots.md has both methods' details and measured accuracy.
  kEllipseFit,
};

/// "grey-centroid" or "ellipse-fit" (as target definitions and reports name them).
RTCAL_EXPORT const char* DotCentreMethodName(DotCentreMethod method) noexcept;

struct DotDetectorOptions {
  DotCentreMethod method = DotCentreMethod::kEllipseFit;
  /// Smallest and largest accepted blob, as the ellipse's major-axis diameter, px.
  double min_diameter_px = 3.0;
  double max_diameter_px = 80.0;
  /// Smallest accepted peak contrast above the local background, in units of full scale.
  double min_contrast = 0.05;
  /// Smallest accepted ratio of the ellipse's minor to major axis (1: a circle seen square on).
  double min_axis_ratio = 0.25;
  /// Largest accepted RMS distance of the edge points from the fitted ellipse, px: a larger one
  /// is not elliptical (merged dots, a dot cut by an edge, clutter).
  double max_ellipse_rms_px = 0.35;
  /// A blob with this many or more pixels at or above `saturation_level` is left out.
  double saturation_level = 0.995;
  int max_saturated_px = 1;
  /// A dot cut by a dark occluding edge (a strut) can still look elliptical when it is small;
  /// what gives it away is the dark edge beside it. A blob whose rim (the pixels 2 to 3 px
  /// outside it) is darker than the local background, in any quarter arc round it, by more
  /// than `dark_rim_sigmas` standard errors of that arc's mean (and by more than a tenth of
  /// `min_contrast`) is left out as not elliptical. 0: no such test.
  double dark_rim_sigmas = 4.0;
  /// Blobs with any pixel closer than this to the image border are left out, px.
  int border_margin_px = 2;
  /// The segmentation threshold is the local background plus the larger of
  /// `threshold_noise_factor` times the image's noise level (estimated from the image) and
  /// `threshold_contrast_fraction` times `min_contrast`.
  double threshold_noise_factor = 4.0;
  double threshold_contrast_fraction = 0.5;
  /// Side of the window over which the local background is estimated, px; 0: chosen from
  /// `max_diameter_px` (wide enough that no dot of the largest accepted size raises it).
  int background_window_px = 0;
  /// Threads for the per-blob measurement and the threshold (rtcal/core/parallel.h; ≤ 0: all).
  int threads = 1;
};

/// One measured dot.
struct DotObservation {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< Sub-pixel centre, pixel frame.
  /// Estimated standard error of each coordinate of the centre, px (from the fit's residuals,
  /// or the noise and the edge length for the centroid).
  double sigma_px = 0.0;
  /// The ellipse: semi-axes (major ≥ minor), px, and the major axis' angle from +u towards +v.
  double semi_major_px = 0.0;
  double semi_minor_px = 0.0;
  double angle_rad = 0.0;
  double background = 0.0;  ///< Local background, full-scale units.
  double peak = 0.0;        ///< Brightest pixel, full-scale units.
  int area_px = 0;          ///< Pixels in the blob.
  /// RMS distance of the edge points from the fitted ellipse, px (what `max_ellipse_rms_px`
  /// limits), and how many edge points there were.
  double ellipse_rms_px = 0.0;
  int edge_points = 0;
};

/// Why a blob was not accepted as a dot.
enum class DotRejection {
  kTouchesBorder,
  kSaturated,
  kTooSmall,
  kTooLarge,
  kLowContrast,
  kNotElliptical,  ///< Includes merged dots and dots cut by an occluding edge.
};

/// "touches the border", "saturated", "too small", "too large", "low contrast",
/// "not elliptical".
RTCAL_EXPORT const char* DotRejectionName(DotRejection reason) noexcept;

struct RejectedBlob {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< Its centroid, pixel frame.
  DotRejection reason = DotRejection::kNotElliptical;
};

struct DotDetection {
  std::vector<DotObservation> dots;    ///< In raster order of their top-left pixel.
  std::vector<RejectedBlob> rejected;  ///< Every blob left out, with its reason.
  /// The image's noise level the threshold and the centroid's sigma_px used, full-scale units
  /// (robust estimate from neighbouring pixels' differences).
  double noise_sigma = 0.0;
};

/// Finds and measures the dots in `image` (8- or 16-bit or float, values in full-scale units).
/// The threshold adapts to the local background, so the fall-off of a ring flash towards the
/// edges of the image does not lose the dim dots. Throws `InvalidArgumentError` for options out
/// of range; an image without dots gives an empty result, never an error.
RTCAL_EXPORT DotDetection DetectDots(const GreyImage& image,
                                     const DotDetectorOptions& options = {});

/// The eccentricity of a circular target: a circle's image is an ellipse whose centre is not the
/// image of the circle's centre. Returns (ellipse centre − image of the circle's centre) in
/// pixels, for a circle of `diameter_m` centred at `centre_in_world` with unit normal
/// `normal_in_world`, seen by `model` on `sensor` from `cam_from_world` (the camera's
/// distortion included). Subtracting it from a measured ellipse centre gives the image of the
/// circle's centre. Throws `GeometryError` for a circle behind the camera or seen edge-on.
RTCAL_EXPORT Eigen::Vector2d EccentricityOffsetPx(const camera::CollinearityModel& model,
                                                  const camera::DigitalSensor& sensor,
                                                  const Rigid3d& cam_from_world,
                                                  const Eigen::Vector3d& centre_in_world,
                                                  const Eigen::Vector3d& normal_in_world,
                                                  double diameter_m);

}  // namespace rtcal::targets
