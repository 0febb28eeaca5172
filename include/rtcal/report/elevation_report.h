#pragma once

/// \file
/// The elevation-series report: the surveys' best-fit paraboloids in the reference axes, the
/// family fitted across elevations and the refocused RMS (rtcal/surface/elevation_series.h), as
/// files in one folder, each written atomically:
///   - `report.md`, `report.html`: the surveys, the family's coefficients with σ, its χ²/σ0, the
///     predictions at every 15°, the RMS model and the plots (one `report::Document`);
///   - `elevation.json`: everything, SI (metres, radians), with the covariances;
///   - `elevation.csv`: one row per survey (mm, arcsec, degrees; header comments state the frame,
///     units and signs);
///   - `focal-length.svg`, `vertex.svg` (axial, lateral), `tilt.svg`, `rms.svg`: against elevation,
///     ±1σ error bars, the fitted family curve with its ±1σ band.
/// Quantities in the report, the CSV and the plots: lengths in mm, tilts in arcsec, elevations in
/// degrees; the focal length is plotted as its change from the family's value at the rigging
/// elevation.

#include <filesystem>
#include <vector>

#include "rtcal/export.h"
#include "rtcal/io/elevation_series_file.h"
#include "rtcal/report/document.h"
#include "rtcal/surface/elevation_series.h"

namespace rtcal::report {

/// The files above (names and contents), in the order written. `file` gives the name and the
/// surveys' sources.
RTCAL_EXPORT std::vector<OutputFile> ElevationReportFiles(const io::ElevationSeriesFile& file,
                                                          const surface::ElevationSeries& series);

/// Writes them into `directory` (created when missing; other files left alone) and returns the
/// paths written. Throws `OutputError` naming what cannot be written; files written before it
/// stay as they were.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteElevationReport(
    const io::ElevationSeriesFile& file, const surface::ElevationSeries& series,
    const std::filesystem::path& directory);

}  // namespace rtcal::report
