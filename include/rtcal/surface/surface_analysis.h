#pragma once

/// \file
/// The whole surface analysis of one measured reflector, as `rtcal_ba surface` runs it: the
/// paraboloid-constrained best fit (axes B) with data snooping, optionally the general quadric,
/// deviations from the design for axes A (construction axes) and B, focal length by zones, RMS
/// figures and Ruze gain loss.

#include <optional>
#include <string>
#include <vector>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/surface/analysis.h"
#include "rtcal/surface/feed.h"
#include "rtcal/surface/panels.h"
#include "rtcal/surface/paraboloid.h"
#include "rtcal/surface/quadric_fit.h"

namespace rtcal::surface {

/// How the construction axes (Ockert's definition A) are obtained.
struct ConstructionAxes {
  enum class Kind {
    kNone,   ///< Only the best-fit axes (B) are used.
    kGiven,  ///< As given: the model was levelled in the instrument (`given` holds them).
    kRim,    ///< From the best-fit plane and circle of the rim points.
  };
  Kind kind = Kind::kNone;
  Paraboloid given;                  ///< For kGiven; its focal length is ignored (design used).
  std::vector<std::string> rim_ids;  ///< For kRim.
  /// Estimate the vertex height along the axis (median axial deviation) instead of trusting it.
  bool estimate_vertex_height = true;
};

/// A published focal length to compare the fit with (Ockert's 17.70 ± 0.02 ft); never used by
/// the fits.
struct PublishedFocalLength {
  double focal_length_m = 0;
  double sigma_m = 0;  ///< 0: given without a standard error.
  std::string source;  ///< Where it comes from, for the report.
};

struct SurfaceAnalysisOptions {
  double design_focal_length_m = 0;  ///< > 0: the designed paraboloid x² + y² = 4 f z.
  ConstructionAxes construction_axes;
  ParaboloidFitOptions best_fit;    ///< Its taper weights the fit itself (default uniform).
  IlluminationTaper figures_taper;  ///< Weights of `rms_half_path_weighted_m`.
  /// Also fit and classify the general quadric, with `best_fit`'s snooping (α, level) and threads.
  bool fit_general_quadric = true;
  FocalLengthOptions focal_lengths;  ///< Blunders are added to its exclusions.
  std::vector<double> ruze_frequencies_hz;
  std::optional<PublishedFocalLength> published_focal_length;
  /// Significance of the focal-length consistency verdicts (two-sided normal test).
  double comparison_alpha = 0.05;
  /// Panel settings (surface/panels.h), after the best fit, its blunders left out.
  std::optional<PanelOptions> panels;
};

/// Ruze (1966) at one frequency, from the half-path RMS ε of the refocused surface (the deviations
/// from the best-fit paraboloid: what remains once the feed sits at the best-fit focus).
///
/// The formula G/G₀ = exp(−(4π ε/λ)²) is Ruze's small-error result; `valid` says whether it holds
/// here, ε ≤ λ/(4π) (a loss of at most 4.34 dB: the frequency of the dish's greatest gain). Above
/// it the gain factor and efficiency are not figures of anything and are left 0 (the loss in dB is
/// still computed, for the record).
struct RuzeLoss {
  double frequency_hz = 0;
  double wavelength_m = 0;
  double rms_half_path_m = 0;  ///< ε used.
  bool valid = false;          ///< ε ≤ λ/(4π).
  double gain_factor = 0;      ///< exp(−(4π ε/λ)²) when valid, else 0.
  double loss_db = 0;          ///< 10 log₁₀(e) (4π ε/λ)² ≥ 0.
  /// Aperture efficiency from the surface and the illumination taper: η_taper · G/G₀ when valid,
  /// else 0. Spillover, blockage and feed losses are not known here and not included.
  double aperture_efficiency = 0;
};

/// Ruze at `frequency_hz` for a half-path RMS ε with an illumination of `taper_efficiency`: the
/// formula's validity, gain and efficiency as `RuzeLoss` says. Throws as `RuzeLossDb`.
RTCAL_EXPORT RuzeLoss RuzeAt(double frequency_hz, double rms_half_path_m,
                             double taper_efficiency = 1.0);

/// The standard error of `point`'s deviation from `paraboloid` along the surface normal at the
/// point's (x, y), from its covariance; none without one.
RTCAL_EXPORT std::optional<double> NormalSigma(const Paraboloid& paraboloid,
                                               const MeasuredPoint& point);

/// What is left of the surface about the best-fit paraboloid itself (focal length, vertex and
/// axis all as fitted): the errors no feed position can take out, the figure that sets the gain.
struct RefocusedSurface {
  std::vector<SurfaceDeviation> deviations;  ///< Per point, input order (the best fit's own).
  /// Standard error of each point's normal deviation, metres: from the point's covariance along
  /// the surface normal when it carries one, else the fit's σ0 (unit weights: one σ for all).
  std::vector<double> sigma_m;
  SurfaceFigures figures;       ///< Blunders excluded.
  double taper_efficiency = 1;  ///< Illumination efficiency of `figures_taper` (1 when uniform).
};

/// Deviations from the design surface for one choice of axes.
struct AxesDeviations {
  Paraboloid design;                         ///< The axes with the design focal length.
  double vertex_height_offset_m = 0;         ///< Applied (0 unless estimated).
  std::vector<SurfaceDeviation> deviations;  ///< Per point, input order.
  SurfaceFigures figures;                    ///< Blunders excluded.
};

struct SurfaceAnalysis {
  ParaboloidFit best_fit;  ///< Axes B, focal length free unless held.
  std::optional<QuadricFit> quadric;
  /// Deviations from the best-fit paraboloid (the refocused surface) and their RMS.
  RefocusedSurface refocused;
  /// B: the design surface (design focal length) on the best-fit vertex and axis. Its RMS holds the
  /// focus error of the design f on the fitted vertex, so it can exceed A's, whose vertex height is
  /// estimated for the design f.
  AxesDeviations best_fit_axes;
  std::optional<AxesDeviations> construction_axes;  ///< A.
  /// The best fit against the construction axes (with their estimated vertex height and the design
  /// focal length): vertex shift, axis tilt and where the feed goes. Only with axes A.
  std::optional<FeedPosition> feed;
  FocalLengths focal_lengths;  ///< p = r²/z per point, in the best-fit axes.
  /// The best-fit focal length against the design (σ the fit's) and against the published value
  /// (σ combined), with their verdicts at `comparison_alpha`.
  FocalLengthComparison focal_length_vs_design;
  std::optional<FocalLengthComparison> focal_length_vs_published;
  std::vector<RuzeLoss> ruze;  ///< From `refocused`.
  /// Every warning of the analysis' stages, each saying which ("best fit: vertex_x and tilt_y are
  /// correlated …"), for the report and the summary on stdout.
  std::vector<std::string> warnings;
  std::optional<PanelAnalysis> panels;  ///< When `options.panels` asks for them.
  /// The progress callback asked to stop: the fits hold the round they reached (their own
  /// `cancelled` says which), and the general quadric is not fitted after a cancelled best fit.
  bool cancelled = false;
};

/// Runs the analysis. Throws what the fits throw, and `InvalidArgumentError` for a non-positive
/// design focal length.
RTCAL_EXPORT SurfaceAnalysis AnalyseSurface(const MeasuredPoints& points,
                                            const SurfaceAnalysisOptions& options,
                                            const Reporter& reporter = {});

}  // namespace rtcal::surface
