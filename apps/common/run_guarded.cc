#include "run_guarded.h"

#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/ostream.h>

#include "rtcal/core/error.h"

#include "exit_codes.h"

namespace rtcal::app {
namespace {

int ExitCodeFor(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument:
    case ErrorKind::kInput:
    case ErrorKind::kOutput:  // a full disk or a read-only directory: the user's to fix, as input
      return kExitBadInput;
    case ErrorKind::kGeometry:
    case ErrorKind::kSolve:
      return kExitSolveFailed;
    case ErrorKind::kDevice:
      return kExitDeviceError;
    case ErrorKind::kInternal:
      return kExitInternalError;
  }
  return kExitInternalError;
}

}  // namespace

std::optional<int> ParseCommandLine(CLI::App& app, const std::function<void()>& parse,
                                    std::ostream& out, std::ostream& err) {
  try {
    parse();
  } catch (const CLI::ParseError& e) {
    // Help and the version reach here too, as "errors" whose exit code is 0.
    return app.exit(e, out, err) == 0 ? kExitSuccess : kExitUsage;
  }
  return std::nullopt;
}

int RunGuarded(std::string_view program, const std::function<int()>& command, std::ostream& err) {
  try {
    return command();
  } catch (const Error& e) {
    fmt::print(err, "{}: {} error: {}\n", program, ErrorKindName(e.kind()), e.what());
    return ExitCodeFor(e.kind());
  } catch (const std::exception& e) {
    fmt::print(err, "{}: internal error: {}\n", program, e.what());
    return kExitInternalError;
  } catch (...) {
    fmt::print(err, "{}: internal error: unknown exception\n", program);
    return kExitInternalError;
  }
}

}  // namespace rtcal::app
