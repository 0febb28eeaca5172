// The plug-in rtcal_ba_commands: every command of rtcal_ba but `bal`, added to the executable's
// CLI11 app through the one exported function below (command_line.h).

#include <type_traits>

#include "commands.h"

extern "C" __attribute__((visibility("default"))) void rtcal_ba_add_commands(
    CLI::App& app, std::function<int()>& run) {
  using namespace rtcal::app;
  // The order of `rtcal_ba --help`.
  AddProjectCommand(app, run);
  AddSurfaceCommand(app, run);
  AddSimCommand(app, run);
  AddStudyCommand(app, run);
  AddDeflectionCommands(app, run);
  AddElevationCommand(app, run);
  AddRangeCommands(app, run);
  AddCameraCommands(app, run);
  AddImportCommands(app, run);
  AddCalibrateCommand(app, run);
}

// The executable checks the plug-in's entry point against its own declaration of it.
static_assert(std::is_same_v<decltype(&rtcal_ba_add_commands), rtcal::app::AddCommandsFunction>);
