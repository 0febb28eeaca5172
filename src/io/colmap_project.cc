#include "rtcal/io/colmap_project.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include <fmt/format.h>

#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/option_check.h"
#include "rtcal/core/output_directory.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {

namespace fs = std::filesystem;
using camera::CollinearityModel;
using camera::DigitalSensor;
using camera::OpenCvIntrinsics;

namespace {

// OpenCV's intrinsics of a COLMAP camera of one of the exact models, in COLMAP's pixels.
std::optional<OpenCvIntrinsics> IntrinsicsOf(const ColmapCamera& camera, std::string* problem) {
  const std::vector<double>& p = camera.params;
  OpenCvIntrinsics in;
  const std::string& m = camera.model;
  if (m == "SIMPLE_PINHOLE" || m == "SIMPLE_RADIAL" || m == "RADIAL") {
    in.fx_px = in.fy_px = p[0];
    in.cx_px = p[1];
    in.cy_px = p[2];
    if (m != "SIMPLE_PINHOLE") in.dist_coeffs[0] = p[3];
    if (m == "RADIAL") in.dist_coeffs[1] = p[4];
    return in;
  }
  if (m == "PINHOLE" || m == "OPENCV" || m == "FULL_OPENCV") {
    in.fx_px = p[0];
    in.fy_px = p[1];
    in.cx_px = p[2];
    in.cy_px = p[3];
    if (m == "PINHOLE") return in;
    in.dist_coeffs[0] = p[4];  // k1
    in.dist_coeffs[1] = p[5];  // k2
    in.dist_coeffs[2] = p[6];  // p1
    in.dist_coeffs[3] = p[7];  // p2
    if (m == "OPENCV") return in;
    in.dist_coeffs[4] = p[8];  // k3
    if (p[9] != 0.0 || p[10] != 0.0 || p[11] != 0.0) {
      *problem = fmt::format(
          "FULL_OPENCV's rational terms must be 0 (rtcal's model has no counterpart); got k4 = "
          "{}, k5 = {}, k6 = {}",
          p[9], p[10], p[11]);
      return std::nullopt;
    }
    return in;
  }
  *problem = fmt::format(
      "COLMAP camera model {} has no exact counterpart in rtcal's collinearity model; expected "
      "SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV or FULL_OPENCV",
      m);
  return std::nullopt;
}

void CheckImportOptions(const ColmapImportOptions& o) {
  const OptionCheck require;
  require(std::isfinite(o.pixel_pitch_m) && o.pixel_pitch_m > 0, "pixel_pitch_m", "> 0",
          o.pixel_pitch_m);
  require(std::isfinite(o.sigma_px) && o.sigma_px > 0, "sigma_px", "> 0", o.sigma_px);
  require(std::isfinite(o.f_number) && o.f_number >= 0, "f_number", ">= 0 (0: not stated)",
          o.f_number);
}

}  // namespace

