#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "rtcal/core/units.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"

#include "commands.h"

namespace rtcal::app {
namespace {

int RunSim(const JobArguments& args) {
  const sim::Scenario scenario = sim::ReadScenario(args.input);
  const std::filesystem::path directory = SimulationOutput(args.output, args.input);
  OutputPolicy policy{args.force, {args.input}};
  CheckOutputDirectory(directory, policy);
  if (!args.quiet) {
    fmt::print(std::cerr, "rtcal_ba sim: {} (seed {})\n", scenario.name, scenario.seed);
  }
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  for (const io::ProjectCamera& camera : simulated.project.cameras) {
    policy.inputs.push_back(camera.calibration_path);
  }
  WriteOutput(directory, policy, [&](const std::filesystem::path& temporary) {
    sim::WriteSimulatedProject(simulated, temporary);
    return std::vector<std::filesystem::path>{};
  });

  const sim::Truth& truth = simulated.truth;
  std::size_t observations = 0;
  for (const io::ProjectImage& image : simulated.project.images) {
    observations += image.points.size();
  }
  fmt::print("{}\n", scenario.name);
  fmt::print("  images {}, object points {}, image points {}, control points {}, distances {}\n",
             simulated.project.images.size(), truth.points.size(), observations,
             simulated.project.control.size(), simulated.project.distances.size());
  fmt::print("  design focal length {:.4f} m ({:.3f} ft)", truth.design_focal_length_m,
             truth.design_focal_length_m / kFoot);
  if (truth.best_fit_focal_length_m) {
    fmt::print(", true surface's best fit {:.4f} m ({:.3f} ft)", *truth.best_fit_focal_length_m,
               *truth.best_fit_focal_length_m / kFoot);
  }
  fmt::print("\n  blunders injected {}\n", truth.blunders.size());
  fmt::print("  wrote {} and truth.json\n", (directory / "project.yaml").string());
  return kExitSuccess;
}

}  // namespace

void AddSimCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<JobArguments>();
  CLI::App* command = app.add_subcommand(
      "sim", "Simulate a calibration project with known truth from a scenario file (YAML)");
  AddScenarioArguments(command, *args, "scenario file (schema: rtcal/sim/scenario.h)");
  command->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  command->callback([args, &run] { run = [args] { return RunSim(*args); }; });
}

}  // namespace rtcal::app
