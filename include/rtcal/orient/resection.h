#pragma once

/// \file
/// Spatial resection: the exterior orientation of one image from control points seen in it.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient {

/// A control point (known world coordinates, held fixed) and its image.
struct ResectionPoint {
  std::string id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  ///< World frame, metres.
  ImagePoint image;
};

/// Controls of `Resect`.
struct ResectionOptions {
  /// Use RANSAC (cv::solvePnPRansac) for the start and drop the outliers it finds; otherwise every
  /// point takes part (cv::solvePnP).
  bool use_ransac = false;
  /// RANSAC inlier threshold on the image residual, image-frame metres.
  /// Set it to a few (4–5) image sigmas: tighter, and good points are dropped as outliers.
  double ransac_threshold_m = 1e-5;
  double ransac_confidence = 0.9999;
  int ransac_max_iterations = 1000;
  /// The start is refused (`GeometryError`) when the refined σ0 exceeds this: a wrong pose or a
  /// blunder among the points, far beyond what the sigmas allow. 0: never refused. Where the
  /// camera's interior orientation is itself only a start (self-calibration), σ0 reaches tens
  /// with a right pose; the network initialisation allows `kNetworkStartMaxSigma0`.
  double max_sigma0 = 0.0;
  LeastSquaresOptions least_squares;
};

/// The resected image.
struct ResectionResult {
  Rigid3d cam_from_world;  ///< World → camera.
  /// The projection centre in the world frame, metres.
  Eigen::Vector3d centre_in_world = Eigen::Vector3d::Zero();
  /// Standard errors of the projection centre, metres (world x, y, z), from the stated sigmas.
  Eigen::Vector3d centre_sigma_m = Eigen::Vector3d::Zero();
  /// Standard errors of the rotation, radians: small rotations about the camera's x, y, z axes
  /// applied after cam_from_world (R ← exp([δ]×)·R).
  Eigen::Vector3d rotation_sigma_rad = Eigen::Vector3d::Zero();
  /// A-priori 6×6 covariance of (δ rotation [rad], centre [m]) in that order.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Whether each input point took part (false: rejected as a RANSAC outlier).
  std::vector<bool> inliers;
  /// Image residuals (measured − computed), image-frame metres, for every input point.
  std::vector<Eigen::Vector2d> residuals_m;
  LeastSquaresSummary summary;
};

/// The σ0 above which the network initialisation refuses an image's resection and tries it again
/// once more points are intersected: two to three times what approximate interior orientations
/// give with a right pose in the bundled self-calibrating networks (up to about 50).
inline constexpr double kNetworkStartMaxSigma0 = 150.0;

/// Resects one image. The start checks itself: candidates from OpenCV's PnP solvers (SQPnP, EPnP
/// and P3P on three-point subsets, on the undistorted, normalised image points; RANSAC's inliers
/// first when `options.use_ransac`) are judged by their residuals over all the points and the best
/// kept; then a least-squares refinement of the six exterior orientation parameters on the
/// collinearity equations (Ceres) with their standard errors, refused when its σ0 is far above 1.
///
/// Throws `GeometryError` for fewer than 4 points (or fewer than 4 inliers), collinear control
/// points, a start that PnP could not find, or a refined σ0 above `options.max_sigma0`;
/// `InvalidArgumentError` for sigma ≤ 0.
RTCAL_EXPORT ResectionResult Resect(const camera::CollinearityModel& camera,
                                    const std::vector<ResectionPoint>& points,
                                    const ResectionOptions& options = {});

}  // namespace rtcal::orient
