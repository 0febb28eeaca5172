#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "rtcal/core/output_directory.h"
#include "rtcal/core/units.h"
#include "rtcal/io/colmap_project.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/document.h"
#include "rtcal/report/project_report.h"

#include "commands.h"

namespace rtcal::app {
namespace {

struct ProjectArguments : JobArguments {  // the input: the project file
  std::vector<std::string> exports;       // added to the project's output.exports
};

void PrintSummary(const io::Project& project, const pipeline::ProjectRun& run) {
  const auto& a = run.adjustment;
  const auto& s = a.statistics;
  const LengthUnit unit = project.output_unit;
  fmt::print("{}\n", project.name);
  fmt::print("  datum                   {}\n", a.datum);
  fmt::print("  sigma0                  {:.3f}  (chi-square {:.1f} in [{:.1f}, {:.1f}]: {})\n",
             s.sigma0, s.chi_square, s.chi_square_lower, s.chi_square_upper,
             s.chi_square_passed ? "passed" : "REJECTED");
  fmt::print("  observations            {} (redundancy {}), {} points, {} images\n", s.observations,
             s.redundancy, a.points.size(), a.images.size());
  fmt::print("  blunders removed        {}\n", a.removed.size());
  for (const auto& r : a.removed)
    fmt::print("    {} (w = {:.1f})\n", r.description, r.standardised);
  fmt::print("  RMS point sigma         {} per coordinate, {} 3-D\n",
             ShowLength(s.rms_point_sigma_m, unit, 2),
             ShowLength(s.rms_point_sigma_m * std::sqrt(3.0), unit, 2));
  fmt::print("  relative precision      {} per coordinate, {} 3-D (object size {:.3f} m)\n",
             report::OneIn(s.relative_precision),
             report::OneIn(s.relative_precision / std::sqrt(3.0)), s.object_size_m);
  if (run.surface) {
    const surface::SurfaceAnalysisOptions options =
        project.surface ? project.surface->analysis : surface::SurfaceAnalysisOptions{};
    PrintSurfaceSummary(run.surface->analysis, options, unit);
  }
  for (const auto& w : run.warnings) fmt::print("  warning: {}\n", w);
}

int RunProjectCommand(const ProjectArguments& args) {
  io::Project project = io::ReadProject(args.input);
  for (const std::string& name : args.exports) *project.exports.Named(name) = true;
  if (project.exports.colmap) {
    if (const std::string why = io::ColmapExportRefusal(project); !why.empty()) {
      throw InputError("--export colmap: " + why, {args.input, 0, 0, "--export"});
    }
  }
  const std::filesystem::path output =
      args.output.empty() ? project.output_directory : std::filesystem::path(args.output);
  // Refuse before the work, not after it.
  CheckOutputDirectory(output, {args.force, io::ProjectInputFiles(project)});
  // The pipeline logs each of its stages ("stage 2/4: …"); its "project" progress repeats them.
  const Reporter reporter = StderrReporter(args.quiet, "project");
  if (!args.quiet) {
    fmt::print(std::cerr, "rtcal_ba: {} ({} cameras, {} images)\n", project.name,
               project.cameras.size(), project.images.size());
  }
  const pipeline::ProjectRun run = pipeline::RunProject(project, reporter);
  if (run.cancelled) return kExitSolveFailed;
  report::ReportOptions options;
  options.force = args.force;
  const auto written = report::WriteProjectReport(project, run, output, options);
  PrintSummary(run.StagesProject(project), run);
  fmt::print("  wrote {} files into {}\n", written.size(), output.string());
  return kExitSuccess;
}

}  // namespace

void AddProjectCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<ProjectArguments>();
  // A missing project file is bad input (exit 3, from ReadProject), like every other missing
  // file; only a word that is no path at all is taken for a mistyped subcommand (exit 2).
  const CLI::Validator project_or_subcommand(
      [&app](const std::string& word) -> std::string {
        if (word.find_first_of("./") != std::string::npos || std::filesystem::exists(word)) {
          return "";
        }
        std::vector<std::string> names;
        for (const CLI::App* command : app.get_subcommands({}))
          names.push_back(command->get_name());
        return fmt::format("'{}' is neither a subcommand ({}) nor a project file", word,
                           fmt::join(names, ", "));
      },
      "PROJECT");
  app.add_option("project", args->input,
                 "calibration project to run (YAML; schema: docs/project-format.md)")
      ->check(project_or_subcommand);
  app.add_option("-o,--output", args->output,
                 "output directory (default: the project's output.directory)");
  app.add_option("--export", args->exports,
                 "also write these exports (colmap, ply, vstars; see the project's output.exports)")
      ->delimiter(',')
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(io::ProjectExports::kNames),
                                                     std::end(io::ProjectExports::kNames))));
  AddForceFlag(&app, args->force);
  app.add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  app.final_callback([args, &app, &run] {
    if (app.get_subcommands().empty()) {
      if (!args->input.empty()) run = [args] { return RunProjectCommand(*args); };
      return;
    }
    // Options before a subcommand's name are the project run's: refused rather than ignored,
    // which would put the subcommand's results where the user did not ask.
    for (const char* option : {"--output", "--export", "--force", "--quiet"}) {
      if (app.count(option) > 0) {
        throw CLI::ValidationError(option,
                                   fmt::format("belongs to the project run; give it after '{}'",
                                               app.get_subcommands().front()->get_name()));
      }
    }
  });
}

}  // namespace rtcal::app
