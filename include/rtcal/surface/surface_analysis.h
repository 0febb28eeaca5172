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

struct SurfaceAnalysisOptions {
  double design_focal_length_m = 0;  ///< > 0: the designed paraboloid x² + y² = 4 f z.
  ConstructionAxes construction_axes;
  ParaboloidFitOptions best_fit;    ///< Its taper weights the fit itself (default uniform).
  IlluminationTaper figures_taper;  ///< Weights of `rms_half_path_weighted_m`.
  /// Also fit and classify the general quadric, with `best_fit`'s snooping (α, level) and threads.
  bool fit_general_quadric = true;
  FocalLengthOptions focal_lengths;  ///< Blunders are added to its exclusions.
  std::vector<double> ruze_frequencies_hz;
};

struct RuzeLoss {
  double frequency_hz = 0;
  double gain_factor = 1;  ///< exp(−(4π ε/λ)²) with ε the half-path RMS of the best-fit axes
  double loss_db = 0;      ///< −10 log₁₀(gain_factor) ≥ 0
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
  AxesDeviations best_fit_axes;                     ///< B: design surface on the best-fit axes.
  std::optional<AxesDeviations> construction_axes;  ///< A.
  FocalLengths focal_lengths;                       ///< p = r²/z per point, in the best-fit axes.
  std::vector<RuzeLoss> ruze;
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