camera::CameraCalibration CalibrationFromColmap(const ColmapCamera& colmap,
                                                const ColmapImportOptions& options,
                                                const std::string& cameras_file) {
  CheckImportOptions(options);
  const InputLocation where{cameras_file, colmap.line, 0, "MODEL"};
  if (ColmapParameterCount(colmap.model) < 0 ||
      colmap.params.size() != static_cast<std::size_t>(ColmapParameterCount(colmap.model))) {
    throw InputError(fmt::format("camera {}: model {} with {} parameters", colmap.id, colmap.model,
                                 colmap.params.size()),
                     where);
  }
  std::string problem;
  std::optional<OpenCvIntrinsics> in = IntrinsicsOf(colmap, &problem);
  if (!in) throw InputError(fmt::format("camera {}: {}", colmap.id, problem), where);
  in->cx_px -= 0.5;  // COLMAP's pixel corner → rtcal's pixel centre
  in->cy_px -= 0.5;

  camera::CameraCalibration calibration;
  calibration.source = cameras_file;
  calibration.name = fmt::format("colmap-camera-{}", colmap.id);
  calibration.description =
      fmt::format("COLMAP camera {} ({} model), imported with a pixel pitch of {} um", colmap.id,
                  colmap.model, options.pixel_pitch_m * 1e6);
  calibration.kind = camera::CameraKind::kDigital;
  calibration.f_number = options.f_number;
  calibration.interior_status = camera::ValueStatus::kCalibrated;
  calibration.distortion_status = camera::ValueStatus::kCalibrated;
  // The camera file's limits (rtcal/camera/camera_calibration.h): checked here, at the camera's
  // line, rather than when the imported project's camera files are written.
  constexpr std::uint64_t kLargestSide = 1000000;
  if (colmap.width > kLargestSide || colmap.height > kLargestSide) {
    throw InputError(
        fmt::format("camera {}: an image of {} × {} pixels; expected at most {} a side", colmap.id,
                    colmap.width, colmap.height, kLargestSide),
        {cameras_file, colmap.line, 0, "WIDTH"});
  }
  try {
    calibration.sensor.emplace(static_cast<int>(colmap.width), static_cast<int>(colmap.height),
                               options.pixel_pitch_m, options.pixel_pitch_m);
    calibration.model = camera::ModelFromOpenCvIntrinsics(*in, *calibration.sensor);
  } catch (const InvalidArgumentError& error) {
    throw InputError(fmt::format("camera {}: {}", colmap.id, error.what()),
                     {cameras_file, colmap.line, 0, "PARAMS"});
  }
  const double c = calibration.model.c_m();
  if (c < 1e-3 || c > 10.0) {
    throw InputError(
        fmt::format("camera {}: a focal length of {} px at a pixel pitch of {} um is a principal "
                    "distance of {} mm, outside 1 mm … 10 m; give the sensor's pitch "
                    "(--pixel-pitch-um)",
                    colmap.id, colmap.params[0], options.pixel_pitch_m * 1e6, c * 1e3),
        {cameras_file, colmap.line, 0, "PARAMS[0]"});
  }
  return calibration;
}

ColmapCamera ColmapCameraFrom(std::uint32_t id, const CollinearityModel& model,
                              const DigitalSensor& sensor) {
  const OpenCvIntrinsics in = camera::OpenCvIntrinsicsFrom(model, sensor);  // throws for B2
  const auto& d = in.dist_coeffs;                                           // k1 k2 p1 p2 k3
  const double cx = in.cx_px + 0.5;  // rtcal's pixel centre → COLMAP's pixel corner
  const double cy = in.cy_px + 0.5;
  ColmapCamera camera;
  camera.id = id;
  camera.width = static_cast<std::uint64_t>(sensor.width_px());
  camera.height = static_cast<std::uint64_t>(sensor.height_px());
  const bool square = in.fx_px == in.fy_px;
  const bool decentring = d[2] != 0.0 || d[3] != 0.0;
  if (d[4] != 0.0) {
    camera.model = "FULL_OPENCV";
    camera.params = {in.fx_px, in.fy_px, cx, cy, d[0], d[1], d[2], d[3], d[4], 0.0, 0.0, 0.0};
  } else if (decentring || (!square && (d[0] != 0.0 || d[1] != 0.0))) {
    camera.model = "OPENCV";
    camera.params = {in.fx_px, in.fy_px, cx, cy, d[0], d[1], d[2], d[3]};
  } else if (!square) {
    camera.model = "PINHOLE";
    camera.params = {in.fx_px, in.fy_px, cx, cy};
  } else if (d[1] != 0.0) {
    camera.model = "RADIAL";
    camera.params = {in.fx_px, cx, cy, d[0], d[1]};
  } else if (d[0] != 0.0) {
    camera.model = "SIMPLE_RADIAL";
    camera.params = {in.fx_px, cx, cy, d[0]};
  } else {
    camera.model = "SIMPLE_PINHOLE";
    camera.params = {in.fx_px, cx, cy};
  }
  return camera;
}

