#include "rtcal/io/project.h"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/sigma.h"
#include "rtcal/core/significance.h"
#include "rtcal/geo/site_frame.h"
#include "rtcal/io/colmap_project.h"
#include "rtcal/io/rig_file.h"
#include "rtcal/io/surface_fields.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/io/yaml_writer.h"

#include "io/project_tables.h"

namespace rtcal::io {
namespace {

using adjust::kFreeAxis;
using Style = YamlWriter::Style;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Reading, one section at a time. Every path the project names is held absolute, so that the
// project means the same files wherever it is used from (and WriteProject can state them
// relative to a new location).

fs::path PathIn(const fs::path& base, const Field& field) {
  return (base / field.String()).lexically_normal();
}

void ReadFrame(const Field& frame, Project& project) {
  frame.OnlyKeys({"handedness", "unit"});
  if (frame.Has("handedness")) project.handedness = frame["handedness"].Handedness();
  if (frame.Has("unit")) project.unit = frame["unit"].Unit();
}

geo::Geodetic ReadSite(const Field& site) {
  site.OnlyKeys({"origin"});
  const Field origin = site["origin"];
  origin.OnlyKeys({"latitude_deg", "longitude_deg", "height_m"});
  geo::Geodetic g;
  g.latitude_rad = origin["latitude_deg"].Number() * kDegree;
  g.longitude_rad = origin["longitude_deg"].Number() * kDegree;
  g.height_m = origin["height_m"].Number();
  if (std::abs(g.latitude_rad) > kPi / 2) origin["latitude_deg"].Fail("must be within ±90");
  return g;
}

// A sigma given as a length, at least kSmallestSigma.
double ReadSigmaLength(const Field& sigma) {
  const double value = sigma.Length();
  if (!(value >= kSmallestSigma)) {
    sigma["value"].Fail(fmt::format("must be at least {:g} m", kSmallestSigma));
  }
  return value;
}

// An image's default sigma: {value, unit: px} for pixels, a length otherwise.
double ReadImageSigma(const Field& sigma, bool pixels) {
  if (!pixels) return ReadSigmaLength(sigma);
  sigma.OnlyKeys({"value", "unit"});
  if (sigma["unit"].String() != "px") sigma["unit"].Fail("must be px for pixel measurements");
  return sigma["value"].Positive();
}

ProjectImage ReadImage(const Field& m, const Project& project, const fs::path& base) {
  m.OnlyKeys({"id", "camera", "measurements", "image", "frame", "fiducials", "fiducial_transform",
              "sigma"});
  ProjectImage image;
  image.id = m["id"].String();
  image.camera_id = m["camera"].String();
  const ProjectCamera* camera = FindBy(project.cameras, &ProjectCamera::id, image.camera_id);
  if (!camera) {
    m["camera"].Fail(
        fmt::format("names camera '{}', which the project's cameras do not list", image.camera_id));
  }
  const bool plate = camera->calibration.kind == camera::CameraKind::kPlate;
  image.frame = plate ? MeasurementFrame::kComparator : MeasurementFrame::kPixels;
  if (m.Has("frame")) {
    image.frame =
        m["frame"].Choice<MeasurementFrame>({{"comparator", MeasurementFrame::kComparator},
                                             {"image", MeasurementFrame::kImage},
                                             {"pixels", MeasurementFrame::kPixels}});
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
    image.image_path = PathIn(base, m["image"]);
    if (m.Has("sigma")) image.sigma = ReadImageSigma(m["sigma"], true);
    return image;
  }
  image.sigma = ReadImageSigma(m["sigma"], pixels);
  image.measurements_path = PathIn(base, m["measurements"]);
  image.points = ReadImageMeasurements(image.measurements_path, pixels);
  if (image.frame == MeasurementFrame::kComparator) {
    image.fiducials_path = PathIn(base, m["fiducials"]);
    image.fiducials = ReadFiducials(image.fiducials_path, camera->calibration.plate->fiducials);
    if (m.Has("fiducial_transform")) {
      using T = camera::FiducialTransform;
      image.fiducial_transform =
          m["fiducial_transform"].Choice<T>({{"auto", T::kAuto},
                                             {"similarity", T::kSimilarity},
                                             {"affine", T::kAffine},
                                             {"projective", T::kProjective}});
    }
  } else if (m.Has("fiducials")) {
    m["fiducials"].Fail("is only for comparator measurements");
  }
  return image;
}

std::vector<ProjectImage> ReadImages(const Field& images, const Project& project,
                                     const fs::path& base) {
  if (!images.IsSequence() || images.size() == 0) images.Fail("must be a list of images");
  std::vector<ProjectImage> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Field id = images[i]["id"];
    if (!ids.insert(id.String()).second) id.Fail(fmt::format("repeats image id '{}'", id.String()));
    out.push_back(ReadImage(images[i], project, base));
  }
  return out;
}

void ReadControlSection(const Field& c, const fs::path& base, Project& project) {
  c.OnlyKeys({"file", "frame", "columns", "unit"});
  project.control_path = PathIn(base, c["file"]);
  ControlLayout layout;
  if (c.Has("columns")) layout.columns = c["columns"].ColumnNames();
  if (c.Has("unit")) layout.unit = c["unit"].Unit();
  if (c.Has("frame")) {
    project.control_geodetic = c["frame"].Choice({"site", "geodetic"}) == "geodetic";
  }
  if (project.control_geodetic && !project.site_origin) {
    c["frame"].Fail("is geodetic, but the project gives no site.origin for the site frame");
  }
  std::optional<geo::SiteFrame> site;
  if (project.site_origin) site.emplace(*project.site_origin);
  project.control =
      ReadControl(project.control_path, project.control_geodetic, site, project.handedness, layout);
}

std::vector<adjust::DistanceObservation> ReadDistances(const Field& list) {
  if (!list.IsSequence()) list.Fail("must be a list of distances");
  std::vector<adjust::DistanceObservation> distances;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Field d = list[i];
    d.OnlyKeys({"from", "to", "distance", "sigma"});
    adjust::DistanceObservation distance;
    distance.point_a = d["from"].String();
    distance.point_b = d["to"].String();
    if (distance.point_a == distance.point_b) d["to"].Fail("is the same point as from");
    distance.distance_m = d["distance"].Length();
    if (!(distance.distance_m > 0)) d["distance"]["value"].Fail("must be > 0");
    distance.sigma_m = ReadSigmaLength(d["sigma"]);
    distances.push_back(distance);
  }
  return distances;
}

