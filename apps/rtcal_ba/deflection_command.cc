#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/deflection/deflection_analysis.h"
#include "rtcal/deflection/deflection_report.h"
#include "rtcal/deflection/epoch_set.h"
#include "rtcal/deflection/wing_simulation.h"
#include "rtcal/io/project.h"

#include "commands.h"

namespace rtcal::app {
namespace {

struct DeflectionArguments : JobArguments {  // the input: the epoch file
  std::optional<double> alpha;
};

/// The files a deflection run reads: the epoch file, the exposure log, each epoch's project and
/// what that names.
std::vector<std::filesystem::path> EpochSetInputFiles(const deflection::EpochSet& set) {
  std::vector<std::filesystem::path> files{set.path, set.exposure_log_path};
  for (const deflection::Epoch& epoch : set.epochs) {
    files.push_back(epoch.project_path);
    const auto project_files = io::ProjectInputFiles(epoch.project);
    files.insert(files.end(), project_files.begin(), project_files.end());
  }
  return files;
}

int RunDeflection(const DeflectionArguments& args) {
  deflection::EpochSet set = deflection::ReadEpochSet(args.input);
  if (args.alpha) set.analysis.alpha = *args.alpha;
  const std::filesystem::path directory =
      args.output.empty() ? std::filesystem::path(args.input).parent_path() / "deflection"
                          : std::filesystem::path(args.output);
  const OutputPolicy policy{args.force, EpochSetInputFiles(set)};
  CheckOutputDirectory(directory, policy);  // before the work, not after it
  const Reporter reporter = StderrReporter(args.quiet);
  const deflection::DeflectionAnalysis analysis = deflection::AnalyseDeflection(set, {}, reporter);
  WriteOutput(directory, policy, [&](const std::filesystem::path& temporary) {
    std::vector<std::filesystem::path> written;
    for (const std::string& name : deflection::WriteDeflectionReport(analysis, temporary)) {
      written.push_back(temporary / name);
    }
    return written;
  });

  fmt::print("{}: {} epochs, reference {}, α = {}\n", analysis.name, analysis.epochs.size(),
             analysis.reference_id, analysis.alpha);
  for (const deflection::EpochComparison& c : analysis.comparisons) {
    double max_dz = 0.0;
    for (const auto& d : c.points) {
      if (std::abs(d.displacement_m.z()) > std::abs(max_dz)) max_dz = d.displacement_m.z();
    }
    fmt::print("  {}: {} of {} points displaced, largest dz {:+.3f} mm, control {}\n", c.epoch_id,
               c.significant, c.points.size(), 1e3 * max_dz,
               c.congruence.congruent ? "congruent"
                                      : fmt::format("not congruent at α, released {}",
                                                    fmt::join(c.congruence.moved, ", ")));
  }
  int within = 0;
  for (const auto& p : analysis.plugs) within += p.within ? 1 : 0;
  fmt::print("  plugs: {} of {} heights within their predicted precision\n", within,
             analysis.plugs.size());
  for (const std::string& warning : analysis.warnings) fmt::print("  warning: {}\n", warning);
  fmt::print("  wrote {}\n", (directory / "report.md").string());
  return kExitSuccess;
}

int RunDeflectionSim(const JobArguments& args) {
  const deflection::WingScenario scenario = deflection::ReadWingScenario(args.input);
  const std::filesystem::path directory = SimulationOutput(args.output, args.input);
  OutputPolicy policy{args.force, {args.input}};
  CheckOutputDirectory(directory, policy);
  const deflection::SimulatedWing wing = deflection::SimulateWing(scenario);
  for (const io::ProjectCamera& camera : wing.projects.front().project.cameras) {
    policy.inputs.push_back(camera.calibration_path);
  }
  WriteOutput(directory, policy, [&](const std::filesystem::path& temporary) {
    deflection::WriteSimulatedWing(wing, temporary);
    return std::vector<std::filesystem::path>{};
  });
  fmt::print("{}: {} epochs ({} dynamic), {} points per epoch\n", scenario.name,
             wing.set.epochs.size(), scenario.dynamic ? scenario.dynamic->samples : 0,
             wing.projects.front().truth.points.size());
  fmt::print("  wrote {}\n", (directory / "epochs.yaml").string());
  return kExitSuccess;
}

}  // namespace

void AddDeflectionCommands(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<DeflectionArguments>();
  CLI::App* command = app.add_subcommand(
      "deflection", "Deflection measurement: displacements between epochs of a model under load");
  AddJobArguments(command, *args, "epochs", "epoch file (schema: rtcal/deflection/epoch_set.h)",
                  "report directory (default: 'deflection' beside the epoch file)");
  command
      ->add_option("--alpha", args->alpha, "significance level of the tests (default: the file's)")
      ->check(CLI::Range(1e-6, 0.5));
  command->callback([args, &run] { run = [args] { return RunDeflection(*args); }; });

  auto sim_args = std::make_shared<JobArguments>();
  CLI::App* sim = app.add_subcommand(
      "deflection-sim", "Simulate the epochs of a wing-deflection scenario with known truth");
  AddScenarioArguments(sim, *sim_args,
                       "scenario file (schema: rtcal/deflection/wing_simulation.h)");
  sim->callback([sim_args, &run] { run = [sim_args] { return RunDeflectionSim(*sim_args); }; });
}

}  // namespace rtcal::app
