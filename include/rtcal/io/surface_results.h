#pragma once

/// \file
/// The data of a surface analysis' outputs: `surface.json` — everything, SI units (metres,
/// radians, hertz), schema `rtcal.surface/1` (documented in docs/surface-results.md) — and the
/// 1959 paper's computation. report::WriteSurfaceResults (rtcal/report/surface_report.h) writes
/// it with the error map and the deviations.

#include <optional>
#include <string>

#include "rtcal/core/measured_point.h"
#include "rtcal/export.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/surface/paper_quadric.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::io {

/// The 1959 computation run on the points file's own numbers (its unit and frame).
struct PaperModeResult {
  LengthUnit unit = LengthUnit::kMillimetres;  ///< Of the file's numbers.
  surface::PaperQuadricFit fit;
  std::optional<surface::PaperStandardPosition> standard_position;  ///< None if it failed.
  std::string failure;  ///< Why the standard position could not be formed.
};

/// Runs the paper's computation on the table's raw numbers; never throws for a degenerate
/// reduction (the failure is recorded instead), only for a failed fit.
RTCAL_EXPORT PaperModeResult RunPaperMode(const PointsTable& table);

/// The analysis part of schema rtcal.surface/1 (docs/surface-results.md) as the text of one JSON
/// object: the keys `paraboloid`, `quadric`, `blunders`, `focal_length`, `axes`, `ruze`, `panels`
/// (null without a panel analysis; docs/panels.md) and `points`, SI units; `points` are the
/// analysed points, parallel to the analysis' per-point results. The project report embeds it in
/// results.json. Throws `InvalidArgumentError` when `points` and the analysis disagree in length.
RTCAL_EXPORT std::string SurfaceAnalysisJson(const MeasuredPoints& points,
                                             const surface::SurfaceAnalysis& analysis);

/// The JSON document (schema rtcal.surface/1).
RTCAL_EXPORT std::string SurfaceResultsJson(const SurfaceJob& job, const MeasuredPoints& points,
                                            const surface::SurfaceAnalysis& analysis,
                                            const std::optional<PaperModeResult>& paper);

}  // namespace rtcal::io
