#include "rtcal/report/surface_report.h"

#include "rtcal/report/document.h"
#include "rtcal/report/error_map_figure.h"
#include "rtcal/report/panel_files.h"
#include "rtcal/surface/error_map.h"

namespace rtcal::report {

std::vector<std::filesystem::path> WriteSurfaceResults(
    const std::filesystem::path& directory, const io::SurfaceJob& job, const MeasuredPoints& points,
    const surface::SurfaceAnalysis& analysis, const std::optional<io::PaperModeResult>& paper) {
  const surface::SurfaceErrorMap error_map =
      surface::ComputeSurfaceErrorMap(job.name, points, analysis, job.error_map_interval_m,
                                      job.error_map_on_construction_axes, job.output_unit);
  std::vector<OutputFile> files{
      {"surface.json", io::SurfaceResultsJson(job, points, analysis, paper)}};
  const std::vector<OutputFile> map_files = ErrorMapFiles(error_map.map, job.output_unit);
  files.insert(files.end(), map_files.begin(), map_files.end());
  if (analysis.panels) {
    for (OutputFile& file : PanelFiles(*analysis.panels, job.name))
      files.push_back(std::move(file));
  }
  return WriteFiles(directory, files);
}

}  // namespace rtcal::report
