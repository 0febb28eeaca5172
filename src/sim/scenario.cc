#include "rtcal/sim/scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/io/points_file.h"

#include "io/surface_fields.h"
#include "io/yaml_field.h"

namespace rtcal::sim {
namespace {

using io::Field;

// A deviation table: columns point and dz_<unit>, '#' comments, tabs/commas/spaces.
std::map<std::string, double> ReadDeviationTable(const std::filesystem::path& path,
                                                 const Field& where) {
  std::ifstream in(path);
  if (!in) where.Fail(fmt::format("names a file that cannot be opened: {}", path.string()));
  const std::string file = path.string();
  std::map<std::string, double> table;
  std::string line;
  int line_number = 0;
  double unit_m = 0.0;
  auto split = [](const std::string& text) {
    std::string normalised = text;
    std::replace(normalised.begin(), normalised.end(), ',', ' ');
    std::replace(normalised.begin(), normalised.end(), '\t', ' ');
    std::istringstream stream(normalised);
    std::vector<std::string> cells;
    for (std::string cell; stream >> cell;) cells.push_back(cell);
    return cells;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (unit_m == 0.0) {
      if (cells.size() != 2 || cells[1].rfind("dz_", 0) != 0) {
        throw InputError("the header must name the columns point and dz_<unit> (dz_mm)",
                         {file, line_number, 1, "header"});
      }
      try {
        unit_m = MetresPer(ParseLengthUnit(cells[1].substr(3), cells[1]));
      } catch (const InvalidArgumentError&) {
        throw InputError(fmt::format("unknown unit in column '{}' (m, mm, um, ft, in)", cells[1]),
                         {file, line_number, 1, cells[1]});
      }
      continue;
    }
    if (cells.size() != 2) {
      throw InputError(fmt::format("expected 2 columns, got {}", cells.size()),
                       {file, line_number, 1, ""});
    }
    char* end = nullptr;
    const double dz = std::strtod(cells[1].c_str(), &end);
    if (end == cells[1].c_str() || *end != '\0' || !std::isfinite(dz)) {
      throw InputError(fmt::format("dz must be a finite number, got '{}'", cells[1]),
                       {file, line_number, 0, "dz"});
    }
    if (!table.emplace(cells[0], dz * unit_m).second) {
      throw InputError(fmt::format("point '{}' is listed twice", cells[0]),
                       {file, line_number, 1, "point"});
    }
  }
  if (table.empty()) throw InputError("the deviation table lists no point", {file, 0, 0, ""});
  return table;
}

double Sigma(const Field& field, bool allow_zero) {
  const double value = field.Length();
  if (!std::isfinite(value) || value < 0 || (!allow_zero && value == 0)) {
    field.Fail(allow_zero ? "must be >= 0" : "must be > 0");
  }
  return value;
}

TapedDistance ReadDistance(const Field& field) {
  field.OnlyKeys({"from", "to", "sigma"});
  TapedDistance d{field["from"].String(), field["to"].String(), Sigma(field["sigma"], false)};
  if (d.from == d.to) field["to"].Fail("must differ from 'from'");
  return d;
}

}  // namespace

std::vector<PlannedTarget> PlanTargets(const TargetSpec& targets, double diameter_m) {
  std::vector<PlannedTarget> planned;
  switch (targets.layout) {
    case TargetLayout::kRings:
      for (std::size_t ring = 0; ring < targets.rings.size(); ++ring) {
        const TargetRing& r = targets.rings[ring];
        // Alternate rings are staggered by half a step so that no two targets line up radially.
        const double phase = (ring % 2 == 1) ? kPi / std::max(1, r.count) : 0.0;
        for (int k = 0; k < r.count; ++k) {
          const double phi = phase + 2.0 * kPi * k / r.count;
          planned.push_back({fmt::format("R{}-{:02}", ring + 1, k + 1),
                             r.radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi))});
        }
      }
      break;
    case TargetLayout::kGrid: {
      if (!(targets.grid_spacing_m > 0)) {
        throw InvalidArgumentError("targets.grid_spacing_m", "> 0",
                                   fmt::format("{}", targets.grid_spacing_m));
      }
      const double radius = 0.5 * diameter_m;
      const int n = static_cast<int>(std::floor(radius / targets.grid_spacing_m));
      int k = 0;
      for (int j = -n; j <= n; ++j) {
        for (int i = -n; i <= n; ++i) {
          const Eigen::Vector2d xy = targets.grid_spacing_m * Eigen::Vector2d(i, j);
          if (xy.norm() > radius * (1.0 + 1e-12)) continue;
          if (!targets.centre_target.empty() && i == 0 && j == 0) continue;  // added below
          planned.push_back({fmt::format("G{}", ++k), xy});
        }
      }
      break;
    }
    case TargetLayout::kFile:
      planned = targets.file_targets;
      break;
  }
  if (!targets.centre_target.empty()) {
    planned.push_back({targets.centre_target, Eigen::Vector2d::Zero()});
  }
  if (planned.empty()) throw InvalidArgumentError("the target layout gives no targets");
  std::set<std::string> ids;
  for (const PlannedTarget& t : planned) {
    if (!ids.insert(t.id).second) {
      throw InvalidArgumentError(fmt::format("target id '{}' is used twice", t.id));
    }
  }
  return planned;
}

