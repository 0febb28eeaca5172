#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/range/range_file.h"
#include "rtcal/range/range_simulation.h"

#include "commands.h"

namespace rtcal::app {
namespace {

namespace fs = std::filesystem;

struct RangeSimArguments : JobArguments {  // the input: the scenario
  std::optional<std::uint64_t> seed;
};

void PrintTruth(const char* what, const range::TruthComparison& t) {
  fmt::print(
      "  {} against the truth: RMS error {:.4f} m per coordinate, predicted {:.4f} m, "
      "ratio {:.3f}\n",
      what, t.rms_error_m, t.rms_predicted_m, t.ratio);
}

int RunRange(const JobArguments& args) {
  const range::RangeJob job = range::ReadRangeFile(args.input);
  const OutputPolicy policy{args.force, {args.input}};
  CheckOutputDirectory(args.output, policy);  // before the work, not after it
  const Reporter reporter = StderrReporter(args.quiet);
  const range::RangeRun run = range::RunRangeJob(job, reporter);
  const auto written = WriteOutput(args.output, policy, [&](const fs::path& temporary) {
    return range::WriteRangeReport(job, run, temporary);
  });
  fmt::print("{}\n  {} stations, {} epochs, relative precision 1 : {:.0f} (median)\n", args.input,
             run.stations.size(), run.track.points.size(), run.precision.median);
  if (run.smoothed_precision) {
    fmt::print("  smoothed: relative precision 1 : {:.0f} (median)\n",
               run.smoothed_precision->median);
  }
  if (run.truth) PrintTruth("per epoch", *run.truth);
  if (run.smoothed_truth) PrintTruth("smoothed", *run.smoothed_truth);
  for (const range::Evaluation& e : run.evaluations) {
    fmt::print("  {}:", e.instrument_id);
    for (const range::ComponentBias& c : e.components) {
      const double scale = c.unit == "rad" ? 1.0 / kArcSecond : 1.0;
      fmt::print(" {} bias {:.3f} ± {:.3f} {}{};", c.name, c.bias * scale, c.standard_error * scale,
                 c.unit == "rad" ? "\"" : "m", c.significant ? " (significant)" : "");
    }
    fmt::print("\n");
  }
  for (const fs::path& path : written) fmt::print("  wrote {}\n", path.string());
  return kExitSuccess;
}

int RunRangeSim(const RangeSimArguments& args) {
  const range::RangeScenario scenario = range::ReadRangeScenario(args.input);
  const fs::path directory = SimulationOutput(args.output, args.input);
  const OutputPolicy policy{args.force, {args.input}};
  CheckOutputDirectory(directory, policy);
  const std::uint64_t seed = args.seed.value_or(scenario.seed);
  const range::SimulatedRange simulated = range::SimulateRange(scenario, seed);
  const auto written = WriteOutput(directory, policy, [&](const fs::path& temporary) {
    return range::WriteSimulatedRange(scenario, simulated, temporary);
  });
  fmt::print("{} (seed {}): {} theodolite and {} camera stations, {} instrument(s)\n", args.input,
             seed, simulated.job.theodolites.size(), simulated.job.cameras.size(),
             simulated.job.instruments.size());
  for (const fs::path& path : written) fmt::print("  wrote {}\n", path.string());
  return kExitSuccess;
}

}  // namespace

void AddRangeCommands(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<JobArguments>();
  args->output = "range-report";
  CLI::App* command = app.add_subcommand(
      "range",
      "Triangulate a moving target from a range file (rtcal_range: 1), smooth the "
      "track, evaluate other instruments and write the report");
  AddJobArguments(command, *args, "range_file", "range file (schema: docs/range.md)",
                  "report directory (default: range-report)");
  command->callback([args, &run] { run = [args] { return RunRange(*args); }; });

  auto sim = std::make_shared<RangeSimArguments>();
  CLI::App* sim_command = app.add_subcommand(
      "range-sim", "Write the simulated range of a scenario (rtcal_range_scenario: 1)");
  AddScenarioArguments(sim_command, *sim, "scenario file (see docs/range.md)");
  sim_command->add_option("--seed", sim->seed, "seed (default: the scenario's)");
  sim_command->callback([sim, &run] { run = [sim] { return RunRangeSim(*sim); }; });
}

}  // namespace rtcal::app
