#pragma once

#include <functional>
#include <ostream>

namespace rtcal::app {

/// Runs `command`, turning every exception into a one-line message on `err` and the documented exit
/// code (exit_codes.h). The only place of the app that decides exit codes from errors.
int RunGuarded(const std::function<int()>& command, std::ostream& err);

}  // namespace rtcal::app
