#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace rtcal::app {

/// The whole of `rtcal_capture` but the process: parses `args` (args[0] is the program name),
/// runs the subcommand, prints to `out` and `err`, and returns the exit code (exit_codes.h).
/// Device faults are explained here (no board, permission denied with the udev rule, unplugged
/// mid-sequence, timeout); other errors propagate to RunGuarded.
int RunCaptureCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace rtcal::app
