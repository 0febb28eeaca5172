#pragma once

// Private: the pieces of the surface outputs that both `rtcal_ba surface` (surface_results.cc)
// and the project report (src/report/) write — the analysis part of the surface JSON and the
// error map of the axial deviations. nlohmann::json stays out of the public headers.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/error_map.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::io::detail {

nlohmann::json JsonVector(const Eigen::Vector3d& v);
/// Rows of arrays.
nlohmann::json JsonMatrix(const Eigen::MatrixXd& m);

/// The analysis part of schema rtcal.surface/1 (docs/surface-results.md): the keys `paraboloid`,
/// `quadric`, `blunders`, `focal_length`, `axes`, `ruze` and `points`, SI units. `points` are the
/// analysed points, parallel to the analysis' per-point results.
nlohmann::json SurfaceAnalysisJson(const MeasuredPoints& points,
                                   const surface::SurfaceAnalysis& analysis);

/// The error map of the axial deviations from the design, over the aperture plane of the chosen
/// axes (construction axes when asked for and present, else the best-fit axes); data-snooping
/// blunders of the paraboloid fit are flagged.
struct SurfaceErrorMap {
  std::vector<surface::ErrorMapPoint> points;
  surface::ErrorMap map;
  bool construction_axes = false;  ///< Which axes the map is drawn on.
};

/// Throws what `surface::ComputeErrorMap` throws (e.g. `GeometryError` for fewer than 3 usable
/// points), and `InvalidArgumentError` when `points` and the analysis differ in length.
SurfaceErrorMap ComputeSurfaceErrorMap(const std::string& name, const MeasuredPoints& points,
                                       const surface::SurfaceAnalysis& analysis, double interval_m,
                                       bool on_construction_axes, LengthUnit display_unit);

}  // namespace rtcal::io::detail
