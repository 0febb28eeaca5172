#include "rtcal/io/project.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/geo/site_frame.h"

#include "io/surface_fields.h"
#include "io/text_table.h"
#include "io/yaml_field.h"

namespace rtcal::io {
namespace {

using Parameter = camera::CollinearityModel::Parameter;
using adjust::kFreeAxis;

// ---------------------------------------------------------------------------------------------
// Reading

// The unit of a suffixed coordinate column: a length unit, or "px" when `pixels`.
double UnitFactor(const TextTable& table, int column, const std::string& suffix, bool pixels) {
  const InputLocation where{table.path, table.header_line, column + 1,
                            table.columns[static_cast<std::size_t>(column)]};
  if (pixels) {
    if (suffix != "px") {
      throw InputError(fmt::format("pixel measurements need the unit suffix _px, got '{}'", suffix),
                       where);
    }
    return 1.0;
  }
  if (suffix.empty()) {
    throw InputError("the column has no unit suffix, expected one such as _mm", where);
  }
  try {
    return MetresPer(ParseLengthUnit(suffix));
  } catch (const InvalidArgumentError&) {
    throw InputError(
        fmt::format("unit suffix '{}' is not a length unit (m, mm, um, ft, in)", suffix), where);
  }
}

struct UnitColumn {
  int index = -1;
  double factor = 1.0;  // to metres (or pixels)
};

UnitColumn FindUnitColumn(const TextTable& table, const std::string& name, bool pixels,
                          bool required) {
  std::string suffix;
  UnitColumn column;
  column.index = table.Find(name, &suffix);
  if (column.index < 0) {
    if (!required) return column;
    throw InputError(
        fmt::format("header has no '{0}' column, expected '{0}_{1}'", name, pixels ? "px" : "mm"),
        {table.path, table.header_line, 0, ""});
  }
  column.factor = UnitFactor(table, column.index, suffix, pixels);
  return column;
}

int RequireIdColumn(const TextTable& table, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const int column = table.Find(name);
    if (column >= 0 && table.columns[static_cast<std::size_t>(column)] == name) return column;
  }
  throw InputError(fmt::format("header has no '{}' column", *names.begin()),
                   {table.path, table.header_line, 0, ""});
}

std::vector<ImagePointRecord> ReadImageMeasurements(const std::filesystem::path& path,
                                                    bool pixels) {
  const TextTable table = ReadTextTable(path, "measurement file");
  const int id = RequireIdColumn(table, {"point", "id"});
  const UnitColumn x = FindUnitColumn(table, "x", pixels, true);
  const UnitColumn y = FindUnitColumn(table, "y", pixels, true);
  const UnitColumn sigma = FindUnitColumn(table, "sigma", pixels, false);
  std::vector<ImagePointRecord> points;
  std::map<std::string, int> line_of;
  for (const auto& row : table.rows) {
    ImagePointRecord record;
    record.point_id = table.Text(row, id);
    record.line = row.line;
    record.xy = {table.Number(row, x.index) * x.factor, table.Number(row, y.index) * y.factor};
    if (sigma.index >= 0 && sigma.index < static_cast<int>(row.fields.size()) &&
        !row.fields[static_cast<std::size_t>(sigma.index)].empty()) {
      const double s = table.Number(row, sigma.index) * sigma.factor;
      if (!(s > 0)) {
        throw InputError(fmt::format("sigma must be > 0, got {}", s / sigma.factor),
                         table.Where(row, sigma.index));
      }
      record.sigma = s;
    }
    const auto [it, inserted] = line_of.emplace(record.point_id, row.line);
    if (!inserted) {
      throw InputError(fmt::format("point '{}' is measured twice in this image (first on line {})",
                                   record.point_id, it->second),
                       table.Where(row, id));
    }
    points.push_back(std::move(record));
  }
  return points;
}

std::vector<camera::FiducialObservation> ReadFiducials(const std::filesystem::path& path) {
  const TextTable table = ReadTextTable(path, "fiducial file");
  const int id = RequireIdColumn(table, {"fiducial", "id"});
  const UnitColumn x = FindUnitColumn(table, "x", false, true);
  const UnitColumn y = FindUnitColumn(table, "y", false, true);
  std::vector<camera::FiducialObservation> fiducials;
  std::set<std::string> seen;
  for (const auto& row : table.rows) {
    camera::FiducialObservation f;
    f.id = table.Text(row, id);
    if (!seen.insert(f.id).second) {
      throw InputError(fmt::format("fiducial '{}' is measured twice", f.id), table.Where(row, id));
    }
    f.point_in_comparator = {table.Number(row, x.index) * x.factor,
                             table.Number(row, y.index) * y.factor};
    fiducials.push_back(std::move(f));
  }
  return fiducials;
}

// A control sigma: a number ≥ 0 (0 holds the axis), "fixed", or "free"/"-" (not observed).
double ControlSigma(const TextTable& table, const TextTable::Row& row, const UnitColumn& column) {
  if (column.index < 0) return kFreeAxis;
  if (column.index >= static_cast<int>(row.fields.size())) return kFreeAxis;
  const std::string& text = row.fields[static_cast<std::size_t>(column.index)];
  if (text.empty() || text == "free" || text == "-") return kFreeAxis;
  if (text == "fixed") return 0.0;
  const double sigma = table.Number(row, column.index) * column.factor;
  if (sigma < 0) {
    throw InputError(fmt::format("sigma must be >= 0, 'fixed' or 'free', got {}", text),
                     table.Where(row, column.index));
  }
  return sigma;
}

std::vector<ProjectControlPoint> ReadControl(const std::filesystem::path& path, bool geodetic,
                                             const std::optional<geo::SiteFrame>& site,
                                             Handedness handedness) {
  const TextTable table = ReadTextTable(path, "control file");
  const int id = RequireIdColumn(table, {"point", "id"});
  UnitColumn xyz[3];
  int latitude = -1, longitude = -1;
  if (geodetic) {
    latitude = table.Require("latitude_deg", "'latitude_deg' (WGS84, degrees)");
    longitude = table.Require("longitude_deg", "'longitude_deg' (WGS84, degrees, east +)");
    xyz[2] = FindUnitColumn(table, "height", false, true);
  } else {
    for (int k = 0; k < 3; ++k)
      xyz[k] = FindUnitColumn(table, std::string(1, "xyz"[k]), false, true);
  }
  UnitColumn sigma[3];
  for (int k = 0; k < 3; ++k) {
    sigma[k] = FindUnitColumn(table, std::string("s") + "xyz"[k], false, false);
  }
  const int role = table.Find("role");
  std::vector<ProjectControlPoint> control;
  std::map<std::string, int> line_of;
  for (const auto& row : table.rows) {
    ProjectControlPoint point;
    point.line = row.line;
    point.control.point_id = table.Text(row, id);
    const auto [it, inserted] = line_of.emplace(point.control.point_id, row.line);
    if (!inserted) {
      throw InputError(fmt::format("control point '{}' is given twice (first on line {})",
                                   point.control.point_id, it->second),
                       table.Where(row, id));
    }
    if (geodetic) {
      geo::Geodetic g;
      g.latitude_rad = table.Number(row, latitude) * kDegree;
      g.longitude_rad = table.Number(row, longitude) * kDegree;
      g.height_m = table.Number(row, xyz[2].index) * xyz[2].factor;
      if (std::abs(g.latitude_rad) > kPi / 2) {
        throw InputError("latitude must be within ±90°", table.Where(row, latitude));
      }
      point.control.point_in_world = site->PointInSiteFromGeodetic(g);
    } else {
      for (int k = 0; k < 3; ++k) {
        point.control.point_in_world[k] = table.Number(row, xyz[k].index) * xyz[k].factor;
      }
      if (handedness == Handedness::kLeft) point.control.point_in_world.y() *= -1;
    }
    for (int k = 0; k < 3; ++k) point.control.sigma_m[k] = ControlSigma(table, row, sigma[k]);
    if (role >= 0) {
      const std::string& text = table.Text(row, role);
      if (text != "control" && text != "check") {
        throw InputError(fmt::format("role must be 'control' or 'check', got '{}'", text),
                         table.Where(row, role));
      }
      point.control.check_only = text == "check";
    }
    control.push_back(std::move(point));
  }
  return control;
}

std::vector<std::string> IdList(const Field& field) {
  if (!field.IsSequence()) field.Fail("must be a list of point ids");
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < field.size(); ++i) ids.push_back(field[i].String());
  return ids;
}