// `key` of `section`, when given, into `value`: a probability in [1e-12, `bound`)
// (core/significance.h).
void ReadBelow(const Field& section, const char* key, double bound, double& value) {
  if (!section.Has(key)) return;
  value = section[key].Number();
  if (!IsSignificanceLevel(value, bound)) {
    section[key].Fail("must be " + SignificanceLevelDomain(bound));
  }
}

// `key` of `section`, when given, into `value`: a count >= `least`.
void ReadCount(const Field& section, const char* key, int& value, int least = 1) {
  if (!section.Has(key)) return;
  value = section[key].Int();
  if (value < least) section[key].Fail(fmt::format("must be >= {}", least));
}

void ReadDataSnooping(const Field& d, adjust::DataSnoopingOptions& snooping) {
  if (!d.IsMap()) {
    snooping.enabled = d.Bool();
    return;
  }
  d.OnlyKeys({"alpha", "level", "power", "max_removals", "max_per_round"});
  snooping.enabled = true;
  ReadBelow(d, "alpha", 0.5, snooping.alpha);
  if (d.Has("level")) snooping.level = ReadSnoopingLevel(d["level"]);
  ReadBelow(d, "power", 1, snooping.power);
  ReadCount(d, "max_removals", snooping.max_removals);
  ReadCount(d, "max_per_round", snooping.max_per_round, 0);  // 0: no limit
}

