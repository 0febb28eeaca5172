#include "rtcal/pipeline/run_elevation_series.h"

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/pipeline/run_project.h"

namespace rtcal::pipeline {

surface::ElevationSurvey AnalyseSeriesSurvey(const io::ElevationSeriesEntry& entry,
                                             const Reporter& reporter) {
  surface::ElevationSurvey survey;
  survey.id = entry.id;
  survey.elevation_rad = entry.elevation_rad;
  bool cancelled = false;
  if (entry.surface_job) {
    io::SurfaceJob job = *entry.surface_job;
    const io::SurfaceJobPoints read = io::ReadSurfaceJobPoints(job);
    survey.analysis = surface::AnalyseSurface(read.points, job.analysis, reporter);
    cancelled = survey.analysis.cancelled;
  } else {
    ProjectRun run = RunProject(*entry.project, reporter);
    cancelled = run.cancelled || !run.surface;
    if (run.surface) survey.analysis = std::move(run.surface->analysis);
  }
  if (cancelled) {
    // A cancelled fit is not a survey of the series: it would enter the family as if complete.
    throw SolveError(fmt::format("survey '{}' ({}): cancelled before its surface analysis ended",
                                 entry.id, entry.path.string()));
  }
  return survey;
}

ElevationSeriesRun RunElevationSeries(const io::ElevationSeriesFile& file, const Reporter& reporter,
                                      const SurveyDone& done) {
  ElevationSeriesRun run;
  for (std::size_t i = 0; i < file.surveys.size(); ++i) {
    run.surveys.push_back(AnalyseSeriesSurvey(file.surveys[i], reporter));
    if (done) done(i, run.surveys.back());
  }
  run.series = surface::AnalyseElevationSeries(run.surveys, file.options);
  return run;
}

}  // namespace rtcal::pipeline
