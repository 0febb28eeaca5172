#include "rtcal/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/io/points_file.h"
#include "rtcal/io/project.h"
#include "rtcal/io/surface_fields.h"
#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::sim {
namespace {

using io::Field;

// A deviation table: columns point and dz_<unit> (text_table.h).
std::map<std::string, double> ReadDeviationTable(const std::filesystem::path& path) {
  const io::TextTable table = io::ReadTextTable(path, "deviation table");
  std::string unit_text;
  if (table.columns.size() != 2 || table.Find("dz", &unit_text) != 1 || unit_text.empty()) {
    throw InputError("the header must name the columns point and dz_<unit> (dz_mm)",
                     {table.path, table.header_line, 1, "header"});
  }
  double unit_m = 0.0;
  try {
    unit_m = MetresPer(ParseLengthUnit(unit_text));
  } catch (const InvalidArgumentError&) {
    throw InputError(
        fmt::format("unknown unit in column '{}' (m, mm, um, ft, in)", table.columns[1]),
        {table.path, table.header_line, 2, table.columns[1]});
  }
  std::map<std::string, double> dz_m;
  for (const io::TextTable::Row& row : table.rows) {
    const std::string& id = table.Text(row, 0);
    const std::optional<double> dz = io::ParseNumber(table.Text(row, 1));
    if (!dz) {
      throw InputError(fmt::format("dz must be a finite number, got '{}'", table.Text(row, 1)),
                       {table.path, row.line, 2, "dz"});
    }
    if (!dz_m.emplace(id, *dz * unit_m).second) {
      throw InputError(fmt::format("point '{}' is listed twice", id),
                       {table.path, row.line, 1, "point"});
    }
  }
  return dz_m;
}

// A length >= 0 (a sigma that may be zero).
double NonNegativeLength(const Field& field) {
  const double value = field.Length();
  if (value < 0) field.Fail("must be >= 0");
  return value;
}

TapedDistance ReadDistance(const Field& field) {
  field.OnlyKeys({"from", "to", "sigma"});
  TapedDistance d{field["from"].String(), field["to"].String(), field["sigma"].PositiveLength()};
  if (d.from == d.to) field["to"].Fail("must differ from 'from'");
  return d;
}

}  // namespace

const ScenarioCamera& StationCamera(const Scenario& scenario) {
  for (const ScenarioCamera& camera : scenario.cameras) {
    if (camera.id == scenario.stations.camera_id) return camera;
  }
  throw InvalidArgumentError(
      fmt::format("the stations' camera '{}' is not in the scenario", scenario.stations.camera_id));
}