adjust::AdjustmentOptions ReadAdjustment(const Field& a) {
  a.OnlyKeys({"datum", "fixed_coordinates", "inner_constraint_points", "robust_loss",
              "data_snooping", "variance_components", "chi_square_alpha", "max_iterations",
              "linear_solver", "statistics_form"});
  adjust::AdjustmentOptions options;
  if (a.Has("datum")) {
    using D = adjust::DatumKind;
    options.datum.kind = a["datum"].Choice<D>({{"control", D::kControl},
                                               {"minimal_constraints", D::kMinimalConstraints},
                                               {"free_network", D::kInnerConstraints}});
  }
  if (a.Has("fixed_coordinates")) {
    const Field list = a["fixed_coordinates"];
    if (!list.IsSequence()) list.Fail("must be a list of {point: ID, axis: x|y|z}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field item = list[i];
      item.OnlyKeys({"point", "axis"});
      const int axis = item["axis"].Choice<int>({{"x", 0}, {"y", 1}, {"z", 2}});
      options.datum.fixed_coordinates.push_back({item["point"].String(), axis});
    }
  }
  if (options.datum.kind == adjust::DatumKind::kMinimalConstraints &&
      options.datum.fixed_coordinates.empty()) {
    a.Fail("sets datum minimal_constraints but lists no fixed_coordinates");
  }
  if (a.Has("inner_constraint_points")) {
    options.datum.inner_constraint_points = a["inner_constraint_points"].Strings();
  }
  if (a.Has("robust_loss")) {
    const Field r = a["robust_loss"];
    r.OnlyKeys({"kind", "scale"});
    using L = adjust::RobustLoss;
    options.robust_loss =
        r["kind"].Choice<L>({{"none", L::kNone}, {"huber", L::kHuber}, {"cauchy", L::kCauchy}});
    options.robust_loss_scale = r.PositiveOr("scale", options.robust_loss_scale);
  }
  if (a.Has("data_snooping")) ReadDataSnooping(a["data_snooping"], options.data_snooping);
  options.estimate_variance_components =
      a.BoolOr("variance_components", options.estimate_variance_components);
  ReadBelow(a, "chi_square_alpha", 0.5, options.chi_square_alpha);
  ReadCount(a, "max_iterations", options.max_iterations);
  if (a.Has("linear_solver")) {
    using S = adjust::LinearSolver;
    options.linear_solver = a["linear_solver"].Choice<S>({{"automatic", S::kAutomatic},
                                                          {"dense_schur", S::kDenseSchur},
                                                          {"sparse_schur", S::kSparseSchur},
                                                          {"iterative_schur", S::kIterativeSchur}});
  }
  if (a.Has("statistics_form")) {
    using F = adjust::ReducedSystemForm;
    options.statistics_form = a["statistics_form"].Choice<F>(
        {{"automatic", F::kAutomatic}, {"dense", F::kDense}, {"sparse", F::kSparse}});
  }
  return options;
}

ProjectSurface ReadSurface(const Field& s, const Project& project) {
  s.OnlyKeys(WithSurfaceAnalysisKeys({"exclude_points"}));
  SurfaceAnalysisFields fields = ReadSurfaceAnalysisFields(s);
  ProjectSurface surface;
  surface.analysis = std::move(fields.analysis);
  if (fields.given_vertex) {
    surface.analysis.construction_axes.given.vertex_m =
        ToRightHanded(*fields.given_vertex * MetresPer(project.unit), project.handedness);
  }
  surface.error_map_interval_m = fields.error_map_interval_m;
  surface.error_map_on_construction_axes = fields.error_map_on_construction_axes;
  if (s.Has("exclude_points")) surface.exclude_points = s["exclude_points"].Strings();
  return surface;
}

