#pragma once

/// \file
/// Relative orientation of an image pair: the five independent parameters that make the rays of
/// corresponding points intersect, giving a model at arbitrary scale and attitude (the first step
/// of the classical two-step stereo workflow; the second is rtcal/orient/absolute_orientation.h).
///
/// The model frame is the left camera's frame (x right, y down, z forward; see
/// rtcal/camera/conventions.h) with the base length as unit: the right projection centre lies at
/// unit distance from the origin.
///
///     RelativeOrientationResult pair = OrientRelatively(left_camera, right_camera, points);
///     // pair.right_from_left, pair.model_points (model frame), pair.y_parallax_m

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/orient/absolute_orientation.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient {

/// A point measured in both images.
struct PointPair {
  std::string id;
  ImagePoint left;
  ImagePoint right;
};

/// Controls of `OrientRelatively`.
struct RelativeOrientationOptions {
  /// RANSAC inlier threshold of the five-point start (cv::findEssentialMat): distance from the
  /// epipolar line, image-frame metres of the left camera.
  /// The epipolar distance has about √2 times the image sigma (both images contribute): set the
  /// threshold to 4–5 times that, or good pairs are lost as outliers. A pair the refined
  /// orientation puts within the threshold is re-admitted.
  double ransac_threshold_m = 1e-5;
  double ransac_confidence = 0.9999;
  int ransac_max_iterations = 1000;
  LeastSquaresOptions least_squares;
};

struct RelativeOrientationResult {
  /// Right camera from model (= left camera) frame; |centre of the right camera| = 1.
  Rigid3d right_from_left;
  /// The right projection centre in the model frame (unit vector: the base direction).
  Eigen::Vector3d right_centre_in_model = Eigen::Vector3d::UnitX();
  /// Standard errors of the five parameters: rotation (radians, small rotations about the right
  /// camera's axes applied after right_from_left) and base direction (radians, two tangent
  /// directions perpendicular to the base), from the stated image sigmas.
  Eigen::Vector3d rotation_sigma_rad = Eigen::Vector3d::Zero();
  Eigen::Vector2d base_direction_sigma_rad = Eigen::Vector2d::Zero();
  /// A-priori 5×5 covariance of (rotation δ [3], base tangent [2]).
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  /// The intersected model points of the inliers, model frame, base length 1.
  std::vector<ModelPoint> model_points;
  /// Whether each input pair took part (false: a RANSAC outlier).
  std::vector<bool> inliers;
  /// Per input pair: the signed distance of the right image point from the epipolar line of the
  /// left one, in right image-frame metres (for the normal case, the y-parallax).
  std::vector<double> y_parallax_m;
  LeastSquaresSummary summary;
};

/// Orients the pair: the five-point algorithm with RANSAC (cv::findEssentialMat on undistorted,
/// normalised image points, cv::recoverPose for the cheirality) for the start, then a
/// least-squares refinement of the 5 independent parameters together with the model points on
/// the collinearity equations (Ceres; base on the unit sphere), with standard errors.
/// The redundancy is (inlier pairs − 5).
///
/// Throws `GeometryError` for fewer than 6 pairs (or inliers), an image point without a ray, or a
/// pair the five-point algorithm finds no orientation for (no base, all points on a critical
/// surface); `InvalidArgumentError` for sigma ≤ 0.
RTCAL_EXPORT RelativeOrientationResult OrientRelatively(
    const camera::CollinearityModel& left_camera, const camera::CollinearityModel& right_camera,
    const std::vector<PointPair>& pairs, const RelativeOrientationOptions& options = {});

}  // namespace rtcal::orient
