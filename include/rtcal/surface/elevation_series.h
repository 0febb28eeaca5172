#pragma once

/// \file
/// An elevation series: surveys of one reflector at several elevation angles, and the best-fit
/// paraboloid as a function of elevation (the gravity deformation of a tilting dish).
///
/// Frames. Every survey's points must be in one antenna-fixed frame (the "data frame": fixed to
/// the reflector's backup structure, e.g. defined by targets on it, not to the ground), so that the
/// surveys' paraboloids can be compared. Their vertex and axis are expressed in the **reference
/// axes**, taken as exact (a datum, not an estimate): the best-fit paraboloid of the reference
/// survey (by default the one nearest the rigging elevation), origin at its vertex, z along its
/// axis (towards the focus), x the data frame's x made perpendicular to the axis (its y when the
/// axis lies along x), y = z × x. So with the data frame's x along the elevation axis, "vertex y"
/// and "tilt x" are the deformation in the elevation plane. In the reference axes each survey has
/// six parameters, in the order of `ParaboloidParameter`:
///
/// - vertex x, y, z (metres; z axial, positive towards the focus);
/// - tilt x, tilt y (radians): the survey's axis a in the reference axes is Ry(tilt_y) Rx(tilt_x) ẑ,
///   as the paraboloid fit parameterises tilts (paraboloid.h), i.e. tilt_x = −asin a_y,
///   tilt_y = atan2(a_x, a_z);
/// - focal length (metres).
///
/// Their covariance is each fit's own (`ParaboloidFit::covariance`, counted from
/// `ParaboloidFit::start`) propagated through that transformation, all six together: on a shallow
/// dish the lateral vertex and the tilt are strongly correlated, and the family fit weights with
/// the full 6 × 6 covariance, so that the correlation is not lost. The reference survey's own
/// parameters are (0, 0, 0, 0, 0, f) with its fit's covariance.
///
/// The family. Each parameter is modelled by homologous deformation under gravity: the dish is
/// linear-elastic, so a parameter changes linearly with the gravity components along and across
/// the axis (sin ε and cos ε at elevation ε; Hoerner 1967, von Hoerner & Wong 1975):
///
///     p(ε) = p_r + a · (sin ε − sin ε_r) + b · (cos ε − cos ε_r),
///
/// ε_r the rigging elevation (where the panels were set; default 45°), p_r the value there. The
/// 18 coefficients (3 per parameter) are estimated together by weighted least squares with the
/// surveys' full covariances (W_i = C_i⁻¹), giving their covariance (N⁻¹, from the surveys' σ,
/// not scaled), χ² = Σ vᵢᵀ W_i vᵢ, its redundancy and σ0 = √(χ²/redundancy). A σ0 well above 1
/// says the model, or the surveys' σ, do not hold. Models with fewer coefficients, for series with
/// fewer elevations (`ElevationModel`): linear, p_r + a · (sin ε − sin ε_r); constant, p_r.
///
/// The refocused RMS (half-path, the figure that sets Ruze's gain loss) is modelled as the
/// quadratic form of the gravity components that homologous deformation gives when the rigging
/// left no residual that correlates with the deformation patterns:
///
///     RMS²(ε) = q0 + q_ss Δs² + 2 q_sc Δs Δc + q_cc Δc²,   Δs = sin ε − sin ε_r, Δc = cos ε − cos ε_r,
///
/// fitted by weighted least squares with σ(RMS²) = 2 RMS σ(RMS) when the series has at least 4
/// distinct elevations (5 for redundancy); otherwise only the table is given. σ(RMS) is the
/// sampling standard error of an RMS of n deviations d_k by the delta method, from their own
/// moments m2 = Σd²/n, m4 = Σd⁴/n: σ(RMS) = √((m4 − m2²)/n) / (2 √m2), which is RMS/√(2n) for
/// Gaussian deviations and larger for heavy-tailed ones.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/surface/paraboloid.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::surface {

