#pragma once

/// \file
/// The exit codes of rtcal's command-line tools, documented in README.md and each `--help`. Scripts
/// rely on them: never renumber, only add.

namespace rtcal::app {

enum ExitCode : int {
  kExitSuccess = 0,  ///< Everything asked for was done and written.
  kExitUsage = 2,    ///< The command line itself was wrong (unknown option, missing argument).
  kExitBadInput =
      3,  ///< An input file is missing, malformed or invalid, or an output cannot be written.
  kExitSolveFailed =
      4,  ///< The input was read but a solve failed (degenerate geometry, divergence).
  kExitDeviceError = 5,     ///< A capture device was missing, refused access or failed.
  kExitInternalError = 70,  ///< A bug in rtcal (sysexits EX_SOFTWARE); please report it.
};

}  // namespace rtcal::app
