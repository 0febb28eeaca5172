#pragma once

/// \file
/// What a bundle adjustment returns: adjusted values with their covariance, every observation's
/// residual with its redundancy number and w-test, the global statistics and variance components.
///
/// Covariances are *a priori* (cofactors times σ0² = 1): they are what the stated observation
/// sigmas predict. Multiply by `Statistics::sigma0`² for the a-posteriori figures
/// (`AposterioriScale()`), as is customary when the χ² test rejects the a-priori sigmas.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"
#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"

namespace rtcal::adjust {

/// Semi-axes and axes of a point's standard error ellipsoid (1 σ).
struct ErrorEllipsoid {
  Eigen::Vector3d semi_axes_m = Eigen::Vector3d::Zero();  ///< Descending.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();     ///< Column k: direction of axis k.
};

struct RTCAL_EXPORT AdjustedPoint {
  std::string id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  ///< Metres.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();      ///< m², a priori.
  bool has_covariance = false;
  int image_count = 0;  ///< Images the point is measured in (after snooping).

  Eigen::Vector3d StandardErrors() const { return covariance.diagonal().cwiseSqrt(); }
  ErrorEllipsoid Ellipsoid() const;
};

struct AdjustedImage {
  std::string id;
  Rigid3d cam_from_world;
  /// Rotation (small angles about the camera axes, rad: R' = exp([δ]×)·R) then projection centre
  /// (world, m); a priori. Zero for fixed images.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  bool has_covariance = false;
  Eigen::Vector3d centre_in_world() const { return cam_from_world.OriginOfBInA(); }
};

struct RTCAL_EXPORT AdjustedCamera {
  std::string id;
  camera::CollinearityModel model;
  std::vector<camera::CollinearityModel::Parameter> free_parameters;
  /// Of the free parameters, in their order; a priori.
  Eigen::MatrixXd covariance;
  bool has_covariance = false;

  Eigen::VectorXd StandardErrors() const { return covariance.diagonal().cwiseSqrt(); }
  /// Correlation matrix of the free parameters.
  Eigen::MatrixXd Correlation() const;
};

struct AdjustedStation {
  std::string id;
  double orientation_rad = 0.0;
  double orientation_sigma_rad = 0.0;
};

/// Which kind of observation a residual belongs to.
enum class ObservationKind { kImagePoint, kControl, kDistance, kDirection, kZenithAngle };
/// "image point", "control", "distance", "direction", "zenith angle".
RTCAL_EXPORT const char* ObservationKindName(ObservationKind kind) noexcept;

/// One scalar observation's outcome.
struct Residual {
  ObservationKind kind = ObservationKind::kImagePoint;
  /// Index into the network's vector of that kind (image_points, control, distances, theodolite).
  int index = 0;
  /// Image points: 0 x, 1 y; control: axis; theodolite: 0 for both kinds; distances: 0.
  int component = 0;
  double residual = 0.0;  ///< Adjusted minus observed, observation's unit (m or rad).
  double sigma = 0.0;     ///< A-priori sigma after variance-component reweighting.
  /// Redundancy number r = (Q_vv P)_ii, 0..1: the share of a blunder that shows in the residual.
  double redundancy = 0.0;
  /// Standardised residual w = v / (σ·√r) (Baarda's w-test statistic; NaN-free: 0 when r ≈ 0).
  double standardised = 0.0;
  /// Minimal detectable blunder at the snooping α and power, observation's unit (∞ when r ≈ 0).
  double minimal_detectable_blunder = 0.0;
};

/// The observation of `residual` in words, from the network it indexes: "image point P12 in image
/// left (x)", "control G1 z", "distance A–B", "direction S1 → P3"; its kind and index when the
/// index is not the network's.
RTCAL_EXPORT std::string DescribeResidual(const Network& network, const Residual& residual);

/// An observation data snooping removed.
struct RemovedObservation {
  ObservationKind kind = ObservationKind::kImagePoint;
  int index = 0;
  double standardised = 0.0;  ///< Its largest |w| when removed.
  std::string description;    ///< "image point P12 in image left", …
};

/// A variance component: the estimated factor of one observation group's sigmas.
struct VarianceComponent {
  std::string group;  ///< "image points (camera p30)", "control", "distances", …
  int observations = 0;
  double redundancy = 0.0;  ///< Sum of the group's redundancy numbers.
  /// Estimated σ0 of the group relative to its a-priori sigmas (1: as stated); the sigmas in
  /// `Residual::sigma` already include it.
  double factor = 1.0;
};

struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;  ///< ½·Σ(v/σ)².
  double step_norm = 0.0;
  double seconds = 0.0;  ///< Since the solve started.
};