void ReadAdjustment(const Field& a, adjust::AdjustmentOptions* options) {
  a.OnlyKeys({"datum", "fixed_coordinates", "inner_constraint_points", "robust_loss",
              "data_snooping", "variance_components", "chi_square_alpha", "max_iterations"});
  if (a.Has("datum")) {
    const std::string kind = a["datum"].Choice({"control", "minimal_constraints", "free_network"});
    options->datum.kind = kind == "control"               ? adjust::DatumKind::kControl
                          : kind == "minimal_constraints" ? adjust::DatumKind::kMinimalConstraints
                                                          : adjust::DatumKind::kInnerConstraints;
  }
  if (a.Has("fixed_coordinates")) {
    const Field list = a["fixed_coordinates"];
    if (!list.IsSequence()) list.Fail("must be a list of {point: ID, axis: x|y|z}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field item = list[i];
      item.OnlyKeys({"point", "axis"});
      const std::string axis = item["axis"].Choice({"x", "y", "z"});
      options->datum.fixed_coordinates.push_back({item["point"].String(), axis[0] - 'x'});
    }
  }
  if (options->datum.kind == adjust::DatumKind::kMinimalConstraints &&
      options->datum.fixed_coordinates.empty()) {
    a.Fail("sets datum minimal_constraints but lists no fixed_coordinates");
  }
  if (a.Has("inner_constraint_points")) {
    options->datum.inner_constraint_points = IdList(a["inner_constraint_points"]);
  }
  if (a.Has("robust_loss")) {
    const Field r = a["robust_loss"];
    r.OnlyKeys({"kind", "scale"});
    const std::string kind = r["kind"].Choice({"none", "huber", "cauchy"});
    options->robust_loss = kind == "huber"    ? adjust::RobustLoss::kHuber
                           : kind == "cauchy" ? adjust::RobustLoss::kCauchy
                                              : adjust::RobustLoss::kNone;
    if (r.Has("scale")) options->robust_loss_scale = r["scale"].Positive();
  }
  if (a.Has("data_snooping")) {
    const Field d = a["data_snooping"];
    if (!d.IsMap()) {
      options->data_snooping.enabled = d.Bool();
    } else {
      d.OnlyKeys({"alpha", "power", "max_removals"});
      options->data_snooping.enabled = true;
      if (d.Has("alpha")) {
        options->data_snooping.alpha = d["alpha"].Positive();
        if (options->data_snooping.alpha >= 0.5) d["alpha"].Fail("must be < 0.5");
      }
      if (d.Has("power")) {
        options->data_snooping.power = d["power"].Positive();
        if (options->data_snooping.power >= 1) d["power"].Fail("must be < 1");
      }
      if (d.Has("max_removals")) {
        options->data_snooping.max_removals = d["max_removals"].As<int>("a whole number");
        if (options->data_snooping.max_removals < 1) d["max_removals"].Fail("must be >= 1");
      }
    }
  }
  if (a.Has("variance_components")) {
    options->estimate_variance_components = a["variance_components"].Bool();
  }
  if (a.Has("chi_square_alpha")) {
    options->chi_square_alpha = a["chi_square_alpha"].Positive();
    if (options->chi_square_alpha >= 0.5) a["chi_square_alpha"].Fail("must be < 0.5");
  }
  if (a.Has("max_iterations")) {
    options->max_iterations = a["max_iterations"].As<int>("a whole number");
    if (options->max_iterations < 1) a["max_iterations"].Fail("must be >= 1");
  }
}