Scenario ReadScenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node document = io::LoadYamlFile(path, "scenario file");
  const Field root(document, "", file);
  root.OnlyKeys({"rtcal_scenario", "name", "description", "seed", "reflector", "targets", "cameras",
                 "stations", "noise", "control", "adjustment", "blunders", "surface"});
  const Field version = root["rtcal_scenario"];
  if (version.As<int>("the schema version 1") != kScenarioSchemaVersion) {
    version.Fail(
        fmt::format("must be 1 (the schema this rtcal reads), got {}", version.As<int>("")));
  }
  const std::filesystem::path base = path.parent_path();
  Scenario s;
  s.path = path;
  s.name = root["name"].String();
  if (root.Has("description")) s.description = root["description"].String();
  if (root.Has("seed")) s.seed = root["seed"].As<std::uint64_t>("a whole number >= 0");

  // Reflector.
  const Field reflector = root["reflector"];
  reflector.OnlyKeys({"focal_length", "diameter", "deviations"});
  s.reflector.focal_length_m = reflector["focal_length"].Length();
  if (!(s.reflector.focal_length_m > 0)) reflector["focal_length"].Fail("must be > 0");
  s.reflector.diameter_m = reflector["diameter"].Length();
  if (!(s.reflector.diameter_m > 0)) reflector["diameter"].Fail("must be > 0");
  if (reflector.Has("deviations")) {
    const Field d = reflector["deviations"];
    d.OnlyKeys({"kind", "file", "rms"});
    const std::string kind = d["kind"].Choice({"none", "table", "random"});
    if (kind == "table") {
      s.reflector.deviations = DeviationKind::kTable;
      s.reflector.deviation_file = base / d["file"].String();
      s.reflector.table_dz_m = ReadDeviationTable(s.reflector.deviation_file, d["file"]);
    } else if (kind == "random") {
      s.reflector.deviations = DeviationKind::kRandom;
      s.reflector.random_rms_m = Sigma(d["rms"], false);
    }
  }

  // Targets.
  const Field targets = root["targets"];
  targets.OnlyKeys(
      {"kind", "rings", "spacing", "file", "unit", "scale", "handedness", "axis", "centre_target"});
  const std::string layout = targets["kind"].Choice({"rings", "grid", "file"});
  if (layout == "rings") {
    s.targets.layout = TargetLayout::kRings;
    const Field rings = targets["rings"];
    if (!rings.IsSequence() || rings.size() == 0) rings.Fail("must be a list of rings");
    for (std::size_t k = 0; k < rings.size(); ++k) {
      const Field ring = rings[k];
      ring.OnlyKeys({"radius", "count"});
      TargetRing r{ring["radius"].Length(), ring["count"].As<int>("a whole number")};
      if (!(r.radius_m >= 0) || r.radius_m > 0.5 * s.reflector.diameter_m * (1 + 1e-12)) {
        ring["radius"].Fail("must be between 0 and half the diameter");
      }
      if (r.count < 1) ring["count"].Fail("must be >= 1");
      s.targets.rings.push_back(r);
    }
  } else if (layout == "grid") {
    s.targets.layout = TargetLayout::kGrid;
    s.targets.grid_spacing_m = targets["spacing"].Length();
    if (!(s.targets.grid_spacing_m > 0)) targets["spacing"].Fail("must be > 0");
  } else {
    s.targets.layout = TargetLayout::kFile;
    s.targets.file = base / targets["file"].String();
    io::PointsFileOptions options;
    if (targets.Has("unit")) options.unit = targets["unit"].Unit();
    if (targets.Has("scale")) options.scale_denominator = targets["scale"].Positive();
    if (targets.Has("handedness")) {
      options.handedness = targets["handedness"].Choice({"right", "left"}) == "left"
                               ? io::Handedness::kLeft
                               : io::Handedness::kRight;
    }
    Eigen::Vector3d axis_in_file = Eigen::Vector3d::Zero();
    if (targets.Has("axis")) {
      const Field axis = targets["axis"];
      if (!axis.IsSequence() || axis.size() != 2) axis.Fail("must be a list of 2 numbers (x, y)");
      axis_in_file = Eigen::Vector3d(axis[0].Number(), axis[1].Number(), 0.0);
    }
    const io::PointsTable table = io::ReadPointsTable(s.targets.file, options);
    const Eigen::Vector3d axis_m = io::ToRightHandedMetres(axis_in_file, table.unit, options);
    for (const MeasuredPoint& p : io::ToRightHandedMetres(table)) {
      s.targets.file_targets.push_back({p.id, (p.position_m - axis_m).head<2>()});
    }
  }
  if (targets.Has("centre_target")) s.targets.centre_target = targets["centre_target"].String();
  std::vector<PlannedTarget> planned;
  try {
    planned = PlanTargets(s.targets, s.reflector.diameter_m);
  } catch (const InvalidArgumentError& e) {
    targets.Fail(e.what());
  }
  std::set<std::string> target_ids;
  for (const PlannedTarget& t : planned) target_ids.insert(t.id);
  auto require_target = [&](const Field& field) {
    const std::string id = field.String();
    if (!target_ids.count(id)) field.Fail(fmt::format("names '{}', which is no target", id));
    return id;
  };

  // Cameras.
  const Field cameras = root["cameras"];
  if (!cameras.IsSequence() || cameras.size() == 0) cameras.Fail("must be a list of cameras");
  std::set<std::string> camera_ids;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const Field c = cameras[k];
    c.OnlyKeys({"id", "calibration", "self_calibration"});
    ScenarioCamera camera;
    camera.id = c["id"].String();
    if (!camera_ids.insert(camera.id).second) c["id"].Fail("is used twice");
    camera.calibration_path = base / c["calibration"].String();
    camera.calibration = camera::LoadCameraCalibration(camera.calibration_path.string());
    if (c.Has("self_calibration")) {
      const Field free = c["self_calibration"];
      if (!free.IsSequence()) free.Fail("must be a list of parameter names");
      for (std::size_t j = 0; j < free.size(); ++j) {
        camera.self_calibration.push_back(io::CameraParameter(free[j]));
      }
    }
    s.cameras.push_back(std::move(camera));
  }

  // Stations.
  const Field stations = root["stations"];
  stations.OnlyKeys(
      {"kind", "camera", "base", "distance", "images", "elevation_deg", "aim_height"});
  s.stations.camera_id = stations["camera"].String();
  if (!camera_ids.count(s.stations.camera_id)) {
    stations["camera"].Fail(
        fmt::format("names '{}', which is not in cameras", s.stations.camera_id));
  }
  s.stations.distance_m = stations["distance"].Length();
  if (!(s.stations.distance_m > 0)) stations["distance"].Fail("must be > 0");
  if (stations["kind"].Choice({"stereo_normal", "convergent"}) == "stereo_normal") {
    s.stations.layout = StationLayout::kStereoNormal;
    s.stations.base_m = stations["base"].Length();
    if (!(s.stations.base_m > 0)) stations["base"].Fail("must be > 0");
  } else {
    s.stations.layout = StationLayout::kConvergent;
    s.stations.images = stations["images"].As<int>("a whole number");
    if (s.stations.images < 2) stations["images"].Fail("must be >= 2");
    const double elevation = stations["elevation_deg"].Number();
    if (!(elevation > 0 && elevation <= 90)) stations["elevation_deg"].Fail("must be in (0, 90]");
    s.stations.elevation_rad = elevation * kDegree;
    if (stations.Has("aim_height")) s.stations.aim_height_m = stations["aim_height"].Length();
  }

  // Noise.
  const ScenarioCamera& station_camera =
      *std::find_if(s.cameras.begin(), s.cameras.end(),
                    [&](const ScenarioCamera& c) { return c.id == s.stations.camera_id; });
  const bool plate = station_camera.calibration.kind == camera::CameraKind::kPlate;
  const Field noise = root["noise"];
  noise.OnlyKeys(
      {"image_sigma", "fiducial_sigma", "noise_free", "plate_placement", "plate_deformation"});
  {
    const Field sigma = noise["image_sigma"];
    sigma.OnlyKeys({"value", "unit"});
    if (sigma["unit"].String() == "px") {
      if (plate) sigma["unit"].Fail("must be a length unit for a plate camera, got 'px'");
      s.noise.image_sigma_in_pixels = true;
      s.noise.image_sigma = sigma["value"].Positive();
    } else {
      s.noise.image_sigma = Sigma(sigma, false);
    }
  }
  if (noise.Has("fiducial_sigma")) s.noise.fiducial_sigma_m = Sigma(noise["fiducial_sigma"], true);
  if (noise.Has("noise_free")) s.noise.noise_free = noise["noise_free"].Bool();
  if (noise.Has("plate_placement")) {
    const Field p = noise["plate_placement"];
    p.OnlyKeys({"shift", "rotation_deg"});
    if (p.Has("shift")) s.noise.plate_shift_m = Sigma(p["shift"], true);
    if (p.Has("rotation_deg")) {
      s.noise.plate_rotation_rad = p["rotation_deg"].Number() * kDegree;
      if (s.noise.plate_rotation_rad < 0) p["rotation_deg"].Fail("must be >= 0");
    }
  }
  if (noise.Has("plate_deformation")) {
    const Field p = noise["plate_deformation"];
    p.OnlyKeys({"scale_difference", "shear"});
    if (p.Has("scale_difference")) {
      s.noise.plate_scale_difference = p["scale_difference"].Number();
      if (s.noise.plate_scale_difference < 0) p["scale_difference"].Fail("must be >= 0");
    }
    if (p.Has("shear")) {
      s.noise.plate_shear = p["shear"].Number();
      if (s.noise.plate_shear < 0) p["shear"].Fail("must be >= 0");
    }
  }

  // Control.
  const Field control = root["control"];
  control.OnlyKeys(
      {"rim_levelling", "centre", "azimuth", "chaining_pins", "check_distances", "foreground"});
  std::set<std::string> object_ids = target_ids;
  if (control.Has("foreground")) {
    const Field f = control["foreground"];
    f.OnlyKeys({"sigma", "unit", "points"});
    s.control.foreground_sigma_m = Sigma(f["sigma"], false);
    const double unit = MetresPer(f["unit"].Unit());
    const Field points = f["points"];
    if (!points.IsSequence() || points.size() == 0) points.Fail("must be a list of points");
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Field p = points[k];
      p.OnlyKeys({"id", "position"});
      const Field position = p["position"];
      if (!position.IsSequence() || position.size() != 3) {
        position.Fail("must be a list of 3 numbers (x, y, z)");
      }
      ForegroundPoint point{
          p["id"].String(),
          unit * Eigen::Vector3d(position[0].Number(), position[1].Number(), position[2].Number())};
      if (!object_ids.insert(point.id).second) p["id"].Fail("is already a target or point id");
      s.control.foreground.push_back(point);
    }
  }
  if (control.Has("rim_levelling")) {
    const Field rim = control["rim_levelling"];
    rim.OnlyKeys({"points", "sigma"});
    s.control.rim_sigma_m = Sigma(rim["sigma"], false);
    const Field points = rim["points"];
    if (points.IsSequence()) {
      s.control.rim_auto = false;
      if (points.size() < 3) points.Fail("must list at least 3 rim targets");
      for (std::size_t k = 0; k < points.size(); ++k) {
        s.control.rim_ids.push_back(require_target(points[k]));
      }
    } else if (points.String() != "auto") {
      points.Fail(fmt::format("must be auto or a list of target ids, got '{}'", points.String()));
    }
  } else {
    control.Fail("must give rim_levelling (the heights that level the model)");
  }
  if (control.Has("centre")) s.control.centre_id = require_target(control["centre"]);
  if (control.Has("azimuth")) {
    const Field a = control["azimuth"];
    a.OnlyKeys({"point", "axis", "approximate"});
    s.control.azimuth_id = require_target(a["point"]);
    s.control.azimuth_axis = a["axis"].Choice({"x", "y"}) == "x" ? 0 : 1;
    if (a.Has("approximate"))
      s.control.azimuth_approximate_sigma_m = Sigma(a["approximate"], false);
  }
  auto require_object = [&](const Field& field, const std::string& id) {
    if (!object_ids.count(id)) field.Fail(fmt::format("names '{}', which is no point", id));
  };
  if (control.Has("chaining_pins")) {
    const Field pins = control["chaining_pins"];
    s.control.chaining_pins = ReadDistance(pins);
    require_object(pins["from"], s.control.chaining_pins->from);
    require_object(pins["to"], s.control.chaining_pins->to);
  }
  if (control.Has("check_distances")) {
    const Field checks = control["check_distances"];
    if (!checks.IsSequence()) checks.Fail("must be a list of distances");
    for (std::size_t k = 0; k < checks.size(); ++k) {
      TapedDistance d = ReadDistance(checks[k]);
      require_object(checks[k]["from"], d.from);
      require_object(checks[k]["to"], d.to);
      s.control.check_distances.push_back(d);
    }
  }

  if (root.Has("adjustment")) {
    const Field a = root["adjustment"];
    a.OnlyKeys({"data_snooping"});
    if (a.Has("data_snooping")) {
      const Field snooping = a["data_snooping"];
      if (snooping.IsMap()) {
        snooping.OnlyKeys({"alpha"});
        s.data_snooping = true;
        s.snooping_alpha = snooping["alpha"].Number();
        if (!(s.snooping_alpha > 0 && s.snooping_alpha < 1)) {
          snooping["alpha"].Fail(fmt::format("must be in (0, 1), got {}", s.snooping_alpha));
        }
      } else if (snooping.Bool()) {
        snooping.Fail("must be false or {alpha: …}");
      } else {
        s.data_snooping = false;
      }
    }
  }
  if (root.Has("blunders")) {
    const Field b = root["blunders"];
    b.OnlyKeys({"fraction", "size_sigmas"});
    s.blunders.fraction = b["fraction"].Number();
    if (!(s.blunders.fraction >= 0 && s.blunders.fraction < 1)) {
      b["fraction"].Fail(fmt::format("must be in [0, 1), got {}", s.blunders.fraction));
    }
    if (b.Has("size_sigmas")) {
      const Field size = b["size_sigmas"];
      if (!size.IsSequence() || size.size() != 2) size.Fail("must be [min, max]");
      s.blunders.min_sigmas = size[0].Positive();
      s.blunders.max_sigmas = size[1].Positive();
      if (s.blunders.max_sigmas < s.blunders.min_sigmas) size.Fail("must have min <= max");
    }
  }
  if (root.Has("surface")) {
    const Field section = root["surface"];
    section.OnlyKeys({"construction_axes", "best_fit", "general_quadric", "snooping_alpha", "taper",
                      "focal_zones", "ruze_frequencies", "error_map", "reference"});
    // The design is the reflector's: stated for the shared reader, which requires it.
    YAML::Node node = document["surface"];
    if (section.Has("reference")) {
      const io::ReferenceFocalLength reference = io::ReadReferenceFocalLength(section["reference"]);
      s.surface.reference_focal_length_m = reference.focal_length_m;
      s.surface.reference_source = reference.source;
      node.remove("reference");
    }
    node["design"]["focal_length"]["value"] = fmt::format("{}", s.reflector.focal_length_m);
    node["design"]["focal_length"]["unit"] = "m";
    io::SurfaceAnalysisFields fields = io::ReadSurfaceAnalysisFields(Field(node, "surface", file));
    if (fields.given_vertex) {
      section["construction_axes"].Fail("must be rim or none in a scenario (the vertex is known)");
    }
    s.surface.construction_axes_given = section.Has("construction_axes");
    for (const std::string& id : fields.analysis.construction_axes.rim_ids) {
      if (!target_ids.count(id)) {
        section["construction_axes"]["rim_points"].Fail(
            fmt::format("names '{}', which is no target", id));
      }
    }
    s.surface.analysis = std::move(fields.analysis);
    s.surface.error_map_interval_m = fields.error_map_interval_m;
    // The shared reader falls back to the best-fit axes without construction axes; a scenario
    // gets them from the rim unless it says otherwise, so the choice as written stands.
    s.surface.error_map_on_construction_axes =
        s.surface.construction_axes_given ? fields.error_map_on_construction_axes
        : section.Has("error_map") && section["error_map"].Has("axes")
            ? section["error_map"]["axes"].String() == "construction"
            : true;
  }
  s.surface.analysis.design_focal_length_m = s.reflector.focal_length_m;
  return s;
}

}  // namespace rtcal::sim