struct Statistics {
  int observations = 0;  ///< Scalar observations used.
  int unknowns = 0;      ///< Free parameters after the datum.
  int redundancy = 0;
  double sigma0 = 0.0;      ///< A posteriori √(vᵀPv / redundancy); 1 when the sigmas are right.
  double chi_square = 0.0;  ///< vᵀPv.
  /// The global test's acceptance interval for vᵀPv at `chi_square_alpha` (two-sided, χ² with the
  /// redundancy's degrees of freedom); zero without redundancy.
  double chi_square_lower = 0.0;
  double chi_square_upper = 0.0;
  bool chi_square_passed = true;
  /// The decision thresholds the adjustment used, for reports to quote rather than recompute:
  double chi_square_alpha = 0.0;  ///< Significance of the global test.
  /// Significance of each w-test: `DataSnoopingOptions::alpha`, or its Šidák share for a
  /// family-wise level.
  double w_alpha = 0.0;
  double w_critical = 0.0;  ///< Φ⁻¹(1 − w_alpha/2): |w| above it rejects the observation.
  /// RMS over the adjusted points of √(trace covariance / 3), metres.
  double rms_point_sigma_m = 0.0;
  /// The object points' largest extent along their principal axes, metres.
  double object_size_m = 0.0;
  /// N of the relative precision 1 : N = object size / RMS point sigma.
  double relative_precision = 0.0;
};

struct SolverSummary {
  bool converged = false;
  bool cancelled = false;  ///< The progress callback asked to stop.
  /// The iteration limit ended the solve short of convergence (given back only with
  /// `AdjustmentOptions::estimates_at_iteration_limit`; otherwise a `SolveError`).
  bool at_iteration_limit = false;
  std::string termination;  ///< Why the minimiser stopped (Ceres' wording).
  std::string linear_solver;
  /// How the statistics held the reduced camera system: "dense" or "sparse" (selected inverse);
  /// AdjustmentOptions::statistics_form. Empty where no statistics were computed.
  std::string statistics_form;
  int solves = 0;  ///< Minimisations (one per data snooping or variance-component round).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_seconds = 0.0;
  double covariance_seconds = 0.0;
  std::vector<IterationRecord> iterations;  ///< Of the last solve.
};

/// A check point's adjusted coordinates against its known ones.
struct CheckPointResult {
  std::string point_id;
  Eigen::Vector3d difference_m = Eigen::Vector3d::Zero();  ///< Adjusted − known.
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Zero();       ///< Of the adjusted point.
};

struct AdjustmentResult {
  std::vector<AdjustedCamera> cameras;  ///< In the network's order.
  std::vector<AdjustedImage> images;
  std::vector<AdjustedPoint> points;
  std::vector<AdjustedStation> stations;
  std::vector<Residual> residuals;  ///< Of the observations used (snooped ones excluded).
  std::vector<RemovedObservation> removed;
  std::vector<VarianceComponent> variance_components;
  std::vector<CheckPointResult> check_points;
  Statistics statistics;
  SolverSummary solver;
  std::string datum;  ///< How the datum was defined, in words.

  /// σ0², the factor from the a-priori to the a-posteriori covariances.
  double AposterioriScale() const { return statistics.sigma0 * statistics.sigma0; }
};

}  // namespace rtcal::adjust
