#include "rtcal/surface/surface_analysis.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::surface {
namespace {

AxesDeviations DeviationsFor(Paraboloid axes, const MeasuredPoints& points, double focal_m,
                             bool estimate_vertex_height, const IlluminationTaper& taper,
                             const std::set<std::string>& blunders) {
  AxesDeviations out;
  axes.focal_length_m = focal_m;
  out.deviations = DeviationsFrom(axes, points);
  if (estimate_vertex_height) {
    out.vertex_height_offset_m = VertexHeightOffset(out.deviations, points, blunders);
    axes.vertex_m += out.vertex_height_offset_m * axes.Axis();
    out.deviations = DeviationsFrom(axes, points);
  }
  out.design = axes;
  out.figures = FiguresOf(out.deviations, points, taper, blunders);
  return out;
}

}  // namespace

SurfaceAnalysis AnalyseSurface(const MeasuredPoints& points, const SurfaceAnalysisOptions& options,
                               const Reporter& reporter) {
  if (!(options.design_focal_length_m > 0)) {
    throw InvalidArgumentError("design focal length", "> 0 m",
                               fmt::format("{} m", options.design_focal_length_m));
  }
  options.figures_taper.Validate();
  SurfaceAnalysis out;
  reporter.Log(LogLevel::kInfo, fmt::format("paraboloid fit of {} points", points.size()));
  out.best_fit = FitParaboloid(points, options.best_fit, reporter);
  const std::set<std::string> blunders(out.best_fit.blunders.begin(), out.best_fit.blunders.end());
  out.cancelled = out.best_fit.cancelled;
  if (options.fit_general_quadric && !out.cancelled) {
    reporter.Log(LogLevel::kInfo, "general quadric fit");
    QuadricFitOptions quadric;
    // The job's snooping, as for the paraboloid.
    quadric.snooping_alpha = options.best_fit.snooping_alpha;
    quadric.snooping_level = options.best_fit.snooping_level;
    quadric.num_threads = options.best_fit.num_threads;
    out.quadric = FitQuadric(points, quadric, reporter);
    out.cancelled = out.quadric->cancelled;
  }
  const IlluminationTaper& taper = options.figures_taper;
  // B: the best-fit vertex and axis, with the design focal length; the vertex height is the fit's.
  out.best_fit_axes = DeviationsFor(out.best_fit.paraboloid, points, options.design_focal_length_m,
                                    false, taper, blunders);
  const ConstructionAxes& a = options.construction_axes;
  if (a.kind != ConstructionAxes::Kind::kNone) {
    const Paraboloid axes = a.kind == ConstructionAxes::Kind::kGiven
                                ? a.given
                                : AxesFromRim(points, a.rim_ids, options.design_focal_length_m);
    out.construction_axes = DeviationsFor(axes, points, options.design_focal_length_m,
                                          a.estimate_vertex_height, taper, blunders);
  }
  FocalLengthOptions focal = options.focal_lengths;
  focal.exclude.insert(blunders.begin(), blunders.end());
  out.focal_lengths = FocalLengthsFrom(out.best_fit.paraboloid, points, focal);
  for (double frequency : options.ruze_frequencies_hz) {
    RuzeLoss loss;
    loss.frequency_hz = frequency;
    loss.gain_factor = RuzeGainFactor(out.best_fit_axes.figures.rms_half_path_m, frequency);
    // 10 log10(e) · (4π ε/λ)²: the same as −10 log10(gain) but finite when exp() underflows.
    loss.loss_db = RuzeLossDb(out.best_fit_axes.figures.rms_half_path_m, frequency);
    out.ruze.push_back(loss);
  }
  return out;
}

}  // namespace rtcal::surface
