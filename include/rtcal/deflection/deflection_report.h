#pragma once

/// \file
/// The deflection report: Markdown tables and SVG plots of a `DeflectionAnalysis`, each file
/// written atomically into one folder:
///   - `report.md`: the epochs (σ0, χ², precision, time and simultaneity), the datum, the plug
///     heights, the congruence of the control, every point's displacement with its test, the time
///     series and the simultaneity's effect;
///   - `displacements-<epoch>.svg`: plan view over the model outline, horizontal displacements as
///     exaggerated arrows and vertical ones as circles (scales stated on the plot);
///   - `deflection-curve.svg`: d_z along the span for every static epoch, ±1σ error bars, the
///     mean of each span station joined;
///   - `time-series.svg`: d_z of the series points against time (dynamic epochs only);
///   - `displacements.csv`: epoch, point, displacement and standard errors (mm), test values.
/// Lengths in the report: displacements in mm, positions in the model's unit (`ModelGeometry`).
/// The files are built with report's document and chart toolkit and written by report.

#include <filesystem>
#include <string>
#include <vector>

#include "rtcal/deflection/deflection_analysis.h"
#include "rtcal/export.h"
#include "rtcal/report/document.h"

namespace rtcal::deflection {

/// The files above (names and contents), in the order written.
RTCAL_EXPORT std::vector<report::OutputFile> DeflectionReportFiles(
    const DeflectionAnalysis& analysis);

/// Writes the files above into `directory` (created when missing) and returns their names.
/// Throws `InputError` when the directory or a file cannot be written.
RTCAL_EXPORT std::vector<std::string> WriteDeflectionReport(const DeflectionAnalysis& analysis,
                                                            const std::filesystem::path& directory);

}  // namespace rtcal::deflection
