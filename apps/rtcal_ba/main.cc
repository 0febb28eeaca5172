// rtcal_ba: the batch front end of the rtcal library. The only code of rtcal that parses flags,
// prints and exits; all work is done by the library. The executable holds the bal command; the
// others come from its plug-in (command_line.h).

#include <filesystem>
#include <iostream>
#include <string_view>
#include <system_error>

#include <CLI/CLI.hpp>
#include <dlfcn.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/version.h"

#include "command_line.h"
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

// Opens the plug-in with every command but `bal` (command_line.h) and adds them to `app`: beside
// the executable in a build tree, in <libdir>/rtcal once installed. The plug-in stays loaded: the
// commands' code is in it.
void AddPluginCommands(CLI::App& app, std::function<int()>& run) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path bin = rtcal::app::ExecutableDirectory(error);
  if (error) {
    throw rtcal::InternalError(
        "rtcal_ba cannot find its own path (/proc/self/exe: " + error.message() + ")");
  }
  std::string tried;
  for (const fs::path& candidate :
       {bin / RTCAL_BA_COMMANDS_FILE, bin / RTCAL_BA_COMMANDS_INSTALLED}) {
    void* plugin = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (plugin == nullptr) {
      tried += fmt::format("\n  {}", dlerror());
      continue;
    }
    const auto add = reinterpret_cast<rtcal::app::AddCommandsFunction>(
        dlsym(plugin, rtcal::app::kAddCommandsSymbol));
    if (add == nullptr) {
      throw rtcal::InternalError(fmt::format("rtcal_ba's commands ({}) lack their entry point {}",
                                             candidate.string(), rtcal::app::kAddCommandsSymbol));
    }
    add(app, run);
    return;
  }
  throw rtcal::InternalError("rtcal_ba cannot open its commands (" RTCAL_BA_COMMANDS_FILE
                             "; a broken installation?):" +
                             tried);
}

int Main(int argc, char** argv) {
  CLI::App app{fmt::format(
      "rtcal_ba {}: photogrammetric bundle adjustment and reflector surface calibration",
      rtcal::VersionString())};
  app.set_version_flag("--version", std::string("rtcal_ba ") + rtcal::VersionString());
  app.footer(kExitCodeHelp);
  app.require_subcommand(0, 1);
  std::function<int()> run;
  // A BAL run needs the bal command only: the others' libraries (OpenCV with the rest) are not
  // loaded for it.
  if (argc < 2 || std::string_view(argv[1]) != "bal") AddPluginCommands(app, run);
  rtcal::app::AddBalCommand(app, run);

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
