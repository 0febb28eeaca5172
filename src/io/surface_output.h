#pragma once

// Private: the part of the surface outputs that both `rtcal_ba surface` (surface_results.cc)
// and the project report's results.json (src/report/) write — the analysis part of the surface
// JSON. nlohmann::json stays out of the public headers.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rtcal/core/measured_point.h"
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

}  // namespace rtcal::io::detail
