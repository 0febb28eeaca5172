#pragma once

/// \file
/// Interior orientation of a plate (film) photograph from its fiducial marks: the 2-D
/// transformation from comparator coordinates to the calibrated image frame, with its residuals.
/// Frames and units: rtcal/camera/conventions.h.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::camera {

/// A fiducial mark's calibrated (or nominal) position in the image frame, metres.
struct Fiducial {
  std::string id;
  Eigen::Vector2d point_in_image = Eigen::Vector2d::Zero();
};

/// A fiducial mark as measured on one plate, comparator frame, metres (a comparator's millimetres
/// are converted when read; its axes must have the image frame's handedness).
struct FiducialObservation {
  std::string id;
  Eigen::Vector2d point_in_comparator = Eigen::Vector2d::Zero();
};

/// The 2-D transformation image_from_comparator.
enum class FiducialTransform {
  kAuto,        ///< Chosen from the number of fiducials, see `ChooseFiducialTransform`.
  kSimilarity,  ///< 4 parameters: shift, rotation, one scale. Needs ≥ 2 fiducials.
  kAffine,      ///< 6 parameters: also scale difference and shear of the plate. Needs ≥ 3.
  kProjective,  ///< 8 parameters: also a tilt of the plate on the comparator. Needs ≥ 4.
};

/// "auto", "similarity", "affine" or "projective".
RTCAL_EXPORT const char* FiducialTransformName(FiducialTransform transform) noexcept;

/// Parameters of `transform` (4, 6 or 8); 0 for kAuto.
RTCAL_EXPORT int FiducialTransformParameterCount(FiducialTransform transform) noexcept;

/// The transformation used for `fiducial_count` measured fiducials: the most general one that
/// leaves at least two redundant coordinates, except that two fiducials give the exactly
/// determined similarity:
///   2–3 fiducials → similarity, 4–5 → affine, ≥ 6 → projective.
/// Throws `GeometryError` for fewer than 2.
RTCAL_EXPORT FiducialTransform ChooseFiducialTransform(int fiducial_count);

/// One fiducial's residual after the fit: transformed measurement minus calibrated position,
/// image frame, metres.
struct FiducialResidual {
  std::string id;
  Eigen::Vector2d residual_m = Eigen::Vector2d::Zero();
};

/// Options of `InteriorOrientation::Fit`.
struct InteriorOrientationOptions {
  FiducialTransform transform = FiducialTransform::kAuto;
  /// Largest residual length accepted, metres (a calibration file's `plate.fiducial_tolerance`);
  /// empty: no check.
  std::optional<double> tolerance_m;
  /// Where the tolerance came from, for the error message ("calib/cameras/wild-p30.yaml").
  std::string tolerance_source;
  /// Where the measurements came from (a measurement file), for the error message.
  std::string measurement_source;
};

/// The interior orientation of one plate: image_from_comparator as a homogeneous 3×3 matrix,
/// estimated by least squares over the fiducials both lists share (matched by id).
///
/// Every transformation minimises the sum of squared image-frame residuals: similarity and affine
/// by linear least squares, the projective one by Gauss–Newton from a normalised-DLT start.
///
///     InteriorOrientation io = InteriorOrientation::Fit(calibration.plate->fiducials, measured,
///                                                       {FiducialTransform::kAuto, 10e-6});
///     Eigen::Vector2d xy = io.ImageFromComparator(point_in_comparator);
///     double rms = io.rms_m();
class RTCAL_EXPORT InteriorOrientation {
 public:
  /// Fits the transformation. Throws
  ///   - `InvalidArgumentError` when an id is measured twice or is not among `calibrated`, or a
  ///     coordinate is not finite;
  ///   - `GeometryError` when fewer fiducials are measured than the transformation needs (2, 3, 4)
  ///     or they are degenerate (coincident, collinear);
  ///   - `InputError` when a residual is longer than `options.tolerance_m`; its field names the
  ///     fiducial with the largest residual.
  static InteriorOrientation Fit(const std::vector<Fiducial>& calibrated,
                                 const std::vector<FiducialObservation>& measured,
                                 const InteriorOrientationOptions& options = {});

  /// Comparator (metres) → image frame (metres).
  Eigen::Vector2d ImageFromComparator(const Eigen::Vector2d& point_in_comparator) const;
  /// Image frame (metres) → comparator (metres); the exact inverse.
  Eigen::Vector2d ComparatorFromImage(const Eigen::Vector2d& point_in_image) const;

  /// The transformation actually fitted (never kAuto).
  FiducialTransform transform() const noexcept { return transform_; }
  /// Homogeneous 3×3 image_from_comparator (last row (0, 0, 1) unless projective).
  const Eigen::Matrix3d& image_from_comparator() const noexcept { return image_from_comparator_; }
  /// Residuals in the order of `measured`.
  const std::vector<FiducialResidual>& residuals() const noexcept { return residuals_; }
  /// sqrt(Σ|r_i|² / n): the root-mean-square residual length over the n fiducials, metres.
  double rms_m() const noexcept { return rms_m_; }
  /// Coordinates minus parameters: 2n − u.
  int redundancy() const noexcept { return redundancy_; }
  /// sqrt(Σ|r_i|² / (2n − u)): the a-posteriori standard deviation of one measured coordinate,
  /// metres; empty when the fit is exactly determined.
  std::optional<double> sigma0_m() const noexcept { return sigma0_m_; }

 private:
  InteriorOrientation() = default;

  FiducialTransform transform_ = FiducialTransform::kSimilarity;
  Eigen::Matrix3d image_from_comparator_ = Eigen::Matrix3d::Identity();
  std::vector<FiducialResidual> residuals_;
  double rms_m_ = 0.0;
  int redundancy_ = 0;
  std::optional<double> sigma0_m_;
};

}  // namespace rtcal::camera