void ReadOutput(const Field& o, const fs::path& base, Project& project) {
  o.OnlyKeys({"directory", "unit", "exports"});
  if (o.Has("directory")) project.output_directory = PathIn(base, o["directory"]);
  if (o.Has("unit")) project.output_unit = o["unit"].Unit();
  if (o.Has("exports")) {
    // The list names every export written; an empty list writes none.
    ProjectExports& exports = project.exports;
    exports = {false, false, false};
    const Field list = o["exports"];
    const std::vector<std::string> names = list.Strings();
    for (std::size_t k = 0; k < names.size(); ++k) {
      bool* chosen = exports.Named(names[k]);
      if (chosen == nullptr) {
        throw InputError(fmt::format("unknown export '{}'; expected {}", names[k],
                                     fmt::join(ProjectExports::kNames, ", ")),
                         list[k].Where());
      }
      if (*chosen) {
        throw InputError(fmt::format("export '{}' listed twice", names[k]), list[k].Where());
      }
      *chosen = true;
    }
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
      const std::string& point_id = id;  // a structured binding cannot be captured in C++17
      const auto it = std::find_if(project.control.begin(), project.control.end(),
                                   [&](const auto& c) { return c.control.point_id == point_id; });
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
  // Every id of `ids`, item i of the list `key` of `parent` naming ids[i].
  auto require_points = [&](const std::vector<std::string>& ids, const Field& parent,
                            const char* key) {
    for (std::size_t i = 0; i < ids.size(); ++i) require_point(ids[i], parent[key][i]);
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
    require_points(datum.inner_constraint_points, a, "inner_constraint_points");
  }
  if (project.surface) {
    const Field s = root["surface"];
    require_points(project.surface->exclude_points, s, "exclude_points");
    const auto& rim = project.surface->analysis.construction_axes.rim_ids;
    if (!rim.empty()) require_points(rim, s["construction_axes"], "rim_points");
  }
}

}  // namespace

const char* MeasurementFrameName(MeasurementFrame frame) noexcept {
  static constexpr const char* kNames[] = {"comparator", "image", "pixels"};  // by MeasurementFrame
  return EnumName<MeasurementFrame::kPixels>(kNames, frame, "?");
}

const char* LinearSolverKeyword(adjust::LinearSolver solver) noexcept {
  static constexpr const char* kNames[] = {"automatic", "dense_schur", "sparse_schur",
                                           "iterative_schur"};
  return EnumName<adjust::LinearSolver::kIterativeSchur>(kNames, solver, "automatic");
}

const char* StatisticsFormKeyword(adjust::ReducedSystemForm form) noexcept {
  static constexpr const char* kNames[] = {"automatic", "dense", "sparse"};
  return EnumName<adjust::ReducedSystemForm::kSparse>(kNames, form, "automatic");
}

const char* DatumKeyword(adjust::DatumKind kind) noexcept {
  static constexpr const char* kNames[] = {"control", "minimal_constraints", "free_network"};
  return EnumName<adjust::DatumKind::kInnerConstraints>(kNames, kind, "control");
}

std::vector<ProjectCamera> ReadCameraList(const Field& cameras, const fs::path& base) {
  if (!cameras.IsSequence() || cameras.size() == 0) cameras.Fail("must be a list of cameras");
  std::vector<ProjectCamera> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Field c = cameras[i];
    c.OnlyKeys({"id", "calibration", "rig", "rig_camera", "self_calibration"});
    ProjectCamera camera;
    camera.id = c["id"].String();
    if (!ids.insert(camera.id).second) {
      c["id"].Fail(fmt::format("repeats camera id '{}'", camera.id));
    }
    if (c.Has("rig")) {
      // A camera of a rig file: its calibration file is the rig's, the relative pose informative.
      if (c.Has("calibration")) c["calibration"].Fail("is not given with rig (the rig names it)");
      const fs::path rig_path = PathIn(base, c["rig"]);
      const Rig rig = ReadRigFile(rig_path);
      const std::string member = c.StringOr("rig_camera", camera.id);
      std::size_t k = 0;
      while (k < rig.cameras.size() && rig.cameras[k].id != member) ++k;
      if (k == rig.cameras.size()) {
        (c.Has("rig_camera") ? c["rig_camera"] : c["id"])
            .Fail(fmt::format("names no camera of the rig {}", rig_path.string()));
      }
      camera.rig = ProjectRigCamera{rig_path, rig.cameras[k], rig.reference};
      camera.calibration_path = rig.CalibrationPath(k);
    } else {
      if (c.Has("rig_camera")) c["rig_camera"].Fail("is given only with rig");
      camera.calibration_path = PathIn(base, c["calibration"]);
    }
    camera.calibration = camera::LoadCameraCalibration(camera.calibration_path.string());
    if (c.Has("self_calibration")) {
      const Field list = c["self_calibration"];
      if (!list.IsSequence()) list.Fail("must be a list of camera parameters");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto parameter = list[k].Parsed(camera::ParseCameraParameter);
        if (std::find(camera.self_calibration.begin(), camera.self_calibration.end(), parameter) !=
            camera.self_calibration.end()) {
          list[k].Fail("repeats a parameter");
        }
        camera.self_calibration.push_back(parameter);
      }
    }
    out.push_back(std::move(camera));
  }
  return out;
}

