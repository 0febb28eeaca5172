#pragma once

/// \file
/// The outputs of a surface analysis, written atomically into one directory:
///
/// - `surface.json` — everything, SI units (metres, radians, hertz), schema `rtcal.surface/1`
///   (documented in docs/surface-results.md);
/// - `deviations.csv` — per point, in the job's output unit;
/// - `error-map.svg`, `error-map.png` — the contour map of the axial deviations.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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

/// The JSON document (schema rtcal.surface/1).
RTCAL_EXPORT std::string SurfaceResultsJson(const SurfaceJob& job, const MeasuredPoints& points,
                                            const surface::SurfaceAnalysis& analysis,
                                            const std::optional<PaperModeResult>& paper);

/// Writes surface.json, deviations.csv, error-map.svg and error-map.png into `directory`
/// (created if missing), each atomically. Returns the paths written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteSurfaceResults(
    const std::filesystem::path& directory, const SurfaceJob& job, const MeasuredPoints& points,
    const surface::SurfaceAnalysis& analysis, const std::optional<PaperModeResult>& paper);

}  // namespace rtcal::io
