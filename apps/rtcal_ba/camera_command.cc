// rtcal_ba camera convert: a camera calibration from one program's file into another's.
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/camera_formats.h"

#include "commands.h"

namespace rtcal::app {
namespace {

namespace fs = std::filesystem;

enum class Target { kRtcalCamera, kOpenCv };

struct ConvertArguments {
  std::string input;
  std::string output;
  std::string to;  // empty: from the names (see the option's help)
  double pixel_pitch_um = 0.0;
  double pixel_pitch_y_um = 0.0;
  std::string name;
  double f_number = 0.0;
  std::string unit = "mm";
  bool force = false;
};

// What to write: --to, else .xml OpenCV's, else (.yaml, .yml) the other side of the input.
Target OutputFormat(const ConvertArguments& args, io::CameraFileFormat input) {
  if (args.to == "opencv") return Target::kOpenCv;
  if (args.to == "rtcal-camera") return Target::kRtcalCamera;
  std::string extension = fs::path(args.output).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".xml") return Target::kOpenCv;
  if (extension == ".yaml" || extension == ".yml") {
    return input == io::CameraFileFormat::kRtcalCamera ? Target::kOpenCv : Target::kRtcalCamera;
  }
  throw InvalidArgumentError("OUTPUT " + args.output, "named .yaml, .yml or .xml",
                             "'" + fs::path(args.output).extension().string() + "'");
}

// The input may be neither overwritten nor, without --force, any other existing file.
void CheckOutput(const ConvertArguments& args) {
  std::error_code error;
  if (fs::equivalent(args.input, args.output, error) ||
      fs::weakly_canonical(args.input, error) == fs::weakly_canonical(args.output, error)) {
    throw InputError("OUTPUT is the input file; a conversion never overwrites its input",
                     {args.output, 0, 0, ""});
  }
  if (fs::exists(args.output, error) && !args.force) {
    throw InputError("the output file exists; use --force to replace it", {args.output, 0, 0, ""});
  }
}

int RunConvert(const ConvertArguments& args) {
  CheckOutput(args);
  const io::CameraFileFormat input = io::DetectCameraFileFormat(args.input);
  const Target target = OutputFormat(args, input);
  io::CameraImportOptions options;
  options.pixel_pitch_x_m = args.pixel_pitch_um * kMicrometre;
  options.pixel_pitch_y_m = args.pixel_pitch_y_um * kMicrometre;
  options.name = args.name;
  options.f_number = args.f_number;
  if (input != io::CameraFileFormat::kRtcalCamera && !(args.pixel_pitch_um > 0.0)) {
    fmt::print(std::cerr,
               "rtcal_ba camera convert: {} is an {} file, which gives no pixel size: "
               "--pixel-pitch-um is needed\n",
               args.input, io::CameraFileFormatName(input));
    return kExitUsage;
  }
  camera::CameraCalibration calibration = io::ReadAnyCameraCalibration(args.input, options);
  if (!args.name.empty()) calibration.name = args.name;
  if (args.f_number > 0.0) calibration.f_number = args.f_number;

  if (target == Target::kOpenCv) {
    io::WriteOpenCvCalibration(calibration, args.output);
  } else {
    camera::CameraFileUnits units;
    units.length = ParseLengthUnit(args.unit, "--unit");
    camera::WriteCameraCalibration(calibration, args.output, units);
  }
  const io::CameraFileFormat written =
      target == Target::kRtcalCamera ? io::CameraFileFormat::kRtcalCamera
      : io::OpenCvStorageFormatOf(args.output) == io::OpenCvStorageFormat::kXml
          ? io::CameraFileFormat::kOpenCvXml
          : io::CameraFileFormat::kOpenCvYaml;
  fmt::print("camera {} ({} camera, c = {:.4f} mm)\n  read  {} ({})\n  wrote {} ({})\n",
             calibration.name, camera::CameraKindName(calibration.kind),
             calibration.model.c_m() / kMillimetre, args.input, io::CameraFileFormatName(input),
             args.output, io::CameraFileFormatName(written));
  return kExitSuccess;
}

}  // namespace

void AddCameraCommands(CLI::App& app, std::function<int()>& run) {
  CLI::App* camera =
      app.add_subcommand("camera",
                         "Camera calibration files: convert between rtcal's, OpenCV's "
                         "and Agisoft Metashape's");
  camera->require_subcommand(1);
  auto args = std::make_shared<ConvertArguments>();
  CLI::App* convert = camera->add_subcommand(
      "convert",
      "Convert a camera calibration: rtcal-camera YAML (rtcal/camera/camera_calibration.h), "
      "OpenCV FileStorage YAML or XML, Agisoft Metashape XML (input only); the formats "
      "(rtcal/io/camera_formats.h) are told by name and content");
  AddInputFile(convert, "input", args->input, "camera file to read");
  convert->add_option("output", args->output, "camera file to write (never the input)")->required();
  convert
      ->add_option("-t,--to", args->to,
                   "what to write: rtcal-camera or opencv (default: opencv for .xml; for .yaml "
                   "and .yml the other side of the input: opencv from an rtcal camera, "
                   "rtcal-camera from the others)")
      ->check(CLI::IsMember({"rtcal-camera", "opencv"}));
  convert
      ->add_option("--pixel-pitch-um", args->pixel_pitch_um,
                   "pixel pitch in µm (columns); needed to read OpenCV's and Metashape's files, "
                   "which give none")
      ->check(CLI::PositiveNumber);
  convert
      ->add_option("--pixel-pitch-y-um", args->pixel_pitch_y_um,
                   "pixel pitch of the rows in µm (default: --pixel-pitch-um, square pixels)")
      ->check(CLI::PositiveNumber);
  convert->add_option("--name", args->name,
                      "the camera's name (default: the input's, or its file "
                      "name without extension)");
  convert->add_option("--f-number", args->f_number, "the lens's f-number, when the input has none")
      ->check(CLI::PositiveNumber);
  convert
      ->add_option("--unit", args->unit,
                   "length unit of an rtcal-camera output: mm, um or m (pixel pitch in um)")
      ->check(CLI::IsMember({"mm", "um", "m"}));
  convert->add_flag("-f,--force", args->force, "replace an existing output file (never the input)");
  convert->callback([args, &run] { run = [args] { return RunConvert(*args); }; });
}

}  // namespace rtcal::app
