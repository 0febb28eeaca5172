#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds `rtcal_ba surface JOB.yaml [--output DIR]` to `app`; `run` is set to the command's body
/// when the subcommand is chosen.
void AddSurfaceCommand(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
