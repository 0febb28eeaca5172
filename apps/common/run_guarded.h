#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string_view>

namespace CLI {
class App;
}

namespace rtcal::app {

/// Runs `parse` (the call of `app.parse`) and prints what CLI11 prints when it stops there: help
/// or the version on `out`, a usage error on `err`. Returns the exit code to end with then
/// (`kExitSuccess` after help or the version, `kExitUsage` after a usage error), nothing when the
/// command line was understood.
std::optional<int> ParseCommandLine(CLI::App& app, const std::function<void()>& parse,
                                    std::ostream& out, std::ostream& err);

/// Runs `command`, turning every exception into a one-line message "<program>: <kind> error:
/// <what>" on `err` and the documented exit code (exit_codes.h). The one place of the apps that
/// decides exit codes from errors.
int RunGuarded(std::string_view program, const std::function<int()>& command, std::ostream& err);

}  // namespace rtcal::app