using SeriesVector = Eigen::Matrix<double, 6, 1>;
using SeriesCovariance = Eigen::Matrix<double, 6, 6>;

/// One survey of the series: its elevation and its surface analysis (`AnalyseSurface`), in the
/// series' antenna-fixed frame.
struct ElevationSurvey {
  std::string id;
  double elevation_rad = 0.0;  ///< 0 (horizon) … π/2 (zenith).
  SurfaceAnalysis analysis;
};

/// The elevation dependence fitted to each parameter.
enum class ElevationModel {
  kAuto,        ///< Homologous with ≥ 3 distinct elevations, linear with 2 (and a warning).
  kHomologous,  ///< p_r + a (sin ε − sin ε_r) + b (cos ε − cos ε_r): ≥ 3 distinct elevations.
  kLinear,      ///< p_r + a (sin ε − sin ε_r): ≥ 2 distinct elevations.
  kConstant,  ///< p_r: the surveys' weighted mean; any number of surveys.
};

/// "auto", "homologous", "linear", "constant".
RTCAL_EXPORT const char* ElevationModelName(ElevationModel model);
/// Coefficients per parameter (3, 2, 1; kAuto is resolved first and has none: 0).
RTCAL_EXPORT int CoefficientsOf(ElevationModel model);

struct ElevationSeriesOptions {
  double rigging_elevation_rad = 0.7853981633974483;  ///< ε_r, 45° by default; 0 … π/2.
  ElevationModel model = ElevationModel::kAuto;
  /// The survey whose best-fit axes are the reference axes; empty: the one nearest the rigging
  /// elevation (the first of equals).
  std::string reference_id;
};

/// The reference axes of a series from the reference survey's best-fit paraboloid (see the file
/// comment): its vertex and focal length, z its axis, x the data frame's x perpendicular to it.
RTCAL_EXPORT Paraboloid ReferenceAxesOf(const Paraboloid& reference_fit);

/// The six parameters of `paraboloid` (in the data frame) in `reference_axes`, in the order of
/// `ParaboloidParameter`.
RTCAL_EXPORT SeriesVector ParametersInAxes(const Paraboloid& paraboloid,
                                           const Paraboloid& reference_axes);

/// A survey's parameters in the reference axes with their covariance.
struct RTCAL_EXPORT SeriesParameters {
  SeriesVector values = SeriesVector::Zero();
  SeriesCovariance covariance = SeriesCovariance::Zero();
  /// Per parameter: the fit estimated every parameter it is made of (vertex: the fit's three
  /// vertex offsets; tilts: both tilts; focal length: itself).
  std::array<bool, 6> estimated{};

  double StandardError(int parameter) const;
};

/// `fit`'s parameters in `reference_axes`, the covariance propagated (tilts by central
/// differences of 10⁻⁶ rad, the rest exactly: the vertex is linear in the fit's offsets).
RTCAL_EXPORT SeriesParameters ParametersInAxes(const ParaboloidFit& fit,
                                               const Paraboloid& reference_axes);

/// The refocused half-path RMS of an analysis with its sampling σ (see the file comment),
/// blunders excluded.
struct RmsEstimate {
  double rms_m = 0.0;
  double sigma_m = 0.0;
  int points = 0;
};
RTCAL_EXPORT RmsEstimate RefocusedRmsOf(const SurfaceAnalysis& analysis);

/// The basis of `model` at elevation ε for rigging ε_r: (1, sin ε − sin ε_r, cos ε − cos ε_r),
/// the unused entries 0.
RTCAL_EXPORT Eigen::Vector3d ElevationBasis(ElevationModel model, double elevation_rad,
                                            double rigging_elevation_rad);

