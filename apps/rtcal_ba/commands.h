#pragma once

/// \file
/// The subcommands of `rtcal_ba` but `bal` (command_line.h), each added to the CLI11 app by its
/// `Add…` function (its own source file), and what they share. Each `Add…` sets `run` to the
/// chosen command's body. They make the plug-in rtcal_ba_commands, on librtcal.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rtcal/core/output_directory.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/surface_analysis.h"

#include "command_line.h"

namespace rtcal::app {

/// Adds the main job, `rtcal_ba PROJECT [--output DIR] [--force] [--quiet]`, to `app` as its
/// positional argument; `run` is set to the job's body when a project is given.
void AddProjectCommand(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba surface JOB.yaml [--output DIR]` to `app`; `run` is set to the command's body
/// when the subcommand is chosen.
void AddSurfaceCommand(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba sim SCENARIO [--output DIR]` to `app`: simulates the scenario
/// (rtcal/sim/scenario.h) and writes project.yaml, its measurement files and truth.json
/// (rtcal/sim/simulate.h) into DIR, by default the scenario's path without `.yaml`
/// (`SimulationOutput`). `run` is set to the command's body when the subcommand is chosen.
void AddSimCommand(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba study NAME [--trials N] [--modern-trials N] [--scaling-trials N] [--threads N] [--calib DIR]
/// [--output DIR] [--quiet]` to `app`: runs the accuracy study NAME (paper-1959,
/// axes-from-shape, modern-network, or all; rtcal/study/accuracy_studies.h) and writes its
/// tables and plots (rtcal/study/study_report.h) into DIR, by default study-NAME in the working
/// directory, written whole at the end (`rtcal_ba study all --output docs/studies --force`
/// regenerates the committed pages). The scenarios come from the bundled calib/ unless `--calib`
/// names another. `run` is set to the command's body when the subcommand is chosen.
void AddStudyCommand(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba deflection EPOCHS [--output DIR] [--alpha A] [--quiet]` (the deflection
/// analysis of an epoch set, rtcal/deflection/deflection_analysis.h, and its report in DIR, by
/// default `deflection` beside the epoch file) and `rtcal_ba deflection-sim SCENARIO [--output
/// DIR] [--force]` (the simulated epochs of a wing scenario, rtcal/deflection/wing_simulation.h, by
/// default into the scenario's path without `.yaml`) to `app`. `run` is set to the chosen command's body.
void AddDeflectionCommands(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba elevation SERIES [--output DIR] [--force] [--quiet]` to `app`: every survey's
/// surface analysis, the best-fit paraboloid family across elevations
/// (rtcal/surface/elevation_series.h) and its report (rtcal/report/elevation_report.h) in DIR, by
/// default the series file's output directory. `run` is set to the command's body.
void AddElevationCommand(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba range RANGE_FILE [--output DIR] [--quiet]` (triangulate, smooth, evaluate and
/// write the report; rtcal/range/range_file.h) and `rtcal_ba range-sim SCENARIO [--output DIR]
/// [--seed N]` (write the simulated range of a scenario; rtcal/range/range_simulation.h) to
/// `app`. `run` is set to the chosen command's body.
void AddRangeCommands(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba camera convert INPUT OUTPUT [--to rtcal-camera|opencv] [--pixel-pitch-um P]
/// [--pixel-pitch-y-um P] [--name N] [--f-number N] [--unit mm|um|m] [--force]` to `app`: a camera
/// calibration from an rtcal-camera, OpenCV FileStorage (YAML, XML) or Agisoft Metashape file into
/// an rtcal-camera or OpenCV file (rtcal/io/camera_formats.h), written atomically, never over its
/// input. `run` is set to the command's body when the subcommand is chosen.
void AddCameraCommands(CLI::App& app, std::function<int()>& run);
/// Adds `rtcal_ba import colmap MODEL_DIR [--output DIR] [--pixel-pitch-um P] [--sigma-px S]
/// [--self-calibration c,x0,…] [--force]` (a COLMAP text model as a project: project.yaml, its
/// camera files and measurements; rtcal/io/colmap_project.h) to `app`. `run` is set to the
/// command's body.
void AddImportCommands(CLI::App& app, std::function<int()>& run);

/// Adds `rtcal_ba calibrate --board BOARD --camera ID=IMAGES… --output DIR [--model M]
/// [--pixel-pitch-um P] [--sigma-px S] [--no-snooping] [--no-rig] [--force] [--quiet]` to `app`:
/// each camera (and with two or more, the rig) calibrated from photographs of the board
/// (rtcal/calibrate/board_calibration.h), the camera files, OpenCV files, rig file and report
/// written into DIR whole (docs/calibration.md). `run` is set to the command's body.
void AddCalibrateCommand(CLI::App& app, std::function<int()>& run);

// --- What the commands share ------------------------------------------------------------------

/// What most commands take: their input file, the directory they write and whether to replace
/// it, and whether to show progress.
struct JobArguments {
  std::string input;
  std::string output;
  bool force = false;
  bool quiet = false;
};

/// Adds `args` to `command` in that order: the input as the first argument `name`
/// (`input_help`), then `-o,--output` (`output_help`), `-f,--force` and `-q,--quiet`.
void AddJobArguments(CLI::App* command, JobArguments& args, const std::string& name,
                     const std::string& input_help, const std::string& output_help);

/// A simulation's arguments: its scenario file (`args.input`), `-o,--output` for the directory it
/// writes (by default named after the scenario, see `SimulationOutput`) and `-f,--force`.
void AddScenarioArguments(CLI::App* command, JobArguments& args, const std::string& description);

/// Where a simulation writes: `output` when given, else the scenario's path without its extension
/// (`calib/ohio40.yaml` → `calib/ohio40`), so that the directory written whole never holds the
/// scenario; a scenario named without an extension writes `<name>-output`.
std::filesystem::path SimulationOutput(const std::string& output, const std::string& scenario);

/// `-f,--force` (replace an existing output directory) on `command`.
void AddForceFlag(CLI::App* command, bool& force);

/// Writes a command's output directory whole, by the one output rule
/// (rtcal/core/output_directory.h): `write` fills the temporary directory it is given and returns
/// the files it wrote there; they are returned as they lie in `directory` afterwards.
std::vector<std::filesystem::path> WriteOutput(
    const std::filesystem::path& directory, const OutputPolicy& policy,
    const std::function<std::vector<std::filesystem::path>(const std::filesystem::path&)>& write);

/// A length in `unit` with its symbol, for the terminal.
std::string ShowLength(double metres, LengthUnit unit, int decimals = 1);

/// Prints the surface summary both front ends show: the best-fit focal length against the design
/// and the published value with their verdicts, the best fit's σ0 said for what it is, the points
/// set aside, the feed's move, the RMS of the refocused surface and of the design on each axes,
/// and Ruze's gain where the formula holds. Warnings are the caller's (they print every stage's).
void PrintSurfaceSummary(const surface::SurfaceAnalysis& analysis,
                         const surface::SurfaceAnalysisOptions& options, LengthUnit unit);

}  // namespace rtcal::app
