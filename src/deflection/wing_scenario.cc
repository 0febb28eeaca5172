// Reading the wing-deflection scenario (wing_simulation.h).

#include <cstdint>
#include <set>

#include <fmt/format.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/units.h"
#include "rtcal/deflection/wing_simulation.h"
#include "rtcal/io/yaml_field.h"

#include "deflection/analysis_field.h"
#include "deflection/control_grid.h"

namespace rtcal::deflection {
namespace {

using io::Field;

int PositiveCount(const Field& field) {
  const int value = field.Int("an integer");
  if (value < 1) field.Fail(fmt::format("must be ≥ 1, got {}", value));
  return value;
}

void ReadNoise(const Field& noise, sim::NoiseSpec& spec) {
  noise.OnlyKeys({"image_sigma", "fiducial_sigma", "plate_placement"});
  spec.image_sigma = noise["image_sigma"].PositiveLength();
  if (noise.Has("fiducial_sigma")) spec.fiducial_sigma_m = noise["fiducial_sigma"].Length();
  if (noise.Has("plate_placement")) {
    const Field placement = noise["plate_placement"];
    placement.OnlyKeys({"shift", "rotation_deg"});
    if (placement.Has("shift")) spec.plate_shift_m = placement["shift"].Length();
    if (placement.Has("rotation_deg")) {
      spec.plate_rotation_rad = placement["rotation_deg"].Number() * kDegree;
    }
  }
}

void ReadDynamic(const Field& dynamic, WingScenario& scenario) {
  dynamic.OnlyKeys(
      {"samples", "interval_s", "frequency_hz", "damping_per_s", "amplitude", "simultaneity"});
  DynamicSeries series;
  series.samples = PositiveCount(dynamic["samples"]);
  if (series.samples < 2) dynamic["samples"].Fail("must be ≥ 2");
  if (series.samples > kMaxDynamicSamples) {
    dynamic["samples"].Fail(fmt::format("must be at most {}", kMaxDynamicSamples));
  }
  series.interval_s = dynamic["interval_s"].Positive();
  series.frequency_hz = dynamic["frequency_hz"].Positive();
  series.damping_per_s = dynamic.NumberOr("damping_per_s", series.damping_per_s);
  series.amplitude_m = dynamic["amplitude"].Length();
  const Field simultaneity = dynamic["simultaneity"];
  simultaneity.OnlyKeys({"bias_ms", "sigma_ms"});
  series.simultaneity_bias_s = 1e-3 * simultaneity["bias_ms"].Number();
  series.simultaneity_sigma_s = 1e-3 * simultaneity["sigma_ms"].Number();
  if (series.simultaneity_sigma_s < 0.0) simultaneity["sigma_ms"].Fail("must be ≥ 0");
  scenario.dynamic = series;
}

}  // namespace

WingScenario ReadWingScenario(const std::filesystem::path& path) {
  const Field root = Field::LoadFile(path, "deflection scenario");
  root.OnlyKeys({"rtcal_deflection_scenario", "name", "description", "seed", "unit", "camera",
                 "stations", "noise", "wing", "board", "plugs", "loads", "dynamic", "moved_control",
                 "analysis"});
  root.RequireSchemaVersion("rtcal_deflection_scenario", 1);
  WingScenario s;
  s.path = path;
  s.name = root["name"].String();
  s.description = root.StringOr("description", s.description);
  if (root.Has("seed")) s.seed = root["seed"].UInt64("a non-negative integer");
  s.unit = root["unit"].Unit();
  const double scale = MetresPer(s.unit);

  const Field camera = root["camera"];
  camera.OnlyKeys({"id", "calibration"});
  s.camera.id = camera["id"].String();
  s.camera.calibration_path = path.parent_path() / camera["calibration"].String();
  s.camera.calibration = camera::LoadCameraCalibration(s.camera.calibration_path.string());

  const Field stations = root["stations"];
  stations.OnlyKeys({"distance", "elevation_deg"});
  s.distance_m = stations["distance"].PositiveLength();
  s.elevation_rad = stations["elevation_deg"].Positive() * kDegree;
  if (s.elevation_rad >= 0.5 * kPi) stations["elevation_deg"].Fail("must be < 90");

  ReadNoise(root["noise"], s.noise);

  const Field wing = root["wing"];
  wing.OnlyKeys({"chord", "span", "chord_targets", "span_targets"});
  s.chord_m = scale * wing["chord"].Positive();
  s.span_m = scale * wing["span"].Positive();
  s.chord_targets = PositiveCount(wing["chord_targets"]);
  s.span_targets = PositiveCount(wing["span_targets"]);
  const std::int64_t wing_targets = std::int64_t{s.chord_targets} * s.span_targets;
  if (wing_targets > sim::kMaxPlannedTargets) {
    wing.Fail(fmt::format("chord_targets × span_targets gives {} targets; at most {}", wing_targets,
                          sim::kMaxPlannedTargets));
  }

  const Field board = root["board"];
  board.OnlyKeys({"half_width", "half_length", "grid", "control_every", "sigma"});
  s.board_half_width_m = scale * board["half_width"].Positive();
  s.board_half_length_m = scale * board["half_length"].Positive();
  s.grid_m = scale * board["grid"].Positive();
  if (board.Has("control_every")) s.control_every = PositiveCount(board["control_every"]);
  s.control_sigma_m = board["sigma"].PositiveLength();
  const double grid_points = internal::ControlGridOf(s).Intersections();
  if (!(grid_points <= sim::kMaxPlannedTargets)) {
    board["grid"].Fail(
        fmt::format("gives {:.4g} control intersections on the board (every {} "
                    "lines); at most {}",
                    grid_points, s.control_every, sim::kMaxPlannedTargets));
  }
  if (2.0 * s.board_half_width_m <= s.chord_m || 2.0 * s.board_half_length_m <= s.span_m) {
    board.Fail("must be larger than the wing (half_width > chord / 2, half_length > span / 2)");
  }

  std::set<std::string> ids;
  if (root.Has("plugs")) {
    const Field plugs = root["plugs"];
    for (std::size_t k = 0; k < plugs.size(); ++k) {
      const Field p = plugs[k];
      p.OnlyKeys({"id", "height", "at"});
      HeightPlug plug{p["id"].String(), scale * p["height"].Positive(), scale * p["at"].Vector2()};
      if (!ids.insert(plug.id).second) p["id"].Fail("is used twice");
      s.plugs.push_back(plug);
    }
  }
  const Field loads = root["loads"];
  if (!loads.IsSequence() || loads.size() < 2) {
    loads.Fail("must list the reference and at least one more load");
  }
  std::set<std::string> epochs;
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const Field l = loads[k];
    l.OnlyKeys({"id", "load", "tip"});
    WingLoad load{l["id"].String(), l.StringOr("load", ""), l["tip"].Length()};
    if (!epochs.insert(load.id).second) l["id"].Fail("is used twice");
    s.loads.push_back(load);
  }
  if (root.Has("dynamic")) ReadDynamic(root["dynamic"], s);
  if (root.Has("moved_control")) {
    const Field moved = root["moved_control"];
    for (std::size_t k = 0; k < moved.size(); ++k) {
      const Field m = moved[k];
      m.OnlyKeys({"epoch", "point", "offset", "unit"});
      const double offset_scale = MetresPer(m["unit"].Unit());
      MovedControl c{m["epoch"].String(), m["point"].String(),
                     offset_scale * m["offset"].Vector3()};
      if (!epochs.count(c.epoch_id)) m["epoch"].Fail("is no load epoch");
      s.moved_control.push_back(c);
    }
  }
  if (root.Has("analysis")) s.analysis = ReadAnalysisSettings(root["analysis"], s.analysis);
  return s;
}

}  // namespace rtcal::deflection