// Every reference must resolve, and every point must be determinable by what the project
// measures: a point in one image only, without control, is a mistake the user should see with
// the line that measured it, not as a rank defect of the adjustment.
void CheckReferences(const Project& project, const Field& root) {
  struct Seen {
    int images = 0;
    const ProjectImage* first_image = nullptr;
    const ImagePointRecord* first_record = nullptr;
    int control_axes = 0;
  };
  std::map<std::string, Seen> points;
  // Photographs are measured later (pipeline::RunProject): what they will measure is not known.
  const bool photographs = std::any_of(project.images.begin(), project.images.end(),
                                       [](const ProjectImage& i) { return !i.image_path.empty(); });
  if (photographs) return;
  for (const auto& image : project.images) {
    for (const auto& record : image.points) {
      Seen& seen = points[record.point_id];
      if (seen.images++ == 0) {
        seen.first_image = &image;
        seen.first_record = &record;
      }
    }
  }
  for (const auto& c : project.control) {
    Seen& seen = points[c.control.point_id];
    if (c.control.check_only) continue;
    for (int k = 0; k < 3; ++k) seen.control_axes += c.control.sigma_m[k] != kFreeAxis;
  }
  for (const auto& [id, seen] : points) {
    if (seen.images == 1 && seen.control_axes == 0) {
      throw InputError(
          fmt::format("point '{}' is measured in image '{}' only and has no control: a point "
                      "needs two images, or control",
                      id, seen.first_image->id),
          {seen.first_image->measurements_path.string(), seen.first_record->line, 1, "point"});
    }
    if (seen.images == 0 && seen.control_axes < 3) {
      const auto it = std::find_if(project.control.begin(), project.control.end(),
                                   [&](const auto& c) { return c.control.point_id == id; });
      throw InputError(
          fmt::format("control point '{}' is measured in no image, so only its control "
                      "coordinates could fix it, and they do not fix all three",
                      id),
          {project.control_path.string(), it->line, 1, "point"});
    }
  }
  auto require_point = [&](const std::string& id, const Field& where) {
    if (!points.count(id)) where.Fail(fmt::format("names point '{}', which nothing measures", id));
  };
  if (root.Has("distances")) {
    for (std::size_t i = 0; i < project.distances.size(); ++i) {
      require_point(project.distances[i].point_a, root["distances"][i]["from"]);
      require_point(project.distances[i].point_b, root["distances"][i]["to"]);
    }
  }
  if (root.Has("adjustment")) {
    const Field a = root["adjustment"];
    const auto& datum = project.adjustment.datum;
    for (std::size_t i = 0; i < datum.fixed_coordinates.size(); ++i) {
      require_point(datum.fixed_coordinates[i].point_id, a["fixed_coordinates"][i]["point"]);
    }
    for (std::size_t i = 0; i < datum.inner_constraint_points.size(); ++i) {
      require_point(datum.inner_constraint_points[i], a["inner_constraint_points"][i]);
    }
  }
  if (project.surface) {
    const Field s = root["surface"];
    for (std::size_t i = 0; i < project.surface->exclude_points.size(); ++i) {
      require_point(project.surface->exclude_points[i], s["exclude_points"][i]);
    }
    const auto& rim = project.surface->analysis.construction_axes.rim_ids;
    for (std::size_t i = 0; i < rim.size(); ++i) {
      require_point(rim[i], s["construction_axes"]["rim_points"][i]);
    }
  }
}

}  // namespace

const char* MeasurementFrameName(MeasurementFrame frame) noexcept {
  switch (frame) {
    case MeasurementFrame::kComparator:
      return "comparator";
    case MeasurementFrame::kImage:
      return "image";
    case MeasurementFrame::kPixels:
      return "pixels";
  }
  return "?";
}

