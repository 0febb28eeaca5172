// The error maps of a surface analysis: the axial deviations from the design on the chosen axes'
// aperture plane, and the normal deviations from the best-fit paraboloid on its own.

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/surface/error_map.h"

namespace rtcal::surface {
namespace {

void CheckSizes(const MeasuredPoints& points, const SurfaceAnalysis& analysis,
                const AxesDeviations& axes) {
  if (axes.deviations.size() != points.size() || analysis.best_fit.points.size() != points.size() ||
      analysis.refocused.deviations.size() != points.size()) {
    throw InvalidArgumentError(
        "surface analysis", "one deviation per analysed point",
        fmt::format("{} points, {} deviations", points.size(), axes.deviations.size()));
  }
}

ErrorMap Map(const std::vector<ErrorMapPoint>& points, double interval_m, LengthUnit unit,
             std::string title) {
  ErrorMapOptions options;
  options.iso_interval_m = interval_m;
  options.coarsen_iso_interval = true;
  options.display_unit = unit;
  options.title = std::move(title);
  return ComputeErrorMap(points, options);
}

}  // namespace

SurfaceErrorMap ComputeSurfaceErrorMap(const std::string& name, const MeasuredPoints& points,
                                       const SurfaceAnalysis& analysis, double interval_m,
                                       bool on_construction_axes, LengthUnit display_unit) {
  SurfaceErrorMap out;
  out.construction_axes = on_construction_axes && analysis.construction_axes.has_value();
  const AxesDeviations& axes =
      out.construction_axes ? *analysis.construction_axes : analysis.best_fit_axes;
  CheckSizes(points, analysis, axes);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d dish = axes.design.ToDish(points[i].position_m);
    out.points.push_back({points[i].id, dish.x(), dish.y(), axes.deviations[i].axial_m,
                          analysis.best_fit.points[i].blunder});
  }
  out.map = Map(out.points, interval_m, display_unit,
                fmt::format("{}: axial deviation from design ({} axes), + towards focus", name,
                            out.construction_axes ? "construction" : "best-fit"));
  return out;
}

SurfaceErrorMap ComputeRefocusedErrorMap(const std::string& name, const MeasuredPoints& points,
                                         const SurfaceAnalysis& analysis, double interval_m,
                                         LengthUnit display_unit) {
  CheckSizes(points, analysis, analysis.best_fit_axes);
  SurfaceErrorMap out;
  const Paraboloid& axes = analysis.best_fit.paraboloid;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d dish = axes.ToDish(points[i].position_m);
    out.points.push_back({points[i].id, dish.x(), dish.y(),
                          analysis.refocused.deviations[i].normal_m,
                          analysis.best_fit.points[i].blunder});
  }
  out.map =
      Map(out.points, interval_m, display_unit,
          fmt::format("{}: normal deviation from the best-fit paraboloid, + towards focus", name));
  return out;
}

}  // namespace rtcal::surface
