#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "rtcal/core/units.h"
#include "rtcal/io/points_file.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/io/surface_results.h"
#include "rtcal/report/surface_report.h"
#include "rtcal/surface/surface_analysis.h"

#include "commands.h"

namespace rtcal::app {
namespace {

int RunSurface(const JobArguments& args) {
  io::SurfaceJob job = io::ReadSurfaceJob(args.input);
  if (!args.output.empty()) job.output_directory = args.output;
  const OutputPolicy policy{args.force, {args.input, job.points_file}};
  CheckOutputDirectory(job.output_directory, policy);  // before the work, not after it
  const io::SurfaceJobPoints read = io::ReadSurfaceJobPoints(job);
  const io::PointsTable& table = read.table;
  const MeasuredPoints& points = read.points;

  const Reporter reporter = StderrReporter(args.quiet);
  if (!args.quiet) {
    fmt::print(std::cerr, "rtcal_ba surface: {} ({} points from {})\n", job.name, points.size(),
               job.points_file.string());
  }
  const surface::SurfaceAnalysis analysis = surface::AnalyseSurface(points, job.analysis, reporter);
  std::optional<io::PaperModeResult> paper;
  if (job.paper_mode) paper = io::RunPaperMode(table);
  const auto written = WriteOutput(job.output_directory, policy, [&](const auto& temporary) {
    return report::WriteSurfaceResults(temporary, job, points, analysis, paper);
  });

  const LengthUnit unit = job.output_unit;
  fmt::print("{}\n", job.name);
  PrintSurfaceSummary(analysis, job.analysis, unit);
  if (analysis.quadric) {
    const auto& c = analysis.quadric->classification;
    std::vector<std::string> consistent;
    for (auto type : c.consistent_types) consistent.emplace_back(surface::QuadricTypeName(type));
    fmt::print("  general quadric         {}{}\n", surface::QuadricTypeName(c.type),
               c.Ambiguous()
                   ? fmt::format(" (the shape cannot rule out: {})", fmt::join(consistent, ", "))
                   : "");
  }
  for (const auto& w : analysis.warnings) fmt::print("  warning: {}\n", w);
  for (const auto& path : written) fmt::print("  wrote {}\n", path.string());
  return kExitSuccess;
}

}  // namespace

void AddSurfaceCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<JobArguments>();
  CLI::App* command = app.add_subcommand(
      "surface", "Fit and analyse a measured reflector surface described by a job file (YAML)");
  AddJobArguments(command, *args, "job", "surface job file (schema: rtcal/io/surface_job.h)",
                  "output directory (default: the job's output.directory)");
  command->callback([args, &run] { run = [args] { return RunSurface(*args); }; });
}

}  // namespace rtcal::app
