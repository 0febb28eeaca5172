// The error map of a surface analysis: the axial deviations on the chosen axes' aperture plane.

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/surface/error_map.h"

namespace rtcal::surface {

SurfaceErrorMap ComputeSurfaceErrorMap(const std::string& name, const MeasuredPoints& points,
                                       const SurfaceAnalysis& analysis, double interval_m,
                                       bool on_construction_axes, LengthUnit display_unit) {
  SurfaceErrorMap out;
  out.construction_axes = on_construction_axes && analysis.construction_axes.has_value();
  const AxesDeviations& axes =
      out.construction_axes ? *analysis.construction_axes : analysis.best_fit_axes;
  if (axes.deviations.size() != points.size() || analysis.best_fit.points.size() != points.size()) {
    throw InvalidArgumentError(
        "surface analysis", "one deviation per analysed point",
        fmt::format("{} points, {} deviations", points.size(), axes.deviations.size()));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d dish = axes.design.ToDish(points[i].position_m);
    out.points.push_back({points[i].id, dish.x(), dish.y(), axes.deviations[i].axial_m,
                          analysis.best_fit.points[i].blunder});
  }
  ErrorMapOptions options;
  options.iso_interval_m = interval_m;
  options.coarsen_iso_interval = true;
  options.display_unit = display_unit;
  options.title = fmt::format("{}: axial deviation from design ({} axes)", name,
                              out.construction_axes ? "construction" : "best-fit");
  out.map = ComputeErrorMap(out.points, options);
  return out;
}

}  // namespace rtcal::surface
