#pragma once

/// \file
/// What to do with the feed: where the best-fit paraboloid puts its vertex, axis and focus
/// against the design axes (the construction axes A, carrying the design focal length), with the
/// standard errors and correlations of every figure, in the design axes and in the points' (site)
/// frame; and the focal length against the design and a published value with a consistency
/// verdict.
///
/// Frames. The design axes are the dish frame of the design `Paraboloid`: x and y lateral, z along
/// its axis towards the focus, origin at its vertex. The best fit's covariance
/// (`ParaboloidFit::covariance`) is in its own dish frame; it is carried here by the first-order
/// Jacobian of each figure. The design axes are taken as exact: the σ are those of the best fit
/// (the rim's or the levelling's own error is not known to this module).
///
///     const auto feed = rtcal::surface::FeedPositionFrom(analysis.best_fit,
///                                                         analysis.construction_axes->design);
///     feed.focus_shift.value;  // move the feed by this (design axes, metres)

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/surface/paraboloid.h"

namespace rtcal::surface {

/// A 3-vector or 2-vector figure with its covariance.
template <int N>
struct Estimate {
  Eigen::Matrix<double, N, 1> value = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> covariance = Eigen::Matrix<double, N, N>::Zero();
  /// √ of the covariance's diagonal.
  Eigen::Matrix<double, N, 1> Sigmas() const {
    return covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
};

struct FeedPosition {
  // In the design axes.
  /// Best-fit vertex − design vertex, metres.
  Estimate<3> vertex_shift;
  /// The best-fit axis's turn from the design axis, radians: towards +x (a rotation about the
  /// design y axis) and towards +y (about −x), atan of the axis' x and y over its z.
  Estimate<2> axis_tilt;
  /// Best-fit focus − design focus, metres: where to move the feed (phase centre) so that it sits
  /// at the focus of the surface as built.
  Estimate<3> focus_shift;
  /// Best-fit focal length − design focal length, metres.
  Estimate<1> focal_length_change;
  /// Covariance and correlation of [vertex shift (3), axis tilt (2), focus shift (3)].
  Eigen::Matrix<double, 8, 8> covariance = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 8> correlation = Eigen::Matrix<double, 8, 8>::Identity();

  // In the points' (site) frame.
  Estimate<3> vertex_site;       ///< Best-fit vertex, metres.
  Estimate<3> focus_site;        ///< Best-fit focus, metres.
  Estimate<3> focus_shift_site;  ///< Best-fit focus − design focus, metres.
  Eigen::Vector3d axis_site = Eigen::Vector3d::UnitZ();  ///< Best-fit axis (unit, to the focus).
  Eigen::Vector3d design_focus_site = Eigen::Vector3d::Zero();
};

/// Names of the 8 figures of `FeedPosition::covariance`, for reports: "vertex shift x", …
RTCAL_EXPORT const char* FeedFigureName(int index);

/// The feed figures of `fit` against `design` (its focal length the design one). Throws
/// `InvalidArgumentError` for a non-positive design focal length or a best-fit axis at 90° or
/// more from the design's.
RTCAL_EXPORT FeedPosition FeedPositionFrom(const ParaboloidFit& fit, const Paraboloid& design);

/// One focal length against another: d = f − other, σ = √(σ_f² + σ_other²), and whether |d|/σ
/// stays within the two-sided normal critical value at `alpha`.
struct FocalLengthComparison {
  double difference_m = 0;
  double sigma_m = 0;     ///< Combined σ (0 when neither value has one).
  double test_value = 0;  ///< |d| / σ (0 when σ is 0).
  double critical_value = 0;
  bool consistent = true;  ///< |d|/σ ≤ critical (with σ = 0: d = 0).
};

/// Throws `InvalidArgumentError` for negative or non-finite σ or α outside (0, 1).
RTCAL_EXPORT FocalLengthComparison CompareFocalLengths(double focal_m, double sigma_m,
                                                       double other_m, double other_sigma_m,
                                                       double alpha = 0.05);

}  // namespace rtcal::surface
