#pragma once

/// \file
/// What an antenna engineer asks of a measured reflector, given reference axes: deviations from
/// the design surface, focal length per point and by zones, surface RMS figures and Ruze gain loss.
///
/// Reference axes are a `Paraboloid` (vertex, axis, focal length) in the points' frame. Ockert's
/// two choices (1959):
/// - A, construction axes: the levelled model (axes as given) or the rim plane and its centre
///   (`AxesFromRim`);
/// - B, axes of the best-fit surface (`ParaboloidFit::paraboloid`, with the design focal length
///   put in when deviations from the design are wanted).

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/export.h"
#include "rtcal/surface/paraboloid.h"

namespace rtcal::surface {

/// Axes A from the rim: the best-fit plane of the rim points gives the axis (pointing to the side
/// the dish opens towards), the best-fit circle of the rim points in that plane gives the centre;
/// the vertex is put `design_focal_length_m` below it by the design depth R²/(4f) of the rim.
/// The frame's x is the points' frame's x laid into the rim plane (its y when the axis lies within
/// about 6° of x), y completes a right-handed frame.
/// Throws `GeometryError` for fewer than 3 rim points or collinear ones, `InvalidArgumentError`
/// for an id that is not among `points`.
RTCAL_EXPORT Paraboloid AxesFromRim(const MeasuredPoints& points,
                                    const std::vector<std::string>& rim_ids,
                                    double design_focal_length_m);

/// Deviations of every point from `design` (positive towards the focus), in input order.
RTCAL_EXPORT std::vector<SurfaceDeviation> DeviationsFrom(const Paraboloid& design,
                                                          const MeasuredPoints& points);

/// The axial offset that best aligns the deviations (their median over the points not in
/// `exclude`): the vertex-height uncertainty of axes that fix the axis but not the vertex height.
RTCAL_EXPORT double VertexHeightOffset(const std::vector<SurfaceDeviation>& deviations,
                                       const MeasuredPoints& points,
                                       const std::set<std::string>& exclude = {});

/// Focal length from p = (x² + y²)/z = 4f per point in the axes' frame (Ockert's equation 19).
struct FocalZone {
  double inner_radius_m = 0;
  double outer_radius_m = 0;
  int points = 0;
  double mean_m = 0;            ///< Mean of p/4 over the zone; 0 when the zone has no points.
  double standard_error_m = 0;  ///< Of the mean (0 for fewer than two points).
};

struct FocalLengths {
  /// p/4 per point in input order; empty for points too near the vertex for p to mean anything
  /// (radius below `FocalLengthOptions::min_radius_fraction` of the largest) or excluded.
  std::vector<std::optional<double>> per_point_m;
  double mean_m = 0;
  double standard_error_m = 0;
  int points = 0;
  std::vector<FocalZone> zones;
};

/// The most focal-length zones an analysis may ask for: rings of a thousandth of the radius are
/// already finer than any survey's targets; beyond, a mistyped count only allocates.
inline constexpr int kMaxFocalZones = 1000;

struct FocalLengthOptions {
  int zones = 4;  ///< Equal-width rings from the axis to the largest radius; 1 … kMaxFocalZones.
  double min_radius_fraction = 0.2;  ///< p = r²/z is unstable near the vertex (z → 0).
  std::set<std::string> exclude;     ///< E.g. blunders.
};

RTCAL_EXPORT FocalLengths FocalLengthsFrom(const Paraboloid& axes, const MeasuredPoints& points,
                                           const FocalLengthOptions& options = {});

/// RMS figures of a set of deviations, metres.
struct SurfaceFigures {
  int points = 0;
  double rms_axial_m = 0;
  double rms_normal_m = 0;
  double rms_half_path_m = 0;
  double rms_half_path_weighted_m = 0;  ///< Weighted by the illumination taper's amplitude.
  double diameter_m = 0;                ///< 2 × largest radius.
  double diameter_over_rms = 0;         ///< D / rms_half_path_m.
};

/// RMS about zero of the deviations of the points not in `exclude`.
RTCAL_EXPORT SurfaceFigures FiguresOf(const std::vector<SurfaceDeviation>& deviations,
                                      const MeasuredPoints& points,
                                      const IlluminationTaper& taper = {},
                                      const std::set<std::string>& exclude = {});

/// Ruze (1966) gain loss for a surface of half-path RMS ε at frequency `frequency_hz`:
/// G/G₀ = exp(−(4π ε / λ)²). Returns the factor (≤ 1); in dB it is 10 log₁₀ of it.
RTCAL_EXPORT double RuzeGainFactor(double rms_half_path_m, double frequency_hz);

/// Illumination (taper) efficiency of a circular aperture of radius a with amplitude E(r):
/// η = (∫₀ᵃ E r dr)² / ((a²/2) ∫₀ᵃ E² r dr), 1 for uniform illumination. The integrals are
/// evaluated numerically (Simpson, 2,000 intervals); E is `taper.Amplitude`.
RTCAL_EXPORT double TaperEfficiency(const IlluminationTaper& taper);

/// The same loss in decibels, −10 log₁₀ G/G₀ = 10 log₁₀(e) (4π ε / λ)², finite however large.
RTCAL_EXPORT double RuzeLossDb(double rms_half_path_m, double frequency_hz);

}  // namespace rtcal::surface