const char* DatumKeyword(adjust::DatumKind kind) noexcept {
  switch (kind) {
    case adjust::DatumKind::kControl:
      return "control";
    case adjust::DatumKind::kMinimalConstraints:
      return "minimal_constraints";
    case adjust::DatumKind::kInnerConstraints:
      return "free_network";
  }
  return "control";
}

Project ReadProject(const std::filesystem::path& path) {
  const Field root(LoadYamlFile(path, "project file"), "", path.string());
  root.OnlyKeys({"rtcal_project", "name", "description", "frame", "site", "cameras", "images",
                 "targets", "control", "distances", "adjustment", "surface", "output"});
  const Field version = root["rtcal_project"];
  if (version.As<int>("the schema version 1") != kProjectSchemaVersion) {
    version.Fail(fmt::format("must be {} (the schema this rtcal reads), got {}",
                             kProjectSchemaVersion, version.As<int>("")));
  }
  // Every path the project names is held absolute, so that the project means the same files
  // wherever it is used from (and WriteProject can state them relative to a new location).
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();
  Project project;
  project.path = path;
  project.name = root["name"].String();
  if (root.Has("description")) project.description = root["description"].String();
  if (root.Has("frame")) {
    const Field frame = root["frame"];
    frame.OnlyKeys({"handedness", "unit"});
    if (frame.Has("handedness")) {
      project.handedness = frame["handedness"].Choice({"right", "left"}) == "left"
                               ? Handedness::kLeft
                               : Handedness::kRight;
    }
    if (frame.Has("unit")) project.unit = frame["unit"].Unit();
  }
  std::optional<geo::SiteFrame> site;
  if (root.Has("site")) {
    const Field origin = root["site"]["origin"];
    root["site"].OnlyKeys({"origin"});
    origin.OnlyKeys({"latitude_deg", "longitude_deg", "height_m"});
    geo::Geodetic g;
    g.latitude_rad = origin["latitude_deg"].Number() * kDegree;
    g.longitude_rad = origin["longitude_deg"].Number() * kDegree;
    g.height_m = origin["height_m"].Number();
    if (std::abs(g.latitude_rad) > kPi / 2) origin["latitude_deg"].Fail("must be within ±90");
    project.site_origin = g;
    site.emplace(g);
  }

  const Field cameras = root["cameras"];
  if (!cameras.IsSequence() || cameras.size() == 0) cameras.Fail("must be a list of cameras");
  std::map<std::string, std::size_t> camera_index;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Field c = cameras[i];
    c.OnlyKeys({"id", "calibration", "self_calibration"});
    ProjectCamera camera;
    camera.id = c["id"].String();
    if (!camera_index.emplace(camera.id, i).second) {
      c["id"].Fail(fmt::format("repeats camera id '{}'", camera.id));
    }
    camera.calibration_path = (base / c["calibration"].String()).lexically_normal();
    camera.calibration = camera::LoadCameraCalibration(camera.calibration_path.string());
    if (c.Has("self_calibration")) {
      const Field list = c["self_calibration"];
      if (!list.IsSequence()) list.Fail("must be a list of camera parameters");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const Parameter parameter = CameraParameter(list[k]);
        if (std::find(camera.self_calibration.begin(), camera.self_calibration.end(), parameter) !=
            camera.self_calibration.end()) {
          list[k].Fail("repeats a parameter");
        }
        camera.self_calibration.push_back(parameter);
      }
    }
    project.cameras.push_back(std::move(camera));
  }

  if (root.Has("targets")) {
    project.targets_path = (base / root["targets"].String()).lexically_normal();
    project.targets = targets::ReadTargetField(project.targets_path);
  }
  const Field images = root["images"];
  if (!images.IsSequence() || images.size() == 0) images.Fail("must be a list of images");
  std::set<std::string> image_ids;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Field m = images[i];
    m.OnlyKeys({"id", "camera", "measurements", "image", "frame", "fiducials", "fiducial_transform",
                "sigma"});
    ProjectImage image;
    image.id = m["id"].String();
    if (!image_ids.insert(image.id).second)
      m["id"].Fail(fmt::format("repeats image id '{}'", image.id));
    image.camera_id = m["camera"].String();
    const auto camera = camera_index.find(image.camera_id);
    if (camera == camera_index.end()) {
      m["camera"].Fail(fmt::format("names camera '{}', which the project's cameras do not list",
                                   image.camera_id));
    }
    const auto& calibration = project.cameras[camera->second].calibration;
    const bool plate = calibration.kind == camera::CameraKind::kPlate;
    image.frame = plate ? MeasurementFrame::kComparator : MeasurementFrame::kPixels;
    if (m.Has("frame")) {
      const std::string frame = m["frame"].Choice({"comparator", "image", "pixels"});
      image.frame = frame == "comparator" ? MeasurementFrame::kComparator
                    : frame == "image"    ? MeasurementFrame::kImage
                                          : MeasurementFrame::kPixels;
    }
    if (image.frame == MeasurementFrame::kComparator && !plate) {
      m["frame"].Fail("is comparator, but the camera is digital (no fiducials)");
    }
    if (image.frame == MeasurementFrame::kPixels && plate) {
      m["frame"].Fail("is pixels, but the camera is a plate camera (no sensor)");
    }
    const bool pixels = image.frame == MeasurementFrame::kPixels;
    if (m.Has("image")) {
      if (m.Has("measurements")) m["image"].Fail("and measurements exclude each other");
      if (!pixels) m["image"].Fail("is for digital cameras, measured in pixels");
      if (!project.targets) m["image"].Fail("needs the project's targets (the target definition)");
      image.image_path = (base / m["image"].String()).lexically_normal();
      if (m.Has("sigma")) {
        const Field sigma = m["sigma"];
        sigma.OnlyKeys({"value", "unit"});
        if (sigma["unit"].String() != "px") sigma["unit"].Fail("must be px for pixel measurements");
        image.sigma = sigma["value"].Positive();
      }
      project.images.push_back(std::move(image));
      continue;
    }
    const Field sigma = m["sigma"];
    sigma.OnlyKeys({"value", "unit"});
    if (pixels) {
      if (sigma["unit"].String() != "px") sigma["unit"].Fail("must be px for pixel measurements");
      image.sigma = sigma["value"].Positive();
    } else {
      image.sigma = sigma.Length();
      if (!(image.sigma > 0)) sigma["value"].Fail("must be > 0");
    }
    image.measurements_path = (base / m["measurements"].String()).lexically_normal();
    image.points = ReadImageMeasurements(image.measurements_path, pixels);
    if (image.frame == MeasurementFrame::kComparator) {
      image.fiducials_path = (base / m["fiducials"].String()).lexically_normal();
      image.fiducials = ReadFiducials(image.fiducials_path);
      if (m.Has("fiducial_transform")) {
        const std::string t =
            m["fiducial_transform"].Choice({"auto", "similarity", "affine", "projective"});
        image.fiducial_transform = t == "similarity"   ? camera::FiducialTransform::kSimilarity
                                   : t == "affine"     ? camera::FiducialTransform::kAffine
                                   : t == "projective" ? camera::FiducialTransform::kProjective
                                                       : camera::FiducialTransform::kAuto;
      }
    } else if (m.Has("fiducials")) {
      m["fiducials"].Fail("is only for comparator measurements");
    }
    project.images.push_back(std::move(image));
  }

  if (root.Has("control")) {
    const Field c = root["control"];
    c.OnlyKeys({"file", "frame"});
    project.control_path = (base / c["file"].String()).lexically_normal();
    if (c.Has("frame"))
      project.control_geodetic = c["frame"].Choice({"site", "geodetic"}) == "geodetic";
    if (project.control_geodetic && !site) {
      c["frame"].Fail("is geodetic, but the project gives no site.origin for the site frame");
    }
    project.control =
        ReadControl(project.control_path, project.control_geodetic, site, project.handedness);
  }
  if (root.Has("distances")) {
    const Field list = root["distances"];
    if (!list.IsSequence()) list.Fail("must be a list of distances");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field d = list[i];
      d.OnlyKeys({"from", "to", "distance", "sigma"});
      adjust::DistanceObservation distance;
      distance.point_a = d["from"].String();
      distance.point_b = d["to"].String();
      if (distance.point_a == distance.point_b) d["to"].Fail("is the same point as from");
      distance.distance_m = d["distance"].Length();
      if (!(distance.distance_m > 0)) d["distance"]["value"].Fail("must be > 0");
      distance.sigma_m = d["sigma"].Length();
      if (!(distance.sigma_m > 0)) d["sigma"]["value"].Fail("must be > 0");
      project.distances.push_back(distance);
    }
  }
  if (root.Has("adjustment")) ReadAdjustment(root["adjustment"], &project.adjustment);

  if (root.Has("surface")) {
    const Field s = root["surface"];
    s.OnlyKeys({"exclude_points", "reference", RTCAL_SURFACE_ANALYSIS_KEYS});
    SurfaceAnalysisFields fields = ReadSurfaceAnalysisFields(s);
    ProjectSurface surface;
    surface.analysis = std::move(fields.analysis);
    if (fields.given_vertex) {
      Eigen::Vector3d vertex = *fields.given_vertex * MetresPer(project.unit);
      if (project.handedness == Handedness::kLeft) vertex.y() *= -1;
      surface.analysis.construction_axes.given.vertex_m = vertex;
    }
    surface.error_map_interval_m = fields.error_map_interval_m;
    surface.error_map_on_construction_axes = fields.error_map_on_construction_axes;
    if (s.Has("exclude_points")) surface.exclude_points = IdList(s["exclude_points"]);
    if (s.Has("reference")) {
      const ReferenceFocalLength reference = ReadReferenceFocalLength(s["reference"]);
      surface.reference_focal_length_m = reference.focal_length_m;
      surface.reference_source = reference.source;
    }
    project.surface = std::move(surface);
  }
  project.output_directory = (base / "results").lexically_normal();
  if (root.Has("output")) {
    const Field o = root["output"];
    o.OnlyKeys({"directory", "unit"});
    if (o.Has("directory"))
      project.output_directory = (base / o["directory"].String()).lexically_normal();
    if (o.Has("unit")) project.output_unit = o["unit"].Unit();
  }
  CheckReferences(project, root);
  return project;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

