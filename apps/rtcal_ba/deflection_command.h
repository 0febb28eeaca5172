#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds `rtcal_ba deflection EPOCHS [--output DIR] [--alpha A] [--quiet]` (the deflection
/// analysis of an epoch set, rtcal/deflection/deflection_analysis.h, and its report in DIR, by
/// default `deflection` beside the epoch file) and `rtcal_ba deflection-sim SCENARIO [--output
/// DIR]` (the simulated epochs of a wing scenario, rtcal/deflection/wing_simulation.h, by default
/// into the scenario's directory) to `app`. `run` is set to the chosen command's body.
void AddDeflectionCommands(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
