// rtcal_ba calibrate: cameras (and a rig) from photographs of a calibration board.

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fnmatch.h>

#include "rtcal/calibrate/board_calibration.h"
#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/targets/calibration_board.h"

#include "commands.h"

namespace rtcal::app {
namespace {

namespace fs = std::filesystem;
using Model = camera::CollinearityModel;

struct CalibrateArguments : JobArguments {  // the input: the board definition
  std::vector<std::string> cameras;         // ID=PATTERN
  std::string model = "brown";
  double pixel_pitch_um = 5.0;
  double sigma_px = 0.1;
  bool no_snooping = false;
  bool no_rig = false;
};

// The files a PATTERN names: a file, or a glob in the last path component ("data/left*.jpg").
std::vector<fs::path> Expand(const std::string& pattern, const std::string& option) {
  const fs::path path(pattern);
  const std::string name = path.filename().string();
  if (name.find_first_of("*?[") == std::string::npos) return {path};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::vector<fs::path> out;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string file = entry.path().filename().string();
    if (fnmatch(name.c_str(), file.c_str(), 0) == 0) out.push_back(entry.path());
  }
  if (error) {
    throw InvalidArgumentError(option, "a folder that can be read", dir.string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InvalidArgumentError(option, "a pattern that names files", pattern);
  return out;
}

std::vector<calibrate::CameraPhotographs> Photographs(const std::vector<std::string>& specs) {
  std::vector<calibrate::CameraPhotographs> out;
  std::map<std::string, std::size_t> index;
  for (const std::string& spec : specs) {
    const auto equals = spec.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == spec.size()) {
      throw InvalidArgumentError("--camera", "ID=IMAGES (a file or a pattern)", spec);
    }
    const std::string id = spec.substr(0, equals);
    if (index.count(id) == 0) {
      index[id] = out.size();
      out.push_back({id, {}});
    }
    for (const fs::path& p : Expand(spec.substr(equals + 1), "--camera " + id)) {
      out[index[id]].images.push_back(p);
    }
  }
  return out;
}

int RunCalibrate(const CalibrateArguments& args) {
  const targets::CalibrationBoard board = targets::ReadCalibrationBoard(args.input);
  const std::vector<calibrate::CameraPhotographs> photographs = Photographs(args.cameras);
  OutputPolicy policy{args.force, {args.input}};
  for (const auto& c : photographs) {
    policy.inputs.insert(policy.inputs.end(), c.images.begin(), c.images.end());
  }
  CheckOutputDirectory(args.output, policy);  // before the work, not after it
  calibrate::CalibrationOptions options;
  options.model = calibrate::ParseCalibrationModel(args.model, "--model");
  options.pixel_pitch_m = args.pixel_pitch_um / 1e6;  // 5 / 1e6 is the double nearest 5e-6
  options.sigma_px = args.sigma_px;
  options.data_snooping = !args.no_snooping;
  options.rig = !args.no_rig;
  const Reporter reporter = StderrReporter(args.quiet);

  std::vector<std::string> warnings;
  const auto views = calibrate::DetectBoardViews(board, photographs, reporter, &warnings);
  calibrate::BoardCalibration result = calibrate::CalibrateCameras(board, views, options, reporter);
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
  const auto written = WriteOutput(args.output, policy, [&](const fs::path& temporary) {
    return calibrate::WriteCalibrationFiles(result, temporary);
  });

  fmt::print("board {} ({} × {} inner corners), model {}\n", board.name, board.columns, board.rows,
             calibrate::CalibrationModelName(options.model));
  for (const calibrate::CameraResult& c : result.cameras) {
    // OpenCV's figures of a sheared camera leave the shear out: for the terminal only.
    Model::ParameterVector p = c.adjustment.cameras[0].model.parameters();
    p[Model::kB2] = 0.0;
    const auto cv = camera::OpenCvIntrinsicsFrom(Model(p), *c.calibration.sensor);
    fmt::print(
        "  camera {}: {} of {} photographs, sigma0 {:.3f}, RMS {:.4f} px, {} snooped; fx {:.2f} "
        "fy {:.2f} cx {:.2f} cy {:.2f} px, k1 {:.4f} k2 {:.4f} p1 {:.5f} p2 {:.5f} k3 {:.4f}\n",
        c.id, c.adjustment.images.size(), c.images.size(), c.adjustment.statistics.sigma0, c.rms_px,
        c.adjustment.removed.size(), cv.fx_px, cv.fy_px, cv.cx_px, cv.cy_px, cv.dist_coeffs[0],
        cv.dist_coeffs[1], cv.dist_coeffs[2], cv.dist_coeffs[3], cv.dist_coeffs[4]);
  }
  if (result.rig) {
    for (const calibrate::RigCameraResult& c : result.rig->cameras) {
      const Eigen::VectorXd s = c.covariance.diagonal().cwiseSqrt();
      fmt::print(
          "  rig {} from {}: baseline {:.4f} {}, t ({:.4f} ± {:.4f}, {:.4f} ± {:.4f}, {:.4f} ± "
          "{:.4f}), rotation {:.3f}°, sigma0 {:.3f}\n",
          c.id, result.rig->reference_id, c.cam_from_ref.OriginOfBInA().norm(),
          board.LengthUnitName(), c.cam_from_ref.translation.x(), s[3],
          c.cam_from_ref.translation.y(), s[4], c.cam_from_ref.translation.z(), s[5],
          Eigen::AngleAxisd(c.cam_from_ref.rotation).angle() / kDegree, result.rig->sigma0);
    }
  }
  for (const std::string& w : result.warnings) fmt::print("  warning: {}\n", w);
  for (const auto& path : written) fmt::print("  wrote {}\n", path.string());
  return kExitSuccess;
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<CalibrateArguments>();
  CLI::App* command = app.add_subcommand(
      "calibrate",
      "Cameras and rigs from photographs of a calibration board (docs/calibration.md)");
  command
      ->add_option("-b,--board", args->input,
                   "board definition (schema: rtcal/targets/calibration_board.h)")
      ->required();
  command
      ->add_option("-c,--camera", args->cameras,
                   "ID=IMAGES: a camera's photographs, a file or a quoted pattern "
                   "('data/left*.jpg'); repeat for more files or cameras. Photograph k of each "
                   "camera is exposure k of the rig")
      ->required();
  command->add_option("-o,--output", args->output, "output directory")->required();
  command->add_option("--model", args->model,
                      "brown (default: c x0 y0 K1 K2 K3 P1 P2), brown+aspect (and B1: fx != fy) "
                      "or brown+affinity (and B1, B2; no OpenCV file)");
  command
      ->add_option("--pixel-pitch-um", args->pixel_pitch_um,
                   "pixel pitch, micrometres (default 5, nominal: the pixel values do not "
                   "depend on it)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--sigma-px", args->sigma_px,
                   "a-priori sigma of a corner, pixels (default 0.1; rescaled by the first "
                   "adjustment's sigma0)")
      ->check(CLI::PositiveNumber);
  command->add_flag("--no-snooping", args->no_snooping, "no data snooping");
  command->add_flag("--no-rig", args->no_rig, "calibrate the cameras one by one, no rig");
  AddForceFlag(command, args->force);
  command->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  command->callback([args, &run] { run = [args] { return RunCalibrate(*args); }; });
}

}  // namespace rtcal::app
