#pragma once

/// \file
/// Forward intersection (spatial intersection): a point from its images in two or more oriented
/// cameras.

#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient {

/// One ray of an intersection: an oriented camera and the point's image in it.
struct IntersectionRay {
  camera::CollinearityModel camera;  ///< Interior orientation and distortion.
  Rigid3d cam_from_world;            ///< Exterior orientation (world → camera).
  ImagePoint image;                  ///< The measured image point.
  /// What the messages call the ray ("image left"); empty: its place, "rays[i]".
  std::string label;
};

/// Controls of `IntersectPoint`.
struct IntersectionOptions {
  /// The largest angle between any two rays must reach this, radians; below it the depth is
  /// unstable and `IntersectPoint` throws `GeometryError`.
  double min_intersection_angle_rad = 1.0 * kDegree;
  LeastSquaresOptions least_squares;
};

/// The intersected point.
struct IntersectionResult {
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  ///< World frame, metres.
  /// Covariance of `point_in_world` from the stated image sigmas (a priori, m²). Multiply by
  /// σ0² for the empirical one.
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
  /// Image residuals (measured − computed), image-frame metres, one per ray in input order.
  std::vector<Eigen::Vector2d> residuals_m;
  double max_intersection_angle_rad = 0.0;  ///< Largest angle between two rays.
  LeastSquaresSummary summary;
};

/// Intersects the rays: a linear start (the point nearest to all rays in the least-squares sense),
/// then a least-squares refinement of the collinearity equations (Ceres), and the point's 3×3
/// covariance.
///
/// Throws `GeometryError` for fewer than two rays, an image point without a ray (see
/// `CollinearityModel::CamFromImage`), a largest intersection angle below
/// `options.min_intersection_angle_rad`, or a point that lands behind a camera;
/// `InvalidArgumentError` for a sigma ≤ 0.
RTCAL_EXPORT IntersectionResult IntersectPoint(const std::vector<IntersectionRay>& rays,
                                               const IntersectionOptions& options = {});

}  // namespace rtcal::orient
