#include "rtcal/surface/surface_analysis.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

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

/// σ of each point's deviation from the fitted surface along its normal: the point's own covariance
/// when it has one, else the fit's σ0 (which, for unit weights, is that σ in metres).
std::vector<double> NormalSigmas(const ParaboloidFit& fit, const MeasuredPoints& points) {
  std::vector<double> sigma(points.size(), fit.sigma0);
  for (size_t i = 0; i < points.size(); ++i) {
    if (const auto s = NormalSigma(fit.paraboloid, points[i])) sigma[i] = *s;
  }
  return sigma;
}

}  // namespace

std::optional<double> NormalSigma(const Paraboloid& paraboloid, const MeasuredPoint& point) {
  if (!point.covariance_m2) return std::nullopt;
  // The paraboloid's normal at the point's (x, y): ∇(z − r²/4f) = (−x/2f, −y/2f, 1).
  const Eigen::Vector3d q = paraboloid.ToDish(point.position_m);
  const double f = paraboloid.focal_length_m;
  const Eigen::Vector3d normal =
      paraboloid.data_from_dish *
      Eigen::Vector3d(-q.x() / (2 * f), -q.y() / (2 * f), 1.0).normalized();
  return std::sqrt(std::max(0.0, normal.dot(*point.covariance_m2 * normal)));
}

RuzeLoss RuzeAt(double frequency_hz, double rms_half_path_m, double taper_efficiency) {
  RuzeLoss loss;
  loss.frequency_hz = frequency_hz;
  loss.wavelength_m = kSpeedOfLight / frequency_hz;
  loss.rms_half_path_m = rms_half_path_m;
  loss.valid = rms_half_path_m <= loss.wavelength_m / (4 * kPi);
  // 10 log10(e) · (4π ε/λ)²: finite when exp() underflows.
  loss.loss_db = RuzeLossDb(rms_half_path_m, frequency_hz);
  if (loss.valid) {
    loss.gain_factor = RuzeGainFactor(rms_half_path_m, frequency_hz);
    loss.aperture_efficiency = taper_efficiency * loss.gain_factor;
  }
  return loss;
}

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
  for (const std::string& w : out.best_fit.warnings) out.warnings.push_back("best fit: " + w);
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
    out.feed = FeedPositionFrom(out.best_fit, out.construction_axes->design);
  }
  FocalLengthOptions focal = options.focal_lengths;
  focal.exclude.insert(blunders.begin(), blunders.end());
  out.focal_lengths = FocalLengthsFrom(out.best_fit.paraboloid, points, focal);
  const double f = out.best_fit.paraboloid.focal_length_m;
  const double sigma_f = out.best_fit.standard_errors[kFocalLength];
  out.focal_length_vs_design =
      CompareFocalLengths(f, sigma_f, options.design_focal_length_m, 0, options.comparison_alpha);
  if (const auto& published = options.published_focal_length) {
    out.focal_length_vs_published = CompareFocalLengths(
        f, sigma_f, published->focal_length_m, published->sigma_m, options.comparison_alpha);
  }
  RefocusedSurface& refocused = out.refocused;
  refocused.deviations.reserve(points.size());
  for (const auto& p : out.best_fit.points) refocused.deviations.push_back(p.deviation);
  refocused.sigma_m = NormalSigmas(out.best_fit, points);
  refocused.figures = FiguresOf(refocused.deviations, points, taper, blunders);
  refocused.taper_efficiency = TaperEfficiency(taper);
  for (double frequency : options.ruze_frequencies_hz) {
    out.ruze.push_back(
        RuzeAt(frequency, refocused.figures.rms_half_path_m, refocused.taper_efficiency));
  }
  if (options.panels && !out.cancelled) {
    out.panels = AnalysePanels(out, points, *options.panels, blunders, options.ruze_frequencies_hz);
  }
  return out;
}

}  // namespace rtcal::surface