/// One survey's outcome.
struct SurveyResult {
  std::string id;
  double elevation_rad = 0.0;
  SeriesParameters parameters;  ///< In the reference axes.
  RmsEstimate refocused_rms;    ///< Half-path.
  double rms_normal_m = 0.0;    ///< Refocused normal RMS, for the record.
  double sigma0 = 0.0;          ///< Of the survey's paraboloid fit.
  int blunders = 0;
  /// vᵀ W v of this survey's residuals from the family (its share of the family's χ²).
  double family_chi_square = 0.0;
};

/// A prediction of the six parameters at one elevation.
struct RTCAL_EXPORT FamilyPrediction {
  double elevation_rad = 0.0;
  SeriesVector values = SeriesVector::Zero();
  SeriesCovariance covariance = SeriesCovariance::Zero();
  double StandardError(int parameter) const;
};

/// The best-fit paraboloid family across elevations.
struct RTCAL_EXPORT ElevationFamily {
  ElevationModel model = ElevationModel::kConstant;  ///< As fitted (kAuto resolved).
  double rigging_elevation_rad = 0.0;
  /// Per parameter (row, `ParaboloidParameter`): p_r, a, b (unused coefficients 0).
  Eigen::Matrix<double, 6, 3> coefficients = Eigen::Matrix<double, 6, 3>::Zero();
  /// Of the 18 coefficients, index 3·parameter + coefficient (unused and unfitted rows 0).
  Eigen::Matrix<double, 18, 18> covariance = Eigen::Matrix<double, 18, 18>::Zero();
  /// Which parameters have a family: those every survey estimates.
  std::array<bool, 6> fitted{};
  double chi_square = 0.0;
  int redundancy = 0;   ///< Observations (fitted parameters × surveys) − coefficients.
  double sigma0 = 0.0;  ///< √(χ²/redundancy); 0 when the redundancy is 0.
  /// P(χ² ≥ observed) for the redundancy (1 when it is 0): small says the model does not hold.
  double p_value = 1.0;

  double StandardError(int parameter, int coefficient) const;
  /// The family at `elevation_rad` with its covariance (xᵀ Σ x).
  FamilyPrediction Predict(double elevation_rad) const;
};

/// RMS²(ε) = q0 + q_ss Δs² + 2 q_sc Δs Δc + q_cc Δc² (see the file comment).
struct RTCAL_EXPORT RmsModel {
  bool fitted = false;  ///< False for fewer than 4 distinct elevations: table only.
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();  ///< q0, q_ss, q_sc, q_cc (m²).
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  double rigging_elevation_rad = 0.0;
  double chi_square = 0.0;
  int redundancy = 0;
  double sigma0 = 0.0;

  /// RMS at `elevation_rad` (√ of the model, 0 where it is negative) and, when `sigma_m` is given,
  /// its σ (σ(RMS²) / (2 RMS)).
  double Predict(double elevation_rad, double* sigma_m = nullptr) const;
};

struct ElevationSeries {
  double rigging_elevation_rad = 0.0;
  std::string reference_id;
  Paraboloid reference_axes;          ///< In the data frame (see `ReferenceAxesOf`).
  std::vector<SurveyResult> surveys;  ///< In input order.
  int distinct_elevations = 0;
  ElevationFamily family;
  RmsModel rms;
  std::vector<std::string> warnings;
};

/// Analyses the series. Throws `InvalidArgumentError` for an elevation outside 0 … 90°, a rigging
/// elevation outside it, an unknown reference id or two surveys with one id; `GeometryError` when
/// the series cannot determine the model: fewer elevations than it needs (naming how many it has,
/// at which angles, and how many more it needs; one survey, or all at one elevation, determine no
/// elevation dependence at all), no parameter that every survey estimates, or a survey whose
/// covariance is singular on the parameters it estimates.
RTCAL_EXPORT ElevationSeries AnalyseElevationSeries(const std::vector<ElevationSurvey>& surveys,
                                                    const ElevationSeriesOptions& options = {});

}  // namespace rtcal::surface
