#pragma once

/// \file
/// Paraboloid-constrained best fit of a reflector surface.
///
/// The model is a paraboloid of revolution in its own dish frame (origin at the vertex, +z along
/// the axis towards the focus):
///
///     z = (x² + y²) / (4 f),    p_data = vertex + R · p_dish,
///
/// with R the rotation data ← dish. Six parameters are estimated (any of them can be held):
/// the vertex (3 translations, metres), two tilts of the axis about the dish x and y axes
/// (radians; small rotations applied to the starting frame) and the focal length f (metres). The
/// rotation about the axis is not a parameter: a paraboloid of revolution does not fix it.
///
/// Residuals are signed, positive when a point lies on the focus side of the surface:
/// - axial: along the axis, z_dish − r²/(4f) (Ockert's "ordinate" errors of Table IV);
/// - normal: exact orthogonal distance to the paraboloid (foot point solved per point);
/// - half-path-length: the change in the reflected path's half length from the focus, normal ×
///   cos(ψ/2) = normal / √(1 + (r/2f)²) (Ruze 1966), the quantity that sets gain loss.
///
/// Blunders are found by data snooping (Baarda, with Pope's studentised residuals): after each fit
/// the point with the largest studentised residual beyond the critical value is set aside (every
/// point beyond it at once when there are 20 or more points per parameter, their tests then being
/// nearly uncorrelated) and the fit repeated; set-aside points are listed in `blunders` with their test values, never silently
/// absorbed. On a shallow dish a lateral vertex shift and an axis tilt are nearly collinear: their
/// correlation is reported and either can be held on request.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/significance.h"
#include "rtcal/export.h"

namespace rtcal::surface {

/// A paraboloid of revolution placed in a data frame.
struct RTCAL_EXPORT Paraboloid {
  Eigen::Vector3d vertex_m = Eigen::Vector3d::Zero();
  /// Rotation data ← dish; its third column is the axis (towards the focus) in the data frame.
  Eigen::Matrix3d data_from_dish = Eigen::Matrix3d::Identity();
  double focal_length_m = 1.0;

  Eigen::Vector3d Axis() const { return data_from_dish.col(2); }
  Eigen::Vector3d ToDish(const Eigen::Vector3d& point_in_data) const {
    return data_from_dish.transpose() * (point_in_data - vertex_m);
  }
};

/// `paraboloid` turned about its own axis so that its dish x is the data frame's x laid into the
/// aperture plane (the data frame's y when the axis lies within about 6° of x), y completing a
/// right-handed frame. A paraboloid of revolution does not fix that azimuth; this rule gives every
/// frame derived from the points (best fit, rim axes, panel layouts, series references) the
/// site's x and y, so that their maps and lateral figures read alike.
RTCAL_EXPORT Paraboloid WithDataAzimuth(const Paraboloid& paraboloid);

/// Signed deviations of one point from a paraboloid, metres (positive towards the focus).
struct SurfaceDeviation {
  double axial_m = 0;
  double normal_m = 0;
  double half_path_m = 0;
  double radius_m = 0;  ///< Distance from the axis.
};

/// Deviations of `point_in_data` from `paraboloid`.
RTCAL_EXPORT SurfaceDeviation DeviationFrom(const Paraboloid& paraboloid,
                                            const Eigen::Vector3d& point_in_data);

/// The quantity minimised by the fit.
enum class ParaboloidResidual { kNormal, kAxial };

/// Aperture-illumination taper used as weights: a parabolic-on-pedestal amplitude
/// E(r) = C + (1 − C)(1 − (r/a)²)^p with C = 10^(−edge_taper_db / 20). 0 dB is uniform.
struct IlluminationTaper {
  double edge_taper_db = 0.0;      ///< ≥ 0; 10–12 dB is typical of a feed horn.
  double exponent = 2.0;           ///< p > 0.
  double aperture_radius_m = 0.0;  ///< a; 0 = the largest point radius.

