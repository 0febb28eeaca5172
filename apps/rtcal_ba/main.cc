// rtcal_ba: the batch front end of the rtcal library. The only code of rtcal that parses flags,
// prints and exits; all work is done by the library.

#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "rtcal/core/version.h"

#include "commands.h"
#include "run_guarded.h"

namespace {

constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0   success\n"
    "  2   usage error (bad command line)\n"
    "  3   bad input (missing, malformed or invalid project, calibration or data file),\n"
    "      or an output that cannot be written\n"
    "  4   solve failed (degenerate geometry, rank defect, divergence)\n"
    "  5   device error (capture hardware missing, access denied, failed)\n"
    "  70  internal error (a bug in rtcal; please report it)\n";

int Main(int argc, char** argv) {
  CLI::App app{fmt::format(
      "rtcal_ba {}: photogrammetric bundle adjustment and reflector surface calibration",
      rtcal::VersionString())};
  app.set_version_flag("--version", std::string("rtcal_ba ") + rtcal::VersionString());
  app.footer(kExitCodeHelp);
  app.require_subcommand(0, 1);
  std::function<int()> run;
  rtcal::app::AddProjectCommand(app, run);
  rtcal::app::AddSurfaceCommand(app, run);
  rtcal::app::AddSimCommand(app, run);
  rtcal::app::AddStudyCommand(app, run);
  rtcal::app::AddDeflectionCommands(app, run);
  rtcal::app::AddElevationCommand(app, run);
  rtcal::app::AddRangeCommands(app, run);
  rtcal::app::AddBalCommand(app, run);
  rtcal::app::AddCameraCommands(app, run);
  rtcal::app::AddImportCommands(app, run);
  rtcal::app::AddCalibrateCommand(app, run);

  if (const auto exit_code = rtcal::app::ParseCommandLine(
          app, [&] { app.parse(argc, argv); }, std::cout, std::cerr)) {
    return *exit_code;
  }

  if (run) return run();
  std::cout << app.help();
  return rtcal::app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return rtcal::app::RunGuarded(
      "rtcal_ba", [&] { return Main(argc, argv); }, std::cerr);
}
