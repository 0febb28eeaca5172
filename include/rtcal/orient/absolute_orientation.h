#pragma once

/// \file
/// Absolute orientation: the 7-parameter similarity transform world_from_model that takes a
/// photogrammetric model (arbitrary scale, attitude and position, e.g. from relative orientation)
/// into the world (site) frame, from full or partial control.
///
/// Control as the 1959 workflow had it and as modern networks have it:
///   - full control points (x, y, z known, per-axis sigmas), in the object or in the foreground;
///   - plan-only points (x, y known) and height-only points (z known);
///   - levelling: chosen model points (the reflector's rim) shall lie in one horizontal plane of
///     the world frame (its height known or estimated);
///   - measured distances between model points (a taped distance between chaining pins).
///
///     AbsoluteOrientationProblem problem;
///     problem.model_points = {{"pin1", p1_in_model}, …};
///     problem.levelling.push_back({{"rim1", "rim2", …}, 0.001});
///     problem.distances.push_back({"pin1", "pin2", 4.5720, 0.002});
///     AbsoluteOrientationResult result = OrientAbsolutely(problem);
///
/// The world frame's z axis is "up" (rtcal::geo::SiteFrame's east-north-up, for instance).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient {

/// A point of the model, model frame (model units).
struct ModelPoint {
  std::string id;
  Eigen::Vector3d point_in_model = Eigen::Vector3d::Zero();
};

/// Which coordinates of a control point are known.
enum class ControlKind {
  kFull,    ///< x, y and z.
  kPlan,    ///< x and y only.
  kHeight,  ///< z only.
};

/// A control point: world coordinates of a model point, with per-axis standard errors (metres,
/// > 0 for the axes `kind` uses; these should include the model point's own error mapped to the
/// world scale).
struct ControlPoint {
  std::string id;  ///< Names a `ModelPoint`.
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Constant(1e-3);
  ControlKind kind = ControlKind::kFull;
};

/// Levelling: the points shall lie in one plane z = height in the world frame.
struct LevellingPlane {
  std::vector<std::string> ids;  ///< Names ≥ 3 non-collinear `ModelPoint`s.
  double sigma_m = 1e-3;         ///< Standard error of each point's height about the plane, m.
  /// The plane's height, metres; empty: estimated (and then not a datum for z).
  std::optional<double> height_m;
};

/// A measured distance between two model points.
struct MeasuredDistance {
  std::string from_id;
  std::string to_id;
  double distance_m = 0.0;  ///< > 0.
  double sigma_m = 1e-3;    ///< > 0.
};

struct AbsoluteOrientationProblem {
  std::vector<ModelPoint> model_points;
  std::vector<ControlPoint> control;
  std::vector<LevellingPlane> levelling;
  std::vector<MeasuredDistance> distances;
};

/// Controls of `OrientAbsolutely`.
struct AbsoluteOrientationOptions {
  /// When the control leaves the position in plan (x, y), the azimuth or the height undetermined
  /// (levelling and a distance alone, as in 1959), hold them at a definition instead of failing:
  /// the levelled points' centroid goes to `datum_origin_in_world` (x, y, and z unless a height
  /// fixes it) and the azimuth is the least rotation that levels the model. The held parameters
  /// are listed in the result. False: such control throws `GeometryError`.
  bool allow_free_datum = true;
  Eigen::Vector3d datum_origin_in_world = Eigen::Vector3d::Zero();
  /// Roughly "up" in the model frame. Decides which side of a levelling plane is up when no
  /// height control decides it (a model from cameras with y down: up is about −y of a camera).
  Eigen::Vector3d up_hint_in_model = Eigen::Vector3d::UnitZ();
  LeastSquaresOptions least_squares;
};

/// Residuals of one control point (measured − computed world coordinates, metres; axes the
/// control does not use are 0).
struct ControlResidual {
  std::string id;
  Eigen::Vector3d residual_m = Eigen::Vector3d::Zero();
};

struct AbsoluteOrientationResult {
  Similarity3d world_from_model;
  /// The model point whose world position the translation parameters estimate: the centroid of
  /// the levelled points, else of the controlled points. Model frame.
  Eigen::Vector3d reference_point_in_model = Eigen::Vector3d::Zero();
  /// Standard errors (a priori, from the stated sigmas): scale (dimensionless), rotation (radians,
  /// small rotations about the world x, y, z axes applied after the rotation), and the world
  /// position of `reference_point_in_model` (m).
  double scale_sigma = 0.0;
  Eigen::Vector3d rotation_sigma_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_sigma_m = Eigen::Vector3d::Zero();
  /// A-priori 7×7 covariance of (scale, δ rotation [rad] x y z, reference point position [m]
  /// x y z); rows and columns of held datum parameters are 0.
  Eigen::Matrix<double, 7, 7> covariance = Eigen::Matrix<double, 7, 7>::Zero();
  std::vector<ControlResidual> control_residuals;
  /// Levelling residuals (plane height − point height, m), per plane and point, input order.
  std::vector<std::vector<double>> levelling_residuals_m;
  /// Estimated plane heights, metres, per plane.
  std::vector<double> plane_heights_m;
  /// Distance residuals (measured − computed, m), input order.
  std::vector<double> distance_residuals_m;
  /// Parameters held at the datum definition ("azimuth", "x", "y", "z"); empty when the control
  /// determines all seven.
  std::vector<std::string> datum_defined;
  LeastSquaresSummary summary;
};

/// Every model point transformed, in input order.
RTCAL_EXPORT std::vector<ModelPoint> TransformModel(const Similarity3d& world_from_model,
                                                    const std::vector<ModelPoint>& points);

/// Closed-form similarity from ≥ 3 non-collinear point pairs (Umeyama 1991, via Eigen::umeyama):
/// least squares of |world − (s·R·model + t)|². Throws `GeometryError` for fewer than 3 pairs,
/// collinear points or coincident model points (zero scale), `InvalidArgumentError` when the sizes
/// differ.
RTCAL_EXPORT Similarity3d SimilarityClosedForm(const std::vector<Eigen::Vector3d>& points_in_model,
                                               const std::vector<Eigen::Vector3d>& points_in_world);

/// Absolute orientation: a closed-form start (Umeyama on the full control points when there are
/// ≥ 3 non-collinear ones; otherwise the tilt from the levelling plane or from ≥ 4 height-bearing
/// points, the scale from the distances or the plan points, the azimuth from ≥ 2 plan points by a
/// 2-D Umeyama, the position from the plan and height points), then a weighted least-squares
/// refinement of all control (Ceres) with residuals and standard errors.
///
/// Throws `GeometryError` when the control leaves the scale undetermined ("zero or unknown
/// scale": no distance and fewer than two plan positions) or the tilt undetermined (no levelling
/// and fewer than three non-collinear height-bearing points, or fewer than four without three full
/// points, which the start needs), when `allow_free_datum` is false and
/// position or azimuth is undetermined, when a levelling set is collinear or a distance's points
/// coincide in the model; `InvalidArgumentError` for unknown or duplicate ids, sigmas ≤ 0 or a
/// distance ≤ 0.
RTCAL_EXPORT AbsoluteOrientationResult OrientAbsolutely(
    const AbsoluteOrientationProblem& problem, const AbsoluteOrientationOptions& options = {});

}  // namespace rtcal::orient