// Shortest text that reads back to the same double.
std::string Num(double value) { return fmt::format("{}", value); }

std::filesystem::path RelativeTo(const std::filesystem::path& path,
                                 const std::filesystem::path& directory) {
  const auto relative = std::filesystem::weakly_canonical(std::filesystem::absolute(path))
                            .lexically_relative(std::filesystem::weakly_canonical(
                                std::filesystem::absolute(directory)));
  return relative.empty() ? path : relative;
}

// Where a referenced file goes: relative paths are taken as relative to the project directory.
std::filesystem::path Resolve(const std::filesystem::path& path, const std::string& fallback,
                              const std::filesystem::path& directory) {
  if (path.empty()) return directory / fallback;
  return path.is_relative() ? directory / path : path;
}

// Lengths given in YAML (design, distances, sigmas) to 12 significant digits: picometres on a
// dish, and a file a person can read (5.4864 m rather than 5.486400000000001 m).
void EmitLength(YAML::Emitter& out, double metres, LengthUnit unit) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "value" << YAML::Value
      << fmt::format("{:.12g}", metres / MetresPer(unit)) << YAML::Key << "unit" << YAML::Value
      << LengthUnitSymbol(unit) << YAML::EndMap;
}

std::string SigmaText(double sigma_m, double unit) {
  if (sigma_m == adjust::kFreeAxis) return "free";
  if (sigma_m == 0.0) return "fixed";
  return Num(sigma_m / unit);
}

}  // namespace