std::vector<PlannedTarget> PlanTargets(const TargetSpec& targets, double diameter_m) {
  std::vector<PlannedTarget> planned;
  switch (targets.layout) {
    case TargetLayout::kRings: {
      std::int64_t count = 0;
      for (const TargetRing& r : targets.rings) count += r.count;
      if (count > kMaxPlannedTargets) {
        throw InvalidArgumentError("targets.rings",
                                   fmt::format("at most {} targets in all", kMaxPlannedTargets),
                                   fmt::format("{}", count));
      }
      planned.reserve(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)) + 1);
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
    }
    case TargetLayout::kGrid: {
      if (!(targets.grid_spacing_m > 0)) {
        throw InvalidArgumentError("targets.grid_spacing_m", "> 0",
                                   fmt::format("{}", targets.grid_spacing_m));
      }
      const double radius = 0.5 * diameter_m;
      // At most kMaxSteps spacings across the radius (π·250² ≈ 196,000 ≤ kMaxPlannedTargets
      // targets): a finer grid is no network anyone adjusts, and the step count must fit an int
      // (a fuzzed 2·10⁵¹ m dish made the conversion undefined).
      constexpr double kMaxSteps = 250;
      const double steps = radius / targets.grid_spacing_m;
      if (!(steps <= kMaxSteps)) {
        throw InvalidArgumentError(
            "targets.spacing",
            fmt::format("at most {:g} spacings across the dish's radius", kMaxSteps),
            fmt::format("{:g} (radius {:g} m, spacing {:g} m)", steps, radius,
                        targets.grid_spacing_m));
      }
      const int n = static_cast<int>(std::floor(steps));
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

namespace {

ReflectorSpec ReadReflector(const Field& reflector, const std::filesystem::path& base) {
  reflector.OnlyKeys({"focal_length", "diameter", "deviations"});
  ReflectorSpec spec;
  spec.focal_length_m = reflector["focal_length"].PositiveLength();
  spec.diameter_m = reflector["diameter"].PositiveLength();
  if (reflector.Has("deviations")) {
    const Field d = reflector["deviations"];
    d.OnlyKeys({"kind", "file", "rms"});
    spec.deviations = d["kind"].Choice<DeviationKind>({{"none", DeviationKind::kNone},
                                                       {"table", DeviationKind::kTable},
                                                       {"random", DeviationKind::kRandom}});
    if (spec.deviations == DeviationKind::kTable) {
      spec.deviation_file = base / d["file"].String();
      spec.table_dz_m = ReadDeviationTable(spec.deviation_file);
    } else if (spec.deviations == DeviationKind::kRandom) {
      spec.random_rms_m = d["rms"].PositiveLength();
    }
  }
  return spec;
}

// Targets from a points file, in the dish frame: about the given axis position.
std::vector<PlannedTarget> ReadFileTargets(const Field& targets,
                                           const std::filesystem::path& file) {
  io::PointsFileOptions options;
  if (targets.Has("unit")) options.unit = targets["unit"].Unit();
  options.scale_denominator = targets.PositiveOr("scale", options.scale_denominator);
  if (targets.Has("handedness")) options.handedness = targets["handedness"].Handedness();
  Eigen::Vector3d axis_in_file = Eigen::Vector3d::Zero();
  if (targets.Has("axis")) axis_in_file.head<2>() = targets["axis"].Vector2();
  const io::PointsTable table = io::ReadPointsTable(file, options);
  const Eigen::Vector3d axis_m = io::ToRightHandedMetres(axis_in_file, table.unit, options);
  std::vector<PlannedTarget> planned;
  for (const MeasuredPoint& p : io::ToRightHandedMetres(table)) {
    planned.push_back({p.id, (p.position_m - axis_m).head<2>()});
  }
  return planned;
}

TargetSpec ReadTargets(const Field& targets, const ReflectorSpec& reflector,
                       const std::filesystem::path& base) {
  targets.OnlyKeys(
      {"kind", "rings", "spacing", "file", "unit", "scale", "handedness", "axis", "centre_target"});
  TargetSpec spec;
  spec.layout = targets["kind"].Choice<TargetLayout>({{"rings", TargetLayout::kRings},
                                                      {"grid", TargetLayout::kGrid},
                                                      {"file", TargetLayout::kFile}});
  if (spec.layout == TargetLayout::kRings) {
    const Field rings = targets["rings"];
    if (!rings.IsSequence() || rings.size() == 0) rings.Fail("must be a list of rings");
    std::int64_t total = 0;
    for (std::size_t k = 0; k < rings.size(); ++k) {
      const Field ring = rings[k];
      ring.OnlyKeys({"radius", "count"});
      TargetRing r{ring["radius"].Length(), ring["count"].Int()};
      if (!(r.radius_m >= 0) || r.radius_m > 0.5 * reflector.diameter_m * (1 + 1e-12)) {
        ring["radius"].Fail("must be between 0 and half the diameter");
      }
      if (r.count < 1) ring["count"].Fail("must be >= 1");
      total += r.count;
      if (total > kMaxPlannedTargets) {
        ring["count"].Fail(fmt::format("brings the rings to {} targets; at most {} in all", total,
                                       kMaxPlannedTargets));
      }
      spec.rings.push_back(r);
    }
  } else if (spec.layout == TargetLayout::kGrid) {
    spec.grid_spacing_m = targets["spacing"].PositiveLength();
  } else {
    spec.file = base / targets["file"].String();
    spec.file_targets = ReadFileTargets(targets, spec.file);
  }
  spec.centre_target = targets.StringOr("centre_target", "");
  return spec;
}

StationSpec ReadStations(const Field& stations, const std::vector<ScenarioCamera>& cameras) {
  stations.OnlyKeys(
      {"kind", "camera", "base", "distance", "images", "elevation_deg", "aim_height"});
  StationSpec spec;
  spec.camera_id = stations["camera"].String();
  if (std::none_of(cameras.begin(), cameras.end(),
                   [&](const ScenarioCamera& c) { return c.id == spec.camera_id; })) {
    stations["camera"].Fail(fmt::format("names '{}', which is not in cameras", spec.camera_id));
  }
  spec.distance_m = stations["distance"].PositiveLength();
  spec.layout =
      stations["kind"].Choice<StationLayout>({{"stereo_normal", StationLayout::kStereoNormal},
                                              {"convergent", StationLayout::kConvergent}});
  if (spec.layout == StationLayout::kStereoNormal) {
    spec.base_m = stations["base"].PositiveLength();
  } else {
    spec.images = stations["images"].Int();
    if (spec.images < 2 || spec.images > kMaxConvergentImages) {
      stations["images"].Fail(fmt::format("must be 2 … {}", kMaxConvergentImages));
    }
    const double elevation = stations["elevation_deg"].Number();
    if (!(elevation > 0 && elevation <= 90)) stations["elevation_deg"].Fail("must be in (0, 90]");
    spec.elevation_rad = elevation * kDegree;
    if (stations.Has("aim_height")) spec.aim_height_m = stations["aim_height"].Length();
  }
  return spec;
}

// A number >= 0 of `section`'s `key`, or `fallback` when not given.
double NonNegativeOr(const Field& section, const char* key, double fallback) {
  if (!section.Has(key)) return fallback;
  const double value = section[key].Number();
  if (value < 0) section[key].Fail("must be >= 0");
  return value;
}

// `plate`: the stations' camera is a plate camera, whose image sigma is a length.
NoiseSpec ReadNoise(const Field& noise, bool plate) {
  noise.OnlyKeys(
      {"image_sigma", "fiducial_sigma", "noise_free", "plate_placement", "plate_deformation"});
  NoiseSpec spec;
  const Field sigma = noise["image_sigma"];
  sigma.OnlyKeys({"value", "unit"});
  if (sigma["unit"].String() == "px") {
    if (plate) sigma["unit"].Fail("must be a length unit for a plate camera, got 'px'");
    spec.image_sigma_in_pixels = true;
    spec.image_sigma = sigma["value"].Positive();
  } else {
    spec.image_sigma = sigma.PositiveLength();
  }
  if (noise.Has("fiducial_sigma")) {
    spec.fiducial_sigma_m = NonNegativeLength(noise["fiducial_sigma"]);
  }
  spec.noise_free = noise.BoolOr("noise_free", spec.noise_free);
  if (noise.Has("plate_placement")) {
    const Field p = noise["plate_placement"];
    p.OnlyKeys({"shift", "rotation_deg"});
    if (p.Has("shift")) spec.plate_shift_m = NonNegativeLength(p["shift"]);
    spec.plate_rotation_rad =
        NonNegativeOr(p, "rotation_deg", spec.plate_rotation_rad / kDegree) * kDegree;
  }
  if (noise.Has("plate_deformation")) {
    const Field p = noise["plate_deformation"];
    p.OnlyKeys({"scale_difference", "shear"});
    spec.plate_scale_difference = NonNegativeOr(p, "scale_difference", spec.plate_scale_difference);
    spec.plate_shear = NonNegativeOr(p, "shear", spec.plate_shear);
  }
  return spec;
}

std::vector<ForegroundPoint> ReadForeground(const Field& f, std::set<std::string>& object_ids,
                                            double* sigma_m) {
  f.OnlyKeys({"sigma", "unit", "points"});
  *sigma_m = f["sigma"].PositiveLength();
  const double unit = MetresPer(f["unit"].Unit());
  const Field points = f["points"];
  if (!points.IsSequence() || points.size() == 0) points.Fail("must be a list of points");
  std::vector<ForegroundPoint> foreground;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Field p = points[k];
    p.OnlyKeys({"id", "position"});
    ForegroundPoint point{p["id"].String(), unit * p["position"].Vector3()};
    if (!object_ids.insert(point.id).second) p["id"].Fail("is already a target or point id");
    foreground.push_back(point);
  }
  return foreground;
}

ControlSpec ReadControl(const Field& control, const std::set<std::string>& target_ids) {
  control.OnlyKeys(
      {"rim_levelling", "centre", "azimuth", "chaining_pins", "check_distances", "foreground"});
  ControlSpec spec;
  auto require_target = [&](const Field& field) {
    const std::string id = field.String();
    if (!target_ids.count(id)) field.Fail(fmt::format("names '{}', which is no target", id));
    return id;
  };
  std::set<std::string> object_ids = target_ids;
  if (control.Has("foreground")) {
    spec.foreground = ReadForeground(control["foreground"], object_ids, &spec.foreground_sigma_m);
  }
  if (!control.Has("rim_levelling")) {
    control.Fail("must give rim_levelling (the heights that level the model)");
  }
  const Field rim = control["rim_levelling"];
  rim.OnlyKeys({"points", "sigma"});
  spec.rim_sigma_m = rim["sigma"].PositiveLength();
  const Field points = rim["points"];
  if (points.IsSequence()) {
    spec.rim_auto = false;
    if (points.size() < 3) points.Fail("must list at least 3 rim targets");
    for (std::size_t k = 0; k < points.size(); ++k)
      spec.rim_ids.push_back(require_target(points[k]));
  } else if (points.String() != "auto") {
    points.Fail(fmt::format("must be auto or a list of target ids, got '{}'", points.String()));
  }
  if (control.Has("centre")) spec.centre_id = require_target(control["centre"]);
  if (control.Has("azimuth")) {
    const Field a = control["azimuth"];
    a.OnlyKeys({"point", "axis", "approximate"});
    spec.azimuth_id = require_target(a["point"]);
    spec.azimuth_axis = a["axis"].Choice<int>({{"x", 0}, {"y", 1}});
    if (a.Has("approximate")) spec.azimuth_approximate_sigma_m = a["approximate"].PositiveLength();
  }
  // A taped distance between two points of the object (targets or foreground points).
  auto read_distance = [&](const Field& field) {
    TapedDistance d = ReadDistance(field);
    for (const char* end : {"from", "to"}) {
      const std::string id = field[end].String();
      if (!object_ids.count(id)) field[end].Fail(fmt::format("names '{}', which is no point", id));
    }
    return d;
  };
  if (control.Has("chaining_pins")) spec.chaining_pins = read_distance(control["chaining_pins"]);
  if (control.Has("check_distances")) {
    const Field checks = control["check_distances"];
    if (!checks.IsSequence()) checks.Fail("must be a list of distances");
    for (std::size_t k = 0; k < checks.size(); ++k) {
      spec.check_distances.push_back(read_distance(checks[k]));
    }
  }
  return spec;
}

void ReadAdjustment(const Field& a, Scenario& s) {
  a.OnlyKeys({"data_snooping"});
  if (!a.Has("data_snooping")) return;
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

BlunderSpec ReadBlunders(const Field& b) {
  b.OnlyKeys({"fraction", "size_sigmas"});
  BlunderSpec spec;
  spec.fraction = b["fraction"].Number();
  if (!(spec.fraction >= 0 && spec.fraction < 1)) {
    b["fraction"].Fail(fmt::format("must be in [0, 1), got {}", spec.fraction));
  }
  if (b.Has("size_sigmas")) {
    const Field size = b["size_sigmas"];
    if (!size.IsSequence() || size.size() != 2) size.Fail("must be [min, max]");
    spec.min_sigmas = size[0].Positive();
    spec.max_sigmas = size[1].Positive();
    if (spec.max_sigmas < spec.min_sigmas) size.Fail("must have min <= max");
  }
  return spec;
}

// The surface analysis; its design is the reflector's.
SurfaceSpec ReadSurface(const Field& section, double design_focal_length_m,
                        const std::set<std::string>& target_ids) {
  section.OnlyKeys({"construction_axes", "best_fit", "general_quadric", "snooping_alpha", "taper",
                    "focal_zones", "ruze_frequencies", "error_map", "reference"});
  SurfaceSpec spec;
  io::SurfaceAnalysisFields fields = io::ReadSurfaceAnalysisFields(section, design_focal_length_m);
  if (fields.given_vertex) {
    section["construction_axes"].Fail("must be rim or none in a scenario (the vertex is known)");
  }
  spec.construction_axes_given = section.Has("construction_axes");
  for (const std::string& id : fields.analysis.construction_axes.rim_ids) {
    if (!target_ids.count(id)) {
      section["construction_axes"]["rim_points"].Fail(
          fmt::format("names '{}', which is no target", id));
    }
  }
  spec.analysis = std::move(fields.analysis);
  spec.error_map_interval_m = fields.error_map_interval_m;
  // The shared reader falls back to the best-fit axes without construction axes; a scenario
  // gets them from the rim unless it says otherwise, so the choice as written stands.
  spec.error_map_on_construction_axes =
      spec.construction_axes_given ? fields.error_map_on_construction_axes
      : section.Has("error_map") && section["error_map"].Has("axes")
          ? section["error_map"]["axes"].String() == "construction"
          : true;
  return spec;
}

}  // namespace

Scenario ReadScenario(const std::filesystem::path& path) {
  const Field root = Field::LoadFile(path, "scenario file");
  root.OnlyKeys({"rtcal_scenario", "name", "description", "seed", "reflector", "targets", "cameras",
                 "stations", "noise", "control", "adjustment", "blunders", "surface"});
  root.RequireSchemaVersion("rtcal_scenario", kScenarioSchemaVersion);
  const std::filesystem::path base = path.parent_path();
  Scenario s;
  s.path = path;
  s.name = root["name"].String();
  s.description = root.StringOr("description", "");
  if (root.Has("seed")) s.seed = root["seed"].UInt64("a whole number >= 0");
  s.reflector = ReadReflector(root["reflector"], base);
  s.targets = ReadTargets(root["targets"], s.reflector, base);
  std::vector<PlannedTarget> planned;
  try {
    planned = PlanTargets(s.targets, s.reflector.diameter_m);
  } catch (const InvalidArgumentError& e) {
    root["targets"].Fail(e.what());
  }
  std::set<std::string> target_ids;
  for (const PlannedTarget& t : planned) target_ids.insert(t.id);
  s.cameras = io::ReadCameraList(root["cameras"], base);
  s.stations = ReadStations(root["stations"], s.cameras);
  s.noise =
      ReadNoise(root["noise"], StationCamera(s).calibration.kind == camera::CameraKind::kPlate);
  s.control = ReadControl(root["control"], target_ids);
  if (root.Has("adjustment")) ReadAdjustment(root["adjustment"], s);
  if (root.Has("blunders")) s.blunders = ReadBlunders(root["blunders"]);
  if (root.Has("surface")) {
    s.surface = ReadSurface(root["surface"], s.reflector.focal_length_m, target_ids);
  }
  s.surface.analysis.design_focal_length_m = s.reflector.focal_length_m;
  return s;
}

}  // namespace rtcal::sim
