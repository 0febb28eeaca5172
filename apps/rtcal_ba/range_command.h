#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds `rtcal_ba range RANGE_FILE [--output DIR] [--quiet]` (triangulate, smooth, evaluate and
/// write the report; rtcal/range/range_file.h) and `rtcal_ba range-sim SCENARIO [--output DIR]
/// [--seed N]` (write the simulated range of a scenario; rtcal/range/range_simulation.h) to
/// `app`. `run` is set to the chosen command's body.
void AddRangeCommands(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
