#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/units.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/study/accuracy_studies.h"
#include "rtcal/study/study_report.h"

#include "commands.h"

namespace rtcal::app {
namespace {

namespace fs = std::filesystem;

struct StudyArguments {
  std::string name;
  int trials = 200;
  int modern_trials = 100;
  int scaling_trials = 20;
  int threads = 0;
  std::string calib;   // empty: BundledCalibDirectory()
  std::string output;  // empty: study-<name>
  bool force = false;
  bool quiet = false;
};

// The bundled calib/ the studies' scenarios come from, whatever the working directory: the
// installed share/rtcal/calib beside the executable's prefix, else the checkout the executable was
// built from (a build tree).
fs::path BundledCalibDirectory() {
  std::error_code error;
  const fs::path bin = ExecutableDirectory(error);
  if (!error) {
    const fs::path installed = bin.parent_path() / "share" / "rtcal" / "calib";
    if (fs::is_directory(installed, error)) return installed;
  }
  return RTCAL_CHECKOUT_CALIB_DIR;
}

int RunStudy(const StudyArguments& args) {
  const fs::path calib = args.calib.empty() ? BundledCalibDirectory() : fs::path(args.calib);
  const fs::path output =
      args.output.empty() ? fs::path("study-" + args.name) : fs::path(args.output);
  OutputPolicy policy{args.force, {}};
  CheckOutputDirectory(output, policy);  // before hours of trials, not after them
  std::vector<study::StudyFile> files;
  const auto add = [&files](std::vector<study::StudyFile> more) {
    for (study::StudyFile& file : more) files.push_back(std::move(file));
  };
  const Reporter reporter = StderrReporter(args.quiet);
  const bool all = args.name == "all";
  std::optional<study::PaperStudy> paper;
  std::optional<study::AxesStudy> axes;
  std::optional<study::ModernStudy> modern;
  if (all || args.name == "paper-1959") {
    study::PaperStudyOptions options;
    options.scenario = sim::ReadScenario(calib / "ohio40.yaml");
    options.wide_angle_camera.id = "wide";
    options.wide_angle_camera.calibration_path = calib / "cameras" / "wide-angle-plate.yaml";
    policy.inputs.push_back(options.wide_angle_camera.calibration_path);
    options.wide_angle_camera.calibration =
        camera::LoadCameraCalibration(options.wide_angle_camera.calibration_path.string());
    options.trials = args.trials;
    options.threads = args.threads;
    paper = study::RunPaperStudy(options, reporter);
    const study::PaperStudy& result = *paper;
    fmt::print("paper-1959\n");
    for (const study::PaperVariant& v : result.variants) {
      fmt::print(
          "  {:<44} σ per coordinate {:.2f} mm predicted, {:.2f} ± {:.2f} mm empirical "
          "(ratio {:.3f} ± {:.3f}); paper: {}\n",
          v.name, v.precision.predicted.rms_m * 1e3, v.precision.empirical.rms_m * 1e3,
          v.precision.empirical.rms_standard_error_m * 1e3, v.precision.ratio,
          v.precision.ratio_standard_error, v.paper_claim);
    }
    fmt::print("  foreground control reduces the point error by {:.1f} % ± {:.1f} %\n",
               result.foreground_reduction * 100, result.foreground_reduction_standard_error * 100);
    add(study::PaperStudyFiles(result));
  }
  if (all || args.name == "axes-from-shape") {
    study::AxesStudyOptions options;
    options.scenario = sim::ReadScenario(calib / "ohio40.yaml");
    options.trials = args.trials;
    options.threads = args.threads;
    axes = study::RunAxesStudy(options, reporter);
    const study::AxesStudy& result = *axes;
    fmt::print("axes-from-shape\n");
    for (const study::AxesStudyCase& c : result.cases) {
      for (const study::AxisSpread& m : c.methods) {
        fmt::print(
            "  {}: {:<16} tilt spread {:.0f}\", vertex spread {:.1f} mm across, {:.1f} mm "
            "along\n",
            c.surface, m.method, m.tilt_spread_rad / (kDegree / 3600.0),
            m.vertex_lateral_spread_m * 1e3, m.vertex_axial_spread_m * 1e3);
      }
    }
    add(study::AxesStudyFiles(result));
  }
  if (all || args.name == "modern-network") {
    study::ModernStudyOptions options;
    options.scenario = sim::ReadScenario(calib / "studies" / "modern-12m.yaml");
    options.trials = args.modern_trials;
    options.scaling_trials = args.scaling_trials;
    if (args.scaling_trials < 2) {  // a spread needs two trials: no scaling series
      options.images.clear();
      options.targets.clear();
      options.noise_px.clear();
    }
    options.threads = args.threads;
    modern = study::RunModernStudy(options, reporter);
    const study::ModernStudy& result = *modern;
    fmt::print(
        "modern-network\n  {} images, {} targets, {} px: RMS {:.4f} mm, relative "
        "precision 1 : {:.0f} (predicted 1 : {:.0f}), ratio {:.3f} ± {:.3f}\n",
        result.main.configuration.images, result.main.precision.points,
        result.main.configuration.noise_px, result.main.precision.empirical.rms_m * 1e3,
        result.main.relative_precision, result.main.predicted_relative_precision,
        result.main.precision.ratio, result.main.precision.ratio_standard_error);
    add(study::ModernStudyFiles(result));
  }
  if (paper && axes && modern) add({study::HonestPrecisionFile(*paper, *axes, *modern)});
  policy.inputs.push_back(calib / "ohio40.yaml");
  policy.inputs.push_back(calib / "studies" / "modern-12m.yaml");
  WriteOutput(output, policy, [&](const fs::path& temporary) {
    study::WriteStudyFiles(files, temporary);
    return std::vector<fs::path>{};
  });
  for (const study::StudyFile& file : files) {
    fmt::print("  wrote {}\n", (output / file.name).string());
  }
  return kExitSuccess;
}

}  // namespace

void AddStudyCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<StudyArguments>();
  CLI::App* command = app.add_subcommand(
      "study", "Run a Monte Carlo accuracy study and write its tables and plots");
  command->add_option("name", args->name, "paper-1959, axes-from-shape, modern-network or all")
      ->required()
      ->check(CLI::IsMember({"paper-1959", "axes-from-shape", "modern-network", "all"}));
  command
      ->add_option("-n,--trials", args->trials,
                   "trials per configuration of paper-1959 and axes-from-shape (default 200)")
      ->check(CLI::Range(2, 100000));
  command
      ->add_option("--modern-trials", args->modern_trials,
                   "trials of the modern network's main configuration (default 100)")
      ->check(CLI::Range(2, 100000));
  command
      ->add_option("--scaling-trials", args->scaling_trials,
                   "trials per configuration of the modern network's scaling series "
                   "(default 20; 0 or 1 leaves the series out)")
      ->check(CLI::Range(0, 100000));
  command->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  command
      ->add_option("--calib", args->calib,
                   "the calibration directory holding ohio40.yaml, studies/ and cameras/ "
                   "(default: the bundled one)")
      ->check(CLI::ExistingDirectory);
  command->add_option("-o,--output", args->output, "output directory (default: study-NAME)");
  AddForceFlag(command, args->force);
  command->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  command->callback([args, &run] { run = [args] { return RunStudy(*args); }; });
}

}  // namespace rtcal::app
