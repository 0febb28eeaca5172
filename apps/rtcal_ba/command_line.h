#pragma once

/// \file
/// What `rtcal_ba` itself holds, on librtcal_adjust alone: the `bal` command and what every
/// command shares with it. The other commands (commands.h) are the plug-in rtcal_ba_commands, on
/// librtcal, which `main` opens for every command line but `rtcal_ba bal …`: a BAL run then loads
/// neither OpenCV nor the other libraries of librtcal (half its start-up).

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>

#include <CLI/CLI.hpp>

#include "rtcal/core/progress.h"

#include "exit_codes.h"  // every command returns one

namespace rtcal::app {

/// Adds `rtcal_ba bal FILE [--output FILE] [--threads N] [--max-iterations N] [--quiet]` to `app`:
/// solves the BAL problem FILE (rtcal/io/bal_file.h) with rtcal's bundle adjustment
/// (`io::SolveBalProblem`, rtcal/io/bal_network.h), prints its costs, iterations and times, and
/// writes the adjusted problem (by default `<input stem>-adjusted.txt` in the working directory;
/// never onto the input). `run` is set to the command's body when the subcommand is chosen.
void AddBalCommand(CLI::App& app, std::function<int()>& run);

/// The required first argument of a subcommand: a file (its reader reports one that is missing).
void AddInputFile(CLI::App* command, const std::string& name, std::string& path,
                  const std::string& description);

/// What every command shows on stderr while it works (nothing when `quiet`): warnings and
/// information from the log, and progress as "    12.3 s  bundle adjustment 4/100: …" with the
/// time since the command started. On a terminal a stage's reports rewrite one line, which a log
/// line, the next stage or the end of the run closes; elsewhere (a file, a pipe) a stage's report
/// is printed when half a second has passed since its last one, and its first and last always.
/// The progress of `told_by_log` (a stage whose steps the log already announces) is not shown.
Reporter StderrReporter(bool quiet, std::string_view told_by_log = {});

/// The directory of the running executable (/proc/self/exe, links resolved); empty, with `error`
/// saying why, where the system does not say. The plug-in and the installed share/ are found
/// from it.
std::filesystem::path ExecutableDirectory(std::error_code& error);

/// The plug-in's entry point (commands_plugin.cc): adds every command but `bal` to `app`.
using AddCommandsFunction = void (*)(CLI::App& app, std::function<int()>& run);
inline constexpr const char* kAddCommandsSymbol = "rtcal_ba_add_commands";

}  // namespace rtcal::app
