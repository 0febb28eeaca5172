#pragma once

/// \file
/// The outputs of `rtcal_ba surface`, written atomically into one directory:
///
/// - `surface.json` — everything, SI units, schema `rtcal.surface/1` (io::SurfaceResultsJson,
///   docs/surface-results.md);
/// - `deviations.csv` — per point, in the job's output unit;
/// - `error-map.svg`, `error-map.png` — the contour map of the axial deviations
///   (surface::ComputeSurfaceErrorMap, drawn by report/error_map_figure.h);
/// - with panels: `panel-corrections.csv`, `panel-fits.csv`, `panel-map.svg`
///   (report/panel_files.h).

#include <filesystem>
#include <optional>
#include <vector>

#include "rtcal/core/measured_point.h"
#include "rtcal/export.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/io/surface_results.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::report {

/// Writes the files above into `directory` (created if missing), each atomically, the map with
/// the job's interval, axes and output unit. Returns the paths written. Throws what the map's
/// computation throws, and `InputError` when a file cannot be written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteSurfaceResults(
    const std::filesystem::path& directory, const io::SurfaceJob& job, const MeasuredPoints& points,
    const surface::SurfaceAnalysis& analysis, const std::optional<io::PaperModeResult>& paper);

}  // namespace rtcal::report