ColmapImport ProjectFromColmap(const ColmapModel& model, const fs::path& directory,
                               const ColmapImportOptions& options) {
  CheckImportOptions(options);
  const std::string cameras_file = (directory / "cameras.txt").string();
  ColmapImport imported;
  Project& project = imported.project;
  project.name = options.project_name;
  project.description =
      fmt::format("Imported from the COLMAP text model in {}", directory.string());
  project.adjustment.datum.kind = adjust::DatumKind::kInnerConstraints;

  // A point takes part when it is seen in two images or more (a second sighting in one image
  // is not an observation rtcal can take).
  std::unordered_map<std::uint64_t, int> images_seeing;
  for (const ColmapImage& image : model.images) {
    std::set<std::int64_t> seen;
    for (const ColmapPoint2D& point : image.points) {
      if (point.point3d_id >= 0 && seen.insert(point.point3d_id).second) {
        ++images_seeing[static_cast<std::uint64_t>(point.point3d_id)];
      }
    }
  }
  for (const ColmapPoint3D& point : model.points) {
    const auto count = images_seeing.find(point.id);
    (count != images_seeing.end() && count->second >= 2 ? imported.points
                                                        : imported.points_dropped) += 1;
  }

  std::map<std::uint32_t, const ColmapCamera*> cameras;
  for (const ColmapCamera& camera : model.cameras) cameras[camera.id] = &camera;
  std::set<std::uint32_t> used_cameras;
  std::set<std::string> stems;
  for (const ColmapImage& image : model.images) {
    ProjectImage out;
    out.id = image.name;
    out.camera_id = std::to_string(image.camera_id);
    out.frame = MeasurementFrame::kPixels;
    out.sigma = options.sigma_px;
    std::set<std::int64_t> seen;
    for (const ColmapPoint2D& point : image.points) {
      if (point.point3d_id < 0) {
        ++imported.observations_unmatched;
        continue;
      }
      const auto count = images_seeing.find(static_cast<std::uint64_t>(point.point3d_id));
      if (count == images_seeing.end() || count->second < 2 ||
          !seen.insert(point.point3d_id).second) {
        ++imported.observations_dropped;
        continue;
      }
      ImagePointRecord record;
      record.point_id = std::to_string(point.point3d_id);
      record.xy = point.xy - Eigen::Vector2d::Constant(0.5);
      out.points.push_back(std::move(record));
    }
    if (out.points.empty()) {
      ++imported.images_dropped;
      continue;
    }
    imported.observations += static_cast<int>(out.points.size());
    out.measurements_path =
        fs::path("measurements") / (UniqueFileStem(image.name, "image", stems) + ".csv");
    used_cameras.insert(image.camera_id);
    project.images.push_back(std::move(out));
  }
  if (project.images.empty()) {
    throw InputError("no 3-D point of the model is seen in two images; nothing to adjust",
                     {(directory / "images.txt").string(), 0, 0, ""});
  }
  for (std::uint32_t id : used_cameras) {
    ProjectCamera camera;
    camera.id = std::to_string(id);
    const auto colmap_camera = cameras.find(id);
    if (colmap_camera == cameras.end()) {
      throw InputError(fmt::format("an image names camera {}, which the model does not list", id),
                       {cameras_file, 0, 0, ""});
    }
    camera.calibration = CalibrationFromColmap(*colmap_camera->second, options, cameras_file);
    camera.calibration_path = fs::path("cameras") / (camera.id + ".yaml");
    camera.self_calibration = options.self_calibration;
    project.cameras.push_back(std::move(camera));
  }
  return imported;
}

std::vector<fs::path> WriteImportedProject(const ColmapImport& imported,
                                           const fs::path& directory) {
  Project project = imported.project;
  std::vector<fs::path> files;
  for (ProjectCamera& camera : project.cameras) {
    std::error_code error;
    camera.calibration_path = fs::absolute(directory / camera.calibration_path, error);
    if (!error) fs::create_directories(camera.calibration_path.parent_path(), error);
    if (error) {
      throw OutputError(fmt::format("cannot create the directory: {}", error.message()),
                        (directory / "cameras").string());
    }
    camera::WriteCameraCalibration(camera.calibration, camera.calibration_path);
    files.push_back(camera.calibration_path);
  }
  const fs::path project_file = directory / "project.yaml";
  WriteProject(project, project_file);
  for (const ProjectImage& image : project.images) {
    files.push_back(directory / image.measurements_path);
  }
  files.push_back(project_file);
  return files;
}

// --- Export ----------------------------------------------------------------------------------