  /// Relative amplitude at `radius_m` for an aperture of `aperture_radius_m` (resolved).
  double Amplitude(double radius_m, double aperture_radius_m_resolved) const;
  bool IsUniform() const { return edge_taper_db == 0.0; }
  /// Throws `InvalidArgumentError` unless edge_taper_db ≥ 0, exponent > 0 and the radius ≥ 0,
  /// all finite.
  void Validate() const;
};

/// Parameter indices of `ParaboloidFit::covariance` and friends.
enum ParaboloidParameter : int {
  kVertexX = 0,
  kVertexY,
  kVertexZ,
  kTiltX,
  kTiltY,
  kFocalLength,
  kParaboloidParameters
};

/// Name of a parameter for reports: "vertex_x", …, "focal_length".
RTCAL_EXPORT const char* ParaboloidParameterName(int parameter);

struct ParaboloidFitOptions {
  /// Hold the focal length at the design value (metres) instead of estimating it.
  std::optional<double> fixed_focal_length_m;
  bool fix_tilts = false;  ///< Hold the axis direction at its start (e.g. a levelled model).
  bool fix_lateral_shift = false;  ///< Hold the vertex's x and y (dish frame) at their start.
  ParaboloidResidual minimise = ParaboloidResidual::kNormal;
  IlluminationTaper taper;
  /// Weight by each point's covariance (variance along the surface normal) when points carry one;
  /// otherwise all points are weighted alike and σ0 is estimated.
  bool use_point_covariances = true;
  /// Significance level of the data-snooping tests (two-sided): of each point's test, or of all a
  /// round's tests together (`snooping_level`); 0 switches snooping off.
  double snooping_alpha = 0.001;
  /// kPerTest sets aside about α·n good points of a blunder-free set (1,000 of 10⁶ at 0.001);
  /// kFamily none with probability 1 − α, each test then at Šidák's share of α over the points.
  SnoopingLevel snooping_level = SnoopingLevel::kPerTest;
  /// At most this many points are set aside; negative = a quarter of the points.
  int max_blunders = -1;
  /// Starting paraboloid; by default found from the points (plane fit for the axis, then a linear
  /// fit of z = c r² + b·x + d in that frame).
  std::optional<Paraboloid> initial;
  /// Threads for the passes over the points; 0: all hardware threads. The result is the same,
  /// bit for bit, on any number (the points are summed in fixed chunks, in order).
  int num_threads = 0;
};

/// One point's outcome.
struct ParaboloidPointResult {
  std::string id;
  SurfaceDeviation deviation;
  double weight = 1.0;      ///< Weight of the minimised residual (1/m²), taper included.
  double redundancy = 0.0;  ///< Redundancy number r_i ∈ [0, 1] (0 for set-aside points).
  double test_value = 0.0;  ///< Studentised residual (Pope's τ with σ0 from the other points).
  bool blunder = false;     ///< Set aside by data snooping.
};

struct ParaboloidFit {
  Paraboloid paraboloid;
  /// A-posteriori covariance (σ0² · N⁻¹) in the order of `ParaboloidParameter`, in the dish frame
  /// of `paraboloid`: vertex_x, _y, _z are displacements of the vertex along the dish axes (x, y
  /// lateral, z along the axis), tilt_x and tilt_y small rotations of the dish about its x and y
  /// axes (radians), then the focal length. Rows and columns of held parameters are zero (up to
  /// the turn from the starting frame the solver held them in, a second-order amount).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::array<double, 6> standard_errors{};
  Eigen::Matrix<double, 6, 6> correlation = Eigen::Matrix<double, 6, 6>::Zero();
  std::array<bool, 6> estimated{};  ///< Which parameters were free.
  double sigma0 = 0.0;              ///< √(Σ w v² / redundancy): metres when unweighted.
  /// Weighted by the points' covariances (σ0 is then a dimensionless variance factor, ≈ 1 when
  /// they are right); false: unit weights, σ0 the RMS residual in metres.
  bool weighted_by_point_covariances = false;
  int observations = 0;         ///< Points used (blunders excluded).
  int redundancy = 0;           ///< observations − free parameters.
  double test_alpha = 0.0;      ///< Significance of each test (α, or its Šidák share).
  double critical_value = 0.0;  ///< Of the snooping test.
  std::vector<ParaboloidPointResult> points;  ///< Every input point, in input order.
  std::vector<std::string> blunders;          ///< Ids set aside, in the order found.
  std::vector<std::string> warnings;          ///< E.g. near-collinear parameters.
  int iterations = 0;                         ///< Solver iterations over all rounds.
  /// The progress callback asked to stop: the fit of the round reached, snooping unfinished.
  bool cancelled = false;
};

/// Fits a paraboloid to `points` (metres, right-handed). Throws `GeometryError` for fewer than 7
/// usable points, points that do not span a surface (collinear/coplanar with no curvature), or
/// normal equations with a rank defect (naming the undetermined parameters); `SolveError` when
/// the residuals are not finite at the start.
///
/// The solve is Levenberg–Marquardt on normal equations summed in one pass over the points per
/// iteration, with the deviations' derivatives written out (no per-point allocation), on
/// `num_threads` threads; 10⁶ points take about 0.4 s without snooping and 1.6 s with it on two
/// cores (`rtcal_surface_bench`).
RTCAL_EXPORT ParaboloidFit FitParaboloid(const MeasuredPoints& points,
                                         const ParaboloidFitOptions& options = {},
                                         const Reporter& reporter = {});

}  // namespace rtcal::surface
