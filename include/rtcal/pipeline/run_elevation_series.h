#pragma once

/// \file
/// An elevation series run end to end: each survey's surface analysis — a surface job's points
/// read and analysed (`surface::AnalyseSurface`), or a project run through the bundle adjustment
/// (`RunProject`) to its surface stage — then the series analysis across elevations
/// (rtcal/surface/elevation_series.h). Writing the outputs is the report module's job
/// (rtcal/report/elevation_report.h).
///
///     const io::ElevationSeriesFile file = io::ReadElevationSeriesFile("series.yaml");
///     const pipeline::ElevationSeriesRun run = pipeline::RunElevationSeries(file, reporter);
///     run.series.family.coefficients(surface::kFocalLength, 1);   // df per (sin ε − sin ε_r)

#include <functional>
#include <vector>

#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/io/elevation_series_file.h"
#include "rtcal/surface/elevation_series.h"

namespace rtcal::pipeline {

struct ElevationSeriesRun {
  std::vector<surface::ElevationSurvey> surveys;  ///< In the file's order.
  surface::ElevationSeries series;
};

/// Called after each survey's analysis, with its index in the file and the survey.
using SurveyDone = std::function<void(std::size_t, const surface::ElevationSurvey&)>;

/// The surface analysis of one survey of the file. Throws what reading the points,
/// `AnalyseSurface` and `RunProject` throw; `SolveError` when the reporter cancelled it.
RTCAL_EXPORT surface::ElevationSurvey AnalyseSeriesSurvey(const io::ElevationSeriesEntry& entry,
                                                          const Reporter& reporter = {});

/// Every survey, then the series. Throws what `AnalyseSeriesSurvey` and
/// `surface::AnalyseElevationSeries` throw.
RTCAL_EXPORT ElevationSeriesRun RunElevationSeries(const io::ElevationSeriesFile& file,
                                                   const Reporter& reporter = {},
                                                   const SurveyDone& done = {});

}  // namespace rtcal::pipeline
