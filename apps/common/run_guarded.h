#pragma once

#include <functional>
#include <ostream>
#include <string_view>

namespace rtcal::app {

/// Runs `command`, turning every exception into a one-line message "<program>: <kind> error:
/// <what>" on `err` and the documented exit code (exit_codes.h). The one place of the apps that
/// decides exit codes from errors.
int RunGuarded(std::string_view program, const std::function<int()>& command, std::ostream& err);

}  // namespace rtcal::app