std::vector<fs::path> ProjectInputFiles(const Project& project) {
  std::vector<fs::path> files{project.path, project.targets_path, project.control_path};
  for (const ProjectCamera& camera : project.cameras) {
    files.push_back(camera.calibration_path);
    if (camera.rig) files.push_back(camera.rig->path);
  }
  for (const ProjectImage& image : project.images) {
    files.insert(files.end(), {image.measurements_path, image.fiducials_path, image.image_path});
  }
  files.erase(
      std::remove_if(files.begin(), files.end(), [](const fs::path& file) { return file.empty(); }),
      files.end());
  return files;
}

Project ReadProject(const fs::path& path) {
  const Field root = Field::LoadFile(path, "project file");
  root.OnlyKeys({"rtcal_project", "name", "description", "frame", "site", "cameras", "images",
                 "targets", "control", "distances", "adjustment", "surface", "output"});
  root.RequireSchemaVersion("rtcal_project", kProjectSchemaVersion);
  const fs::path base = fs::absolute(path).parent_path();
  Project project;
  project.path = path;
  project.name = root["name"].String();
  project.description = root.StringOr("description", "");
  if (root.Has("frame")) ReadFrame(root["frame"], project);
  if (root.Has("site")) project.site_origin = ReadSite(root["site"]);
  project.cameras = ReadCameraList(root["cameras"], base);
  if (root.Has("targets")) {
    project.targets_path = PathIn(base, root["targets"]);
    project.targets = targets::ReadTargetField(project.targets_path);
  }
  project.images = ReadImages(root["images"], project, base);
  if (root.Has("control")) ReadControlSection(root["control"], base, project);
  if (root.Has("distances")) project.distances = ReadDistances(root["distances"]);
  if (root.Has("adjustment")) project.adjustment = ReadAdjustment(root["adjustment"]);
  if (root.Has("surface")) project.surface = ReadSurface(root["surface"], project);
  project.output_directory = (base / "results").lexically_normal();
  if (root.Has("output")) ReadOutput(root["output"], base, project);
  if (project.exports.colmap) {
    // Refused here rather than after the adjustment, whose results the export would then lose.
    if (const std::string why = ColmapExportRefusal(project); !why.empty()) {
      root["output"]["exports"].Fail("lists colmap, but " + why);
    }
  }
  CheckReferences(project, root);
  return project;
}

// ---------------------------------------------------------------------------------------------
// Writing, one section at a time: each writes what its reader reads.

namespace {

// Where the project file goes and the tables written beside it.
struct ProjectWriting {
  fs::path directory;
  std::vector<std::pair<fs::path, std::string>> files;