namespace {

// As the camera files bound a digital sensor's side.
constexpr double kMaxPlatePixels = 1e6;

DigitalSensor PixelGridOf(const camera::CameraCalibration& calibration,
                          const ColmapExportOptions& options) {
  if (calibration.sensor) return *calibration.sensor;
  const double pitch = options.plate_pixel_pitch_m;
  OptionCheck()(std::isfinite(pitch) && pitch > 0, "plate_pixel_pitch_m", "> 0", pitch);
  // In doubles first: a large plate at a fine pitch would overflow the int pixel counts.
  const Eigen::Vector2d pixels = (calibration.format_size_m() / pitch).array().ceil();
  OptionCheck()(pixels.maxCoeff() <= kMaxPlatePixels, "plate_pixel_pitch_m",
                "a pitch giving at most 1000000 pixels a side of the plate's format",
                fmt::format("{} m, {:.4g} pixels", pitch, pixels.maxCoeff()));
  return DigitalSensor(std::max(1, static_cast<int>(pixels.x())),
                       std::max(1, static_cast<int>(pixels.y())), pitch, pitch);
}

// The COLMAP ids of the points: the rtcal ids themselves where every one is a whole number COLMAP
// can hold, else 1, 2, … in order.
std::vector<std::uint64_t> ColmapPointIds(const std::vector<std::string>& ids) {
  std::vector<std::uint64_t> numbers;
  std::set<std::uint64_t> distinct;
  for (const std::string& id : ids) {
    const std::optional<std::uint64_t> number = ParseUnsigned(id);
    if (!number || *number > static_cast<std::uint64_t>(INT64_MAX) ||
        id != std::to_string(*number) || !distinct.insert(*number).second) {
      numbers.clear();
      for (std::size_t k = 0; k < ids.size(); ++k) numbers.push_back(k + 1);
      return numbers;
    }
    numbers.push_back(*number);
  }
  return numbers;
}

std::string ColmapName(const std::string& id, std::set<std::string>& taken) {
  std::string name;
  // Every character the COLMAP reader splits at (colmap_text.cc) becomes '_'.
  for (char c : id) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    name += space ? '_' : c;
  }
  if (name.empty()) name = "image";
  std::string unique = name;
  for (int k = 2; !taken.insert(unique).second; ++k) unique = fmt::format("{}-{}", name, k);
  return unique;
}

}  // namespace

std::string ColmapExportRefusal(const Project& project) {
  for (const ProjectCamera& camera : project.cameras) {
    const bool free_shear =
        std::find(camera.self_calibration.begin(), camera.self_calibration.end(),
                  CollinearityModel::kB2) != camera.self_calibration.end();
    if (free_shear || camera.calibration.model.parameters()[CollinearityModel::kB2] != 0.0) {
      return fmt::format("camera '{}' has {} shear B2, which no COLMAP camera model has", camera.id,
                         free_shear ? "a free" : "a");
    }
  }
  return {};
}

