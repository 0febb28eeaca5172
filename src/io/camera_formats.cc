// What the readers of other programs' camera files share, and telling the formats apart
// (rtcal/io/camera_formats.h).
#include "rtcal/io/camera_formats.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <regex>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/input_file.h"
#include "rtcal/core/option_check.h"

#include "io/camera_import.h"

namespace rtcal::io {

namespace detail {

void CheckImportOptions(const CameraImportOptions& o) {
  const OptionCheck require;
  require(o.pixel_pitch_x_m > 0.0 && std::isfinite(o.pixel_pitch_x_m), "pixel pitch x",
          "finite and > 0 m (the file gives none)", o.pixel_pitch_x_m);
  require(o.pixel_pitch_y_m >= 0.0 && std::isfinite(o.pixel_pitch_y_m), "pixel pitch y",
          "finite and > 0 m, or 0 for square pixels", o.pixel_pitch_y_m);
  require(o.f_number >= 0.0 && std::isfinite(o.f_number), "f-number",
          "finite and > 0, or 0 for not stated", o.f_number);
}

camera::DigitalSensor ImportedSensor(int width_px, int height_px,
                                     const CameraImportOptions& options) {
  const double y =
      options.pixel_pitch_y_m > 0.0 ? options.pixel_pitch_y_m : options.pixel_pitch_x_m;
  return camera::DigitalSensor(width_px, height_px, options.pixel_pitch_x_m, y);
}

camera::CameraCalibration ImportedCalibration(const camera::CollinearityModel& model,
                                              const camera::DigitalSensor& sensor,
                                              const CameraImportOptions& options,
                                              const std::string& source, const char* format,
                                              const InputLocation& where) {
  // The range an rtcal-camera file accepts (camera_calibration.h): beyond it the import could not
  // be written as one, and the likely cause is the pitch, not the file.
  const double c = model.c_m();
  if (c < 1e-3 || c > 10.0) {
    throw InputError(fmt::format("the focal length gives a principal distance of {} m with the "
                                 "pixel pitch {} m, outside 1 mm … 10 m; is the pitch right?",
                                 c, sensor.pitch_y_m()),
                     where);
  }
  camera::CameraCalibration calibration;
  calibration.source = source;
  calibration.name =
      options.name.empty() ? std::filesystem::path(source).stem().string() : options.name;
  calibration.description = fmt::format("imported from the {} file {}", format, source);
  calibration.kind = camera::CameraKind::kDigital;
  calibration.f_number = options.f_number;
  calibration.model = model;
  calibration.interior_status = options.status;
  calibration.distortion_status = options.status;
  calibration.sensor = sensor;
  return calibration;
}

}  // namespace detail

const char* CameraFileFormatName(CameraFileFormat format) noexcept {
  static constexpr const char* kNames[] = {"rtcal-camera", "OpenCV YAML", "OpenCV XML",
                                           "Agisoft Metashape XML"};
  return EnumName<CameraFileFormat::kMetashapeXml>(kNames, format, "?");
}

namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

OpenCvStorageFormat OpenCvStorageFormatOf(const std::filesystem::path& path) {
  const std::string extension = LowerExtension(path);
  if (extension == ".yml" || extension == ".yaml") return OpenCvStorageFormat::kYaml;
  if (extension == ".xml") return OpenCvStorageFormat::kXml;
  throw InvalidArgumentError("OpenCV calibration file " + path.string(),
                             "named .yml, .yaml (YAML) or .xml (XML)",
                             "'" + path.extension().string() + "'");
}

CameraFileFormat DetectCameraFileFormat(const std::filesystem::path& path) {
  const std::string extension = LowerExtension(path);
  const char* what = "camera calibration file";
  if (extension == ".yml" || extension == ".yaml") {
    // The one key every rtcal-camera file has, at the top level; OpenCV's files never have it.
    static const std::regex rtcal_camera(
        R"((^|\n)format:[ \t]*["']?rtcal-camera["']?[ \t]*(#|\r|\n|$))");
    return std::regex_search(ReadRegularFile(path, what), rtcal_camera)
               ? CameraFileFormat::kRtcalCamera
               : CameraFileFormat::kOpenCvYaml;
  }
  if (extension == ".xml") {
    const std::string text = ReadRegularFile(path, what);
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      throw InputError(fmt::format("XML syntax error: {}", document.ErrorStr()),
                       {path.string(), document.ErrorLineNum(), 0, ""});
    }
    const tinyxml2::XMLElement* root = document.RootElement();
    const std::string name = root ? root->Name() : "";
    if (name == "opencv_storage") return CameraFileFormat::kOpenCvXml;
    if (name == "calibration") return CameraFileFormat::kMetashapeXml;
    throw InputError(
        fmt::format("expected the root element <opencv_storage> (an OpenCV calibration) or "
                    "<calibration> (an Agisoft Metashape calibration), got <{}>",
                    name),
        {path.string(), root ? root->GetLineNum() : 0, 0, ""});
  }
  throw InputError(fmt::format("a camera calibration file is named .yaml or .yml (rtcal-camera or "
                               "OpenCV) or .xml (OpenCV or Agisoft Metashape), got '{}'",
                               path.extension().string()),
                   {path.string(), 0, 0, ""});
}

camera::CameraCalibration ReadAnyCameraCalibration(const std::filesystem::path& path,
                                                   const CameraImportOptions& options) {
  switch (DetectCameraFileFormat(path)) {
    case CameraFileFormat::kRtcalCamera:
      return camera::LoadCameraCalibration(path.string());
    case CameraFileFormat::kOpenCvYaml:
    case CameraFileFormat::kOpenCvXml:
      return ReadOpenCvCalibration(path, options);
    case CameraFileFormat::kMetashapeXml:
      return ReadMetashapeCalibration(path, options);
  }
  throw InternalError("DetectCameraFileFormat returned an unknown format");
}

}  // namespace rtcal::io