  // A path as the project file states it: relative to its directory where possible.
  std::string Relative(const fs::path& path) const {
    const auto relative = fs::weakly_canonical(fs::absolute(path))
                              .lexically_relative(fs::weakly_canonical(fs::absolute(directory)));
    return (relative.empty() ? path : relative).generic_string();
  }
  // Where a referenced file goes: relative paths are taken as relative to the project directory.
  fs::path Resolve(const fs::path& path, const std::string& fallback) const {
    if (path.empty()) return directory / fallback;
    return path.is_relative() ? directory / path : path;
  }
};

void WriteFrame(YamlWriter& out, const Project& project) {
  out.Key("frame").BeginMap(Style::kFlow);
  out.Key("handedness").Value(HandednessName(project.handedness));
  out.Key("unit").Value(LengthUnitSymbol(project.unit));
  out.EndMap();
}

void WriteSite(YamlWriter& out, const geo::Geodetic& origin) {
  out.Key("site").BeginMap().Key("origin").BeginMap(Style::kFlow);
  out.Key("latitude_deg").Value(origin.latitude_rad / kDegree);
  out.Key("longitude_deg").Value(origin.longitude_rad / kDegree);
  out.Key("height_m").Value(origin.height_m);
  out.EndMap().EndMap();
}

void WriteCameras(YamlWriter& out, const std::vector<ProjectCamera>& cameras,
                  const ProjectWriting& writing) {
  out.Key("cameras").BeginList();
  for (const auto& camera : cameras) {
    out.BeginMap();
    out.Key("id").Value(camera.id);
    out.Key("calibration").Value(writing.Relative(camera.calibration_path));
    if (!camera.self_calibration.empty()) {
      std::vector<std::string> names;
      for (auto p : camera.self_calibration) {
        names.emplace_back(camera::CollinearityModel::ParameterName(p));
      }
      out.Key("self_calibration").Strings(names);
    }
    out.EndMap();
  }
  out.EndList();
}

void WritePixelSigma(YamlWriter& out, double sigma_px) {
  out.Key("sigma").BeginMap(Style::kFlow).Key("value").Value(sigma_px).Key("unit").Value("px");
  out.EndMap();
}

void WriteImage(YamlWriter& out, const ProjectImage& image, ProjectWriting& writing) {
  out.BeginMap();
  out.Key("id").Value(image.id);
  out.Key("camera").Value(image.camera_id);
  if (!image.image_path.empty()) {
    out.Key("image").Value(writing.Relative(image.image_path));
    if (image.sigma > 0) WritePixelSigma(out, image.sigma);
    out.EndMap();
    return;
  }
  const fs::path measurements = writing.Resolve(image.measurements_path, image.id + ".csv");
  out.Key("frame").Value(MeasurementFrameName(image.frame));
  out.Key("measurements").Value(writing.Relative(measurements));
  writing.files.emplace_back(measurements, ImageMeasurementsTable(image));
  if (image.frame == MeasurementFrame::kComparator) {
    const fs::path fiducials = writing.Resolve(image.fiducials_path, image.id + "-fiducials.csv");
    out.Key("fiducials").Value(writing.Relative(fiducials));
    out.Key("fiducial_transform").Value(camera::FiducialTransformName(image.fiducial_transform));
    writing.files.emplace_back(fiducials, FiducialsTable(image));
  }
  if (image.frame == MeasurementFrame::kPixels) {
    WritePixelSigma(out, image.sigma);
  } else {
    out.Key("sigma").Length(image.sigma, LengthUnit::kMillimetres);
  }
  out.EndMap();
}

void WriteControlSection(YamlWriter& out, const Project& project, ProjectWriting& writing) {
  const fs::path control = writing.Resolve(project.control_path, "control.csv");
  out.Key("control").BeginMap(Style::kFlow);
  out.Key("file").Value(writing.Relative(control));
  out.Key("frame").Value(project.control_geodetic ? "geodetic" : "site");
  out.EndMap();
  writing.files.emplace_back(control, ControlTable(project));
}

void WriteDistances(YamlWriter& out, const std::vector<adjust::DistanceObservation>& distances) {
  out.Key("distances").BeginList();
  for (const auto& d : distances) {
    out.BeginMap(Style::kFlow);
    out.Key("from").Value(d.point_a);
    out.Key("to").Value(d.point_b);
    out.Key("distance").Length(d.distance_m, LengthUnit::kMetres);
    out.Key("sigma").Length(d.sigma_m, LengthUnit::kMillimetres);
    out.EndMap();
  }
  out.EndList();
}

const char* RobustLossName(adjust::RobustLoss loss) {
  return loss == adjust::RobustLoss::kHuber    ? "huber"
         : loss == adjust::RobustLoss::kCauchy ? "cauchy"
                                               : "none";
}

void WriteAdjustment(YamlWriter& out, const adjust::AdjustmentOptions& a) {
  out.Key("adjustment").BeginMap();
  out.Key("datum").Value(DatumKeyword(a.datum.kind));
  if (!a.datum.fixed_coordinates.empty()) {
    out.Key("fixed_coordinates").BeginList();
    for (const auto& f : a.datum.fixed_coordinates) {
      out.BeginMap(Style::kFlow);
      out.Key("point").Value(f.point_id);
      out.Key("axis").Value(std::string(1, static_cast<char>('x' + f.axis)));
      out.EndMap();
    }
    out.EndList();
  }
  if (!a.datum.inner_constraint_points.empty()) {
    out.Key("inner_constraint_points").Strings(a.datum.inner_constraint_points);
  }
  out.Key("robust_loss").BeginMap(Style::kFlow);
  out.Key("kind").Value(RobustLossName(a.robust_loss));
  out.Key("scale").Value(a.robust_loss_scale);
  out.EndMap();
  out.Key("data_snooping");
  if (a.data_snooping.enabled) {
    out.BeginMap(Style::kFlow);
    out.Key("alpha").Value(a.data_snooping.alpha);
    out.Key("power").Value(a.data_snooping.power);
    out.Key("max_removals").Value(a.data_snooping.max_removals);
    // The later keys only where they differ from their defaults, so that projects written
    // before them read and write back unchanged.
    if (a.data_snooping.level != SnoopingLevel::kPerTest) {
      out.Key("level").Value(SnoopingLevelName(a.data_snooping.level));
    }
    if (a.data_snooping.max_per_round != 1) {
      out.Key("max_per_round").Value(a.data_snooping.max_per_round);
    }
    out.EndMap();
  } else {
    out.Value(false);
  }
  out.Key("variance_components").Value(a.estimate_variance_components);
  out.Key("chi_square_alpha").Value(a.chi_square_alpha);
  out.Key("max_iterations").Value(a.max_iterations);
  // Only where they differ from their defaults, so that earlier projects write back unchanged.
  if (a.linear_solver != adjust::LinearSolver::kAutomatic) {
    out.Key("linear_solver").Value(LinearSolverKeyword(a.linear_solver));
  }
  if (a.statistics_form != adjust::ReducedSystemForm::kAutomatic) {
    out.Key("statistics_form").Value(StatisticsFormKeyword(a.statistics_form));
  }
  out.EndMap();
}

void WriteConstructionAxes(YamlWriter& out, const surface::ConstructionAxes& axes,
                           const Project& project) {
  out.Key("construction_axes").BeginMap();
  if (axes.kind == surface::ConstructionAxes::Kind::kRim) {
    out.Key("kind").Value("rim");
    out.Key("rim_points").Strings(axes.rim_ids);
  } else {
    out.Key("kind").Value("given");
    // In the project's unit and handedness, as ReadSurface reads it.
    const Eigen::Vector3d vertex =
        FromRightHanded(axes.given.vertex_m, project.handedness) / MetresPer(project.unit);
    out.Key("vertex").Numbers({vertex.x(), vertex.y(), vertex.z()});
  }
  out.Key("estimate_vertex_height").Value(axes.estimate_vertex_height);
  out.EndMap();
}

// The panels key refers to the layout file it was read from (a layout made in memory has none).
void WritePanels(YamlWriter& out, const surface::PanelOptions& panels,
                 const ProjectWriting& writing) {
  if (panels.layout_source.empty()) {
    throw InvalidArgumentError("surface panels",
                               "a layout read from a file (layout_source) for the project to name",
                               "a layout without a file");
  }
  out.Key("panels").BeginMap(Style::kFlow);
  out.Key("layout").Value(writing.Relative(panels.layout_source));
  out.Key("thread_pitch").Length(panels.thread_pitch_m, LengthUnit::kMillimetres);
  out.Key("bending").Value(panels.bending);
  out.Key("reference").Value(surface::PanelReferenceName(panels.reference));
  out.EndMap();
}

void WriteSurface(YamlWriter& out, const ProjectSurface& s, const Project& project,
                  const ProjectWriting& writing) {
  const auto& o = s.analysis;
  out.Key("surface").BeginMap();
  if (!s.exclude_points.empty()) out.Key("exclude_points").Strings(s.exclude_points);
  if (const auto& published = o.published_focal_length) {
    out.Key("reference").BeginMap(Style::kFlow);
    out.Key("focal_length").Length(published->focal_length_m, LengthUnit::kFeet);
    if (published->sigma_m > 0) out.Key("sigma").Length(published->sigma_m, LengthUnit::kFeet);
    out.Key("source").Value(published->source);
    out.EndMap();
  }
  out.Key("design").BeginMap();
  out.Key("focal_length").Length(o.design_focal_length_m, LengthUnit::kMetres);
  out.EndMap();
  if (o.construction_axes.kind != surface::ConstructionAxes::Kind::kNone) {
    WriteConstructionAxes(out, o.construction_axes, project);
  }
  const auto& fit = o.best_fit;
  out.Key("best_fit").BeginMap();
  out.Key("focal_length").Value(fit.fixed_focal_length_m ? "design" : "free");
  out.Key("fix_tilts").Value(fit.fix_tilts);
  out.Key("fix_lateral_shift").Value(fit.fix_lateral_shift);
  out.Key("residual")
      .Value(fit.minimise == surface::ParaboloidResidual::kAxial ? "axial" : "normal");
  out.Key("use_point_covariances").Value(fit.use_point_covariances);
  out.EndMap();
  out.Key("general_quadric").Value(o.fit_general_quadric);
  out.Key("snooping_alpha").Value(fit.snooping_alpha);
  if (fit.snooping_level != SnoopingLevel::kPerTest) {
    out.Key("snooping_level").Value(SnoopingLevelName(fit.snooping_level));
  }
  out.Key("taper").BeginMap(Style::kFlow);
  out.Key("edge_db").Value(o.figures_taper.edge_taper_db);
  out.Key("exponent").Value(o.figures_taper.exponent);
  out.EndMap();
  out.Key("focal_zones").Value(o.focal_lengths.zones);
  if (!o.ruze_frequencies_hz.empty()) {
    out.Key("ruze_frequencies").BeginMap(Style::kFlow).Key("values").BeginList();
    for (double f : o.ruze_frequencies_hz) out.Value(f / 1e9);
    out.EndList().Key("unit").Value("GHz").EndMap();
  }
  out.Key("error_map").BeginMap(Style::kFlow);
  out.Key("interval").Length(s.error_map_interval_m, LengthUnit::kMillimetres);
  out.Key("axes").Value(s.error_map_on_construction_axes ? "construction" : "best_fit");
  out.EndMap();
  if (o.panels) WritePanels(out, *o.panels, writing);
  out.EndMap();
}

void WriteOutput(YamlWriter& out, const Project& project, const ProjectWriting& writing) {
  out.Key("output").BeginMap(Style::kFlow);
  out.Key("directory")
      .Value(writing.Relative(writing.Resolve(project.output_directory, "results")));
  out.Key("unit").Value(LengthUnitSymbol(project.output_unit));
  if (project.exports != ProjectExports{}) {
    ProjectExports exports = project.exports;
    std::vector<std::string> names;
    for (const char* name : ProjectExports::kNames) {
      if (*exports.Named(name)) names.emplace_back(name);
    }
    out.Key("exports").Strings(names);
  }
  out.EndMap();
}

}  // namespace