ColmapExport ColmapFromAdjustment(const Project& project, const adjust::Network& network,
                                  const adjust::AdjustmentResult& result,
                                  const ColmapExportOptions& options) {
  if (result.cameras.size() != network.cameras.size() ||
      result.images.size() != network.images.size()) {
    throw InvalidArgumentError("result", "an adjustment of the network given",
                               "other cameras or images");
  }
  ColmapExport out;
  std::unordered_map<std::string, std::uint32_t> camera_ids;
  std::unordered_map<std::string, DigitalSensor> sensors;
  for (std::size_t c = 0; c < network.cameras.size(); ++c) {
    const std::string& id = network.cameras[c].id;
    const ProjectCamera* calibration = FindBy(project.cameras, &ProjectCamera::id, id);
    if (!calibration || result.cameras[c].id != id) {
      throw InvalidArgumentError("network", "the cameras of the project", "camera " + id);
    }
    const DigitalSensor sensor = PixelGridOf(calibration->calibration, options);
    const auto colmap_id = static_cast<std::uint32_t>(c + 1);
    out.model.cameras.push_back(ColmapCameraFrom(colmap_id, result.cameras[c].model, sensor));
    camera_ids.emplace(id, colmap_id);
    sensors.emplace(id, sensor);
  }

  // Points with image points, in the adjustment's order.
  std::unordered_map<std::string, std::size_t> point_index;
  for (std::size_t p = 0; p < result.points.size(); ++p) point_index[result.points[p].id] = p;
  // The residuals of the observations used, and which data snooping removed.
  std::vector<Eigen::Vector2d> residual(network.image_points.size(), Eigen::Vector2d::Zero());
  std::vector<bool> removed(network.image_points.size(), false);
  for (const adjust::Residual& r : result.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    if (r.index < 0 || static_cast<std::size_t>(r.index) >= residual.size() || r.component < 0 ||
        r.component > 1) {
      throw InvalidArgumentError("result", "residuals of the network's image points",
                                 fmt::format("image point {}", r.index));
    }
    residual[r.index][r.component] = r.residual;
  }
  for (const adjust::RemovedObservation& r : result.removed) {
    if (r.kind == adjust::ObservationKind::kImagePoint && r.index >= 0 &&
        static_cast<std::size_t>(r.index) < removed.size()) {
      removed[r.index] = true;
    }
  }
  // A point is exported when an image point of it was used (not removed by data snooping).
  std::vector<bool> imaged(result.points.size(), false);
  for (std::size_t k = 0; k < network.image_points.size(); ++k) {
    const auto p = point_index.find(network.image_points[k].point_id);
    if (p != point_index.end() && !removed[k]) imaged[p->second] = true;
  }
  std::vector<int> colmap_point(result.points.size(), -1);  // index into out.model.points
  for (std::size_t p = 0; p < result.points.size(); ++p) {
    if (!imaged[p]) continue;
    colmap_point[p] = static_cast<int>(out.model.points.size());
    out.point_ids.push_back(result.points[p].id);
    ColmapPoint3D point;
    point.xyz = result.points[p].point_in_world;
    point.rgb = {128, 128, 128};
    out.model.points.push_back(std::move(point));
  }
  const std::vector<std::uint64_t> point_ids = ColmapPointIds(out.point_ids);
  for (std::size_t k = 0; k < point_ids.size(); ++k) out.model.points[k].id = point_ids[k];

  std::unordered_map<std::string, std::size_t> image_index;
  std::set<std::string> names;
  for (std::size_t i = 0; i < network.images.size(); ++i) {
    const adjust::Image& image = network.images[i];
    if (result.images[i].id != image.id) {
      throw InvalidArgumentError("result", "the network's images in its order",
                                 "image " + result.images[i].id);
    }
    image_index[image.id] = i;
    ColmapImage colmap;
    colmap.id = static_cast<std::uint32_t>(i + 1);
    colmap.cam_from_world = result.images[i].cam_from_world;
    const auto camera_id = camera_ids.find(image.camera_id);
    if (camera_id == camera_ids.end()) {
      throw InvalidArgumentError("network", "images of its cameras", "camera " + image.camera_id);
    }
    colmap.camera_id = camera_id->second;
    colmap.name = ColmapName(image.id, names);
    out.model.images.push_back(std::move(colmap));
  }
  std::vector<double> error_sum(out.model.points.size(), 0.0);
  for (std::size_t k = 0; k < network.image_points.size(); ++k) {
    const adjust::ImagePointObservation& observation = network.image_points[k];
    const auto i = image_index.find(observation.image_id);
    if (i == image_index.end()) {
      throw InvalidArgumentError("network", "image points of its images",
                                 "image " + observation.image_id);
    }
    const DigitalSensor& sensor = sensors.find(network.images[i->second].camera_id)->second;
    ColmapImage& image = out.model.images[i->second];
    ColmapPoint2D point;
    point.xy = sensor.PixelFromImage(observation.point_in_image_m) + Eigen::Vector2d::Constant(0.5);
    const auto p = point_index.find(observation.point_id);
    const int colmap_index = p == point_index.end() ? -1 : colmap_point[p->second];
    if (colmap_index >= 0 && !removed[k]) {
      ColmapPoint3D& point3d = out.model.points[colmap_index];
      point.point3d_id = static_cast<std::int64_t>(point3d.id);
      point3d.track.push_back({image.id, static_cast<std::uint32_t>(image.points.size())});
      const Eigen::Vector2d v_px(residual[k].x() / sensor.pitch_x_m(),
                                 residual[k].y() / sensor.pitch_y_m());
      error_sum[colmap_index] += v_px.norm();
    }
    image.points.push_back(point);
  }
  for (std::size_t k = 0; k < out.model.points.size(); ++k) {
    ColmapPoint3D& point = out.model.points[k];
    point.error =
        point.track.empty() ? -1.0 : error_sum[k] / static_cast<double>(point.track.size());
  }
  return out;
}

}  // namespace rtcal::io
