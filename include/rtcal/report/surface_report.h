#pragma once

/// \file
/// The surface part of every report that analyses a reflector: built once here for the project
/// report (`rtcal_ba PROJECT`) and for the surface job's (`rtcal_ba surface`).
///
/// Files, written atomically by the caller's `WriteFiles`:
/// - `deviations.csv` — per point, in the output unit, with `#` comment lines stating the frame,
///   unit and sign: the axial deviation from the design, the refocused (normal) deviation from
///   the best-fit paraboloid, its σ, the best fit's test value and whether it was set aside;
/// - `error-map.svg`, `.png` — the axial deviations from the design (surface::ComputeSurfaceErrorMap);
/// - `error-map-refocused.svg`, `.png` — the normal deviations from the best-fit paraboloid
///   (surface::ComputeRefocusedErrorMap);
/// - with panels: `panel-corrections.csv`, `panel-fits.csv`, `panel-map.svg`
///   (report/panel_files.h).
///
/// Sections: "Reflector surface" with the focal length against the design and a published value,
/// what to do with the feed, the RMS of the refocused surface and of the design on both axes,
/// Ruze's gain and aperture efficiency where the formula holds, the fit's σ0 said for what it is,
/// every warning of the analysis, both maps and the per-point table; "Panels and adjusters"
/// when the analysis has panels.
///
/// `rtcal_ba surface` writes, in one directory: `surface.json` (schema `rtcal.surface/1`,
/// io::SurfaceResultsJson, docs/surface-results.md), `report.md`, `report.html` and the files
/// above (`WriteSurfaceResults`).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/io/surface_results.h"
#include "rtcal/report/document.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::report {

/// What the surface part of a report is made from.
struct SurfaceReportInput {
  std::string name;              ///< Of the reflector or job, in the maps' titles.
  const MeasuredPoints& points;  ///< The analysed points, parallel to the analysis' results.
  const surface::SurfaceAnalysis& analysis;
  const surface::SurfaceAnalysisOptions& options;  ///< That the analysis ran with.
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;  ///< Of the design map (when axes A exist).
  LengthUnit unit = LengthUnit::kMillimetres;  ///< Of the tables, CSV and maps.
  /// Show the analysis' warnings in the section (false where the report lists every stage's
  /// warnings already, as the project report's summary does).
  bool show_warnings = true;
};

struct SurfaceReport {
  std::vector<OutputFile> files;  ///< deviations.csv and the two maps (SVG and PNG each).
  std::vector<Section> sections;  ///< For the report's Document, in order.
};

/// Builds the files and sections. Throws what the maps' computation throws (too few points for a
/// map: `GeometryError`), and `InvalidArgumentError` when `points` and the analysis differ in
/// length.
RTCAL_EXPORT SurfaceReport MakeSurfaceReport(const SurfaceReportInput& input);

/// deviations.csv alone (see above); `on_construction_axes` picks the design deviations' axes.
RTCAL_EXPORT std::string SurfaceDeviationsCsv(const MeasuredPoints& points,
                                              const surface::SurfaceAnalysis& analysis,
                                              bool on_construction_axes, LengthUnit unit);

/// Writes surface.json, report.md, report.html and the files of `MakeSurfaceReport` into
/// `directory` (created if missing), each atomically, with the job's interval, axes and output
/// unit. Returns the paths written. Throws what `MakeSurfaceReport` throws, and `OutputError`
/// when a file cannot be written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteSurfaceResults(
    const std::filesystem::path& directory, const io::SurfaceJob& job, const MeasuredPoints& points,
    const surface::SurfaceAnalysis& analysis, const std::optional<io::PaperModeResult>& paper);

}  // namespace rtcal::report
