#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds `rtcal_ba sim SCENARIO [--output DIR]` to `app`: simulates the scenario
/// (rtcal/sim/scenario.h) and writes project.yaml, its measurement files and truth.json
/// (rtcal/sim/simulate.h) into DIR, by default the scenario's directory. `run` is set to the
/// command's body when the subcommand is chosen.
void AddSimCommand(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