void WriteProject(const Project& project, const fs::path& project_file) {
  ProjectWriting writing;
  writing.directory = project_file.has_parent_path() ? project_file.parent_path() : ".";
  fs::create_directories(writing.directory);

  YamlWriter out;
  out.BeginMap();
  out.Key("rtcal_project").Value(kProjectSchemaVersion);
  out.Key("name").Value(project.name);
  if (!project.description.empty()) out.Key("description").Value(project.description);
  WriteFrame(out, project);
  if (project.site_origin) WriteSite(out, *project.site_origin);
  WriteCameras(out, project.cameras, writing);
  if (!project.targets_path.empty())
    out.Key("targets").Value(writing.Relative(project.targets_path));
  out.Key("images").BeginList();
  for (const auto& image : project.images) WriteImage(out, image, writing);
  out.EndList();
  if (!project.control.empty()) WriteControlSection(out, project, writing);
  if (!project.distances.empty()) WriteDistances(out, project.distances);
  WriteAdjustment(out, project.adjustment);
  if (project.surface) WriteSurface(out, *project.surface, project, writing);
  WriteOutput(out, project, writing);
  out.EndMap();
  const std::string yaml = out.str();

  for (const auto& [file, text] : writing.files) {
    fs::create_directories(file.parent_path());
    WriteFileAtomically(file, text);
  }
  WriteFileAtomically(
      project_file,
      fmt::format("# rtcal calibration project (schema: docs/project-format.md)\n{}\n", yaml));
}

}  // namespace rtcal::io