void WriteProject(const Project& project, const std::filesystem::path& project_file) {
  const std::filesystem::path directory =
      project_file.has_parent_path() ? project_file.parent_path() : ".";
  std::filesystem::create_directories(directory);
  const LengthUnit unit = project.unit;
  const double per_unit = MetresPer(unit);
  const double y_sign = project.handedness == Handedness::kLeft ? -1.0 : 1.0;

  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "rtcal_project" << YAML::Value << kProjectSchemaVersion;
  out << YAML::Key << "name" << YAML::Value << project.name;
  if (!project.description.empty())
    out << YAML::Key << "description" << YAML::Value << project.description;
  out << YAML::Key << "frame" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "handedness" << YAML::Value << (project.handedness == Handedness::kLeft ? "left" : "right")
      << YAML::Key << "unit" << YAML::Value << LengthUnitSymbol(unit) << YAML::EndMap;
  if (project.site_origin) {
    out << YAML::Key << "site" << YAML::Value << YAML::BeginMap << YAML::Key << "origin"
        << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "latitude_deg" << YAML::Value
        << Num(project.site_origin->latitude_rad / kDegree) << YAML::Key << "longitude_deg"
        << YAML::Value << Num(project.site_origin->longitude_rad / kDegree) << YAML::Key
        << "height_m" << YAML::Value << Num(project.site_origin->height_m) << YAML::EndMap
        << YAML::EndMap;
  }

  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const auto& camera : project.cameras) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << camera.id << YAML::Key
        << "calibration" << YAML::Value
        << RelativeTo(camera.calibration_path, directory).generic_string();
    if (!camera.self_calibration.empty()) {
      out << YAML::Key << "self_calibration" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (auto p : camera.self_calibration) out << camera::CollinearityModel::ParameterName(p);
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  if (!project.targets_path.empty()) {
    out << YAML::Key << "targets" << YAML::Value
        << RelativeTo(project.targets_path, directory).generic_string();
  }
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  out << YAML::Key << "images" << YAML::Value << YAML::BeginSeq;
  for (const auto& image : project.images) {
    const bool pixels = image.frame == MeasurementFrame::kPixels;
    if (!image.image_path.empty()) {
      out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << image.id << YAML::Key << "camera"
          << YAML::Value << image.camera_id << YAML::Key << "image" << YAML::Value
          << RelativeTo(image.image_path, directory).generic_string();
      if (image.sigma > 0) {
        out << YAML::Key << "sigma" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
            << "value" << YAML::Value << Num(image.sigma) << YAML::Key << "unit" << YAML::Value
            << "px" << YAML::EndMap;
      }
      out << YAML::EndMap;
      continue;
    }
    const std::filesystem::path measurements =
        Resolve(image.measurements_path, image.id + ".csv", directory);
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << image.id << YAML::Key << "camera"
        << YAML::Value << image.camera_id << YAML::Key << "frame" << YAML::Value
        << MeasurementFrameName(image.frame) << YAML::Key << "measurements" << YAML::Value
        << RelativeTo(measurements, directory).generic_string();
    const char* suffix = pixels ? "px" : "mm";
    const double factor = pixels ? 1.0 : kMillimetre;
    std::string csv =
        fmt::format("# image {} ({} frame; x right, y down)\npoint,x_{},y_{},sigma_{}\n", image.id,
                    MeasurementFrameName(image.frame), suffix, suffix, suffix);
    for (const auto& p : image.points) {
      csv += fmt::format("{},{},{},{}\n", p.point_id, Num(p.xy.x() / factor),
                         Num(p.xy.y() / factor), p.sigma ? Num(*p.sigma / factor) : "");
    }
    files.emplace_back(measurements, csv);
    if (image.frame == MeasurementFrame::kComparator) {
      const std::filesystem::path fiducials =
          Resolve(image.fiducials_path, image.id + "-fiducials.csv", directory);
      out << YAML::Key << "fiducials" << YAML::Value
          << RelativeTo(fiducials, directory).generic_string() << YAML::Key << "fiducial_transform"
          << YAML::Value << camera::FiducialTransformName(image.fiducial_transform);
      std::string f =
          fmt::format("# fiducials of image {} (comparator frame)\nfiducial,x_mm,y_mm\n", image.id);
      for (const auto& m : image.fiducials) {
        f += fmt::format("{},{},{}\n", m.id, Num(m.point_in_comparator.x() / kMillimetre),
                         Num(m.point_in_comparator.y() / kMillimetre));
      }
      files.emplace_back(fiducials, f);
    }
    out << YAML::Key << "sigma" << YAML::Value;
    if (pixels) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "value" << YAML::Value << Num(image.sigma)
          << YAML::Key << "unit" << YAML::Value << "px" << YAML::EndMap;
    } else {
      EmitLength(out, image.sigma, LengthUnit::kMillimetres);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  if (!project.control.empty()) {
    const std::filesystem::path control = Resolve(project.control_path, "control.csv", directory);
    out << YAML::Key << "control" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "file" << YAML::Value << RelativeTo(control, directory).generic_string() << YAML::Key
        << "frame" << YAML::Value << (project.control_geodetic ? "geodetic" : "site")
        << YAML::EndMap;
    const char* u = LengthUnitSymbol(unit);
    std::string csv;
    std::optional<geo::SiteFrame> site;
    if (project.control_geodetic) {
      if (!project.site_origin) {
        throw InvalidArgumentError("project.site_origin", "set for geodetic control", "empty");
      }
      site.emplace(*project.site_origin);
      csv = fmt::format(
          "# control (WGS84; sigmas east, north, up; 0 or fixed: held, free: not observed)\n"
          "point,latitude_deg,longitude_deg,height_{0},sx_{0},sy_{0},sz_{0},role\n",
          u);
    } else {
      csv = fmt::format(
          "# control ({0} site frame; 0 or fixed: held, free: not observed)\n"
          "point,x_{1},y_{1},z_{1},sx_{1},sy_{1},sz_{1},role\n",
          project.handedness == Handedness::kLeft ? "left-handed" : "right-handed", u);
    }
    for (const auto& c : project.control) {
      const Eigen::Vector3d& p = c.control.point_in_world;
      std::string position;
      if (site) {
        const geo::Geodetic g = site->GeodeticFromPointInSite(p);
        position = fmt::format("{:.12f},{:.12f},{}", g.latitude_rad / kDegree,
                               g.longitude_rad / kDegree, Num(g.height_m / per_unit));
      } else {
        position = fmt::format("{},{},{}", Num(p.x() / per_unit), Num(y_sign * p.y() / per_unit),
                               Num(p.z() / per_unit));
      }
      csv += fmt::format(
          "{},{},{},{},{},{}\n", c.control.point_id, position,
          SigmaText(c.control.sigma_m.x(), per_unit), SigmaText(c.control.sigma_m.y(), per_unit),
          SigmaText(c.control.sigma_m.z(), per_unit), c.control.check_only ? "check" : "control");
    }
    files.emplace_back(control, csv);
  }
  if (!project.distances.empty()) {
    out << YAML::Key << "distances" << YAML::Value << YAML::BeginSeq;
    for (const auto& d : project.distances) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "from" << YAML::Value << d.point_a
          << YAML::Key << "to" << YAML::Value << d.point_b << YAML::Key << "distance"
          << YAML::Value;
      EmitLength(out, d.distance_m, LengthUnit::kMetres);
      out << YAML::Key << "sigma" << YAML::Value;
      EmitLength(out, d.sigma_m, LengthUnit::kMillimetres);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }

  const auto& a = project.adjustment;
  out << YAML::Key << "adjustment" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "datum" << YAML::Value << DatumKeyword(a.datum.kind);
  if (!a.datum.fixed_coordinates.empty()) {
    out << YAML::Key << "fixed_coordinates" << YAML::Value << YAML::BeginSeq;
    for (const auto& f : a.datum.fixed_coordinates) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "point" << YAML::Value << f.point_id
          << YAML::Key << "axis" << YAML::Value << std::string(1, static_cast<char>('x' + f.axis))
          << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!a.datum.inner_constraint_points.empty()) {
    out << YAML::Key << "inner_constraint_points" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& id : a.datum.inner_constraint_points) out << id;
    out << YAML::EndSeq;
  }
  out << YAML::Key << "robust_loss" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "kind" << YAML::Value
      << (a.robust_loss == adjust::RobustLoss::kHuber    ? "huber"
          : a.robust_loss == adjust::RobustLoss::kCauchy ? "cauchy"
                                                         : "none")
      << YAML::Key << "scale" << YAML::Value << Num(a.robust_loss_scale) << YAML::EndMap;
  out << YAML::Key << "data_snooping" << YAML::Value;
  if (a.data_snooping.enabled) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "alpha" << YAML::Value
        << Num(a.data_snooping.alpha) << YAML::Key << "power" << YAML::Value
        << Num(a.data_snooping.power) << YAML::Key << "max_removals" << YAML::Value
        << a.data_snooping.max_removals << YAML::EndMap;
  } else {
    out << false;
  }
  out << YAML::Key << "variance_components" << YAML::Value << a.estimate_variance_components;
  out << YAML::Key << "chi_square_alpha" << YAML::Value << Num(a.chi_square_alpha);
  out << YAML::Key << "max_iterations" << YAML::Value << a.max_iterations;
  out << YAML::EndMap;

  if (project.surface) {
    const auto& s = *project.surface;
    const auto& o = s.analysis;
    out << YAML::Key << "surface" << YAML::Value << YAML::BeginMap;
    if (!s.exclude_points.empty()) {
      out << YAML::Key << "exclude_points" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& id : s.exclude_points) out << id;
      out << YAML::EndSeq;
    }
    if (s.reference_focal_length_m) {
      out << YAML::Key << "reference" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << "focal_length" << YAML::Value;
      EmitLength(out, *s.reference_focal_length_m, LengthUnit::kFeet);
      out << YAML::Key << "source" << YAML::Value << s.reference_source << YAML::EndMap;
    }
    out << YAML::Key << "design" << YAML::Value << YAML::BeginMap << YAML::Key << "focal_length"
        << YAML::Value;
    EmitLength(out, o.design_focal_length_m, LengthUnit::kMetres);
    out << YAML::EndMap;
    const auto& axes = o.construction_axes;
    if (axes.kind != surface::ConstructionAxes::Kind::kNone) {
      out << YAML::Key << "construction_axes" << YAML::Value << YAML::BeginMap;
      if (axes.kind == surface::ConstructionAxes::Kind::kRim) {
        out << YAML::Key << "kind" << YAML::Value << "rim" << YAML::Key << "rim_points"
            << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const auto& id : axes.rim_ids) out << id;
        out << YAML::EndSeq;
      } else {
        const Eigen::Vector3d& v = axes.given.vertex_m;
        out << YAML::Key << "kind" << YAML::Value << "given" << YAML::Key << "vertex" << YAML::Value
            << YAML::Flow << YAML::BeginSeq << Num(v.x() / per_unit)
            << Num(y_sign * v.y() / per_unit) << Num(v.z() / per_unit) << YAML::EndSeq;
      }
      out << YAML::Key << "estimate_vertex_height" << YAML::Value << axes.estimate_vertex_height
          << YAML::EndMap;
    }
    const auto& fit = o.best_fit;
    out << YAML::Key << "best_fit" << YAML::Value << YAML::BeginMap << YAML::Key << "focal_length"
        << YAML::Value << (fit.fixed_focal_length_m ? "design" : "free") << YAML::Key << "fix_tilts"
        << YAML::Value << fit.fix_tilts << YAML::Key << "fix_lateral_shift" << YAML::Value
        << fit.fix_lateral_shift << YAML::Key << "residual" << YAML::Value
        << (fit.minimise == surface::ParaboloidResidual::kAxial ? "axial" : "normal") << YAML::Key
        << "use_point_covariances" << YAML::Value << fit.use_point_covariances << YAML::EndMap;
    out << YAML::Key << "general_quadric" << YAML::Value << o.fit_general_quadric;
    out << YAML::Key << "snooping_alpha" << YAML::Value << Num(fit.snooping_alpha);
    out << YAML::Key << "taper" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "edge_db" << YAML::Value << Num(o.figures_taper.edge_taper_db) << YAML::Key << "exponent"
        << YAML::Value << Num(o.figures_taper.exponent) << YAML::EndMap;
    out << YAML::Key << "focal_zones" << YAML::Value << o.focal_lengths.zones;
    if (!o.ruze_frequencies_hz.empty()) {
      out << YAML::Key << "ruze_frequencies" << YAML::Value << YAML::Flow << YAML::BeginMap
          << YAML::Key << "values" << YAML::Value << YAML::BeginSeq;
      for (double f : o.ruze_frequencies_hz) out << Num(f / 1e9);
      out << YAML::EndSeq << YAML::Key << "unit" << YAML::Value << "GHz" << YAML::EndMap;
    }
    out << YAML::Key << "error_map" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "interval" << YAML::Value;
    EmitLength(out, s.error_map_interval_m, LengthUnit::kMillimetres);
    out << YAML::Key << "axes" << YAML::Value
        << (s.error_map_on_construction_axes ? "construction" : "best_fit") << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::Key << "output" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "directory" << YAML::Value
      << RelativeTo(Resolve(project.output_directory, "results", directory), directory)
             .generic_string()
      << YAML::Key << "unit" << YAML::Value << LengthUnitSymbol(project.output_unit)
      << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) throw InternalError(fmt::format("YAML emitter: {}", out.GetLastError()));

  for (const auto& [file, text] : files) {
    std::filesystem::create_directories(file.parent_path());
    WriteFileAtomically(file, text);
  }
  WriteFileAtomically(
      project_file,
      fmt::format("# rtcal calibration project (schema: docs/project-format.md)\n{}\n",
                  out.c_str()));
}

}  // namespace rtcal::io
