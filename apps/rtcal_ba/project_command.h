#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds the main job, `rtcal_ba PROJECT [--output DIR] [--force] [--quiet]`, to `app` as its
/// positional argument; `run` is set to the job's body when a project is given.
void AddProjectCommand(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
