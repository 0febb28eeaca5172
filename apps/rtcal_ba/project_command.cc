#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "rtcal/core/output_directory.h"
#include "rtcal/core/units.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/project_report.h"

#include "commands.h"

namespace rtcal::app {
namespace {

struct ProjectArguments {
  std::string project;
  std::string output;
  bool force = false;
  bool quiet = false;
};

// Progress on stderr: each stage, and the adjustment's iterations on one updating line when
// stderr is a terminal (one line per iteration otherwise).
Reporter TerminalReporter() {
  Reporter reporter;
  const auto start = std::chrono::steady_clock::now();
  reporter.OnLog([](LogLevel level, std::string_view text) {
    if (level == LogLevel::kDebug) return;
    fmt::print(std::cerr, "{}{}\n", level == LogLevel::kWarning ? "warning: " : "", text);
  });
  reporter.OnProgress([start](const Progress& p) {
    if (p.stage == "project") return ProgressAction::kContinue;  // the log names the stages
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print(std::cerr, "  {:>7.1f} s  {} {}{}{}{}\n", seconds, p.stage, p.done,
               p.total > 0 ? fmt::format("/{}", p.total) : "", p.message.empty() ? "" : ": ",
               p.message);
    return ProgressAction::kContinue;
  });
  return reporter;
}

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
  fmt::print("  RMS point sigma         {}  (relative precision 1 : {:.0f})\n",
             ShowLength(s.rms_point_sigma_m, unit, 2), s.relative_precision);
  if (run.surface) {
    const auto& analysis = run.surface->analysis;
    PrintBestFitFocalLength(analysis.best_fit, project.surface->analysis.design_focal_length_m);
    if (project.surface->reference_focal_length_m) {
      const double reference = *project.surface->reference_focal_length_m;
      fmt::print("  published focal length  {:.4f} m ({:.3f} ft){}\n", reference, reference / kFoot,
                 project.surface->reference_source.empty()
                     ? ""
                     : ", " + project.surface->reference_source);
    }
    PrintSurfaceFigures(analysis, unit);
  }
  for (const auto& w : run.warnings) fmt::print("  note: {}\n", w);
}

int RunProjectCommand(const ProjectArguments& args) {
  const io::Project project = io::ReadProject(args.project);
  const std::filesystem::path output =
      args.output.empty() ? project.output_directory : std::filesystem::path(args.output);
  // Refuse before the work, not after it.
  CheckOutputDirectory(output, {args.force, io::ProjectInputFiles(project)});
  const Reporter reporter = args.quiet ? Reporter() : TerminalReporter();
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
  app.add_option("project", args->project,
                 "calibration project to run (YAML; schema: docs/project-format.md)")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", args->output,
                 "output directory (default: the project's output.directory)");
  app.add_flag("-f,--force", args->force, "replace an existing output directory");
  app.add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  app.final_callback([args, &app, &run] {
    if (!args->project.empty() && app.get_subcommands().empty()) {
      run = [args] { return RunProjectCommand(*args); };
    }
  });
}

}  // namespace rtcal::app
