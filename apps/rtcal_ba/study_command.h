#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace rtcal::app {

/// Adds `rtcal_ba study NAME [--trials N] [--modern-trials N] [--scaling-trials N] [--threads N] [--calib DIR]
/// [--output DIR] [--quiet]` to `app`: runs the accuracy study NAME (paper-1959,
/// axes-from-shape, modern-network, or all; rtcal/study/accuracy_studies.h) and writes its
/// tables and plots (rtcal/study/study_report.h) into DIR, by default docs/studies. `run` is set
/// to the command's body when the subcommand is chosen.
void AddStudyCommand(CLI::App& app, std::function<int()>& run);

}  // namespace rtcal::app
