// The simulated wing-deflection epochs (wing_simulation.h), made by the project simulator.

#include "rtcal/deflection/wing_simulation.h"

#include <algorithm>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/core/units.h"

#include "deflection/control_grid.h"

namespace rtcal::deflection {
namespace {

// The wing targets, the grid control and the plugs, in the frame of wing_simulation.h.
struct Layout {
  std::vector<sim::PlannedTarget> wing;
  std::vector<sim::ForegroundPoint> grid;
};

Layout PlanLayout(const WingScenario& s) {
  // A scenario built in memory has not been through the reader's bounds.
  const internal::ControlGridLines grid = internal::ControlGridOf(s);
  const double wing_targets = static_cast<double>(s.chord_targets) * s.span_targets;
  if (!(wing_targets <= sim::kMaxPlannedTargets &&
        grid.Intersections() <= sim::kMaxPlannedTargets)) {
    throw InvalidArgumentError("wing targets and control intersections",
                               fmt::format("at most {} each", sim::kMaxPlannedTargets),
                               fmt::format("{} and {:.4g}", wing_targets, grid.Intersections()));
  }
  Layout layout;
  const double inset = 0.5 * s.grid_m;  // targets half a grid step inside the chord edges
  for (int j = 1; j <= s.span_targets; ++j) {
    const double y = -0.5 * s.span_m + s.span_m * j / s.span_targets;
    for (int i = 1; i <= s.chord_targets; ++i) {
      const double x = s.chord_targets == 1
                           ? 0.0
                           : -0.5 * s.chord_m + inset +
                                 (s.chord_m - 2.0 * inset) * (i - 1) / (s.chord_targets - 1);
      layout.wing.push_back({fmt::format("W{}-{}", i, j), Eigen::Vector2d(x, y)});
    }
  }
  // Grid intersections every `control_every` lines, off the wing by at least half a step.
  const double step = s.grid_m * s.control_every;
  const int columns = static_cast<int>(grid.across);
  const int rows = static_cast<int>(grid.along);
  for (int r = -rows; r <= rows; ++r) {
    for (int c = -columns; c <= columns; ++c) {
      const Eigen::Vector2d xy(c * step, r * step);
      const bool on_wing = std::abs(xy.x()) < 0.5 * s.chord_m + 0.5 * s.grid_m &&
                           std::abs(xy.y()) < 0.5 * s.span_m + 0.5 * s.grid_m;
      if (on_wing) continue;
      layout.grid.push_back({fmt::format("G{}-{}", c + columns + 1, r + rows + 1),
                             Eigen::Vector3d(xy.x(), xy.y(), 0.0)});
    }
  }
  return layout;
}

// One epoch's scenario: the flat model with its deflection (and the plugs' heights) as the
// deviation table, the grid as foreground control.
sim::Scenario EpochScenario(const WingScenario& s, const Layout& layout, const std::string& epoch,
                            double tip_m, std::uint64_t seed) {
  sim::Scenario scenario;
  scenario.name = s.name + " — epoch " + epoch;
  scenario.description = s.description;
  scenario.seed = seed;
  scenario.reflector.flat = true;
  scenario.reflector.diameter_m = 2.0 * std::hypot(s.board_half_width_m, s.board_half_length_m);
  scenario.reflector.deviations = sim::DeviationKind::kTable;
  scenario.targets.layout = sim::TargetLayout::kFile;
  scenario.targets.file_targets = layout.wing;
  for (const sim::PlannedTarget& t : layout.wing) {
    scenario.reflector.table_dz_m[t.id] =
        CantileverDeflection(tip_m, s.span_m, t.xy_m.y() + 0.5 * s.span_m);
  }
  for (const HeightPlug& plug : s.plugs) {
    scenario.targets.file_targets.push_back({plug.id, plug.xy_m});
    scenario.reflector.table_dz_m[plug.id] = plug.height_m;
  }
  scenario.cameras = {s.camera};
  scenario.stations.layout = sim::StationLayout::kConvergent;
  scenario.stations.camera_id = s.camera.id;
  scenario.stations.distance_m = s.distance_m;
  scenario.stations.images = 2;
  scenario.stations.elevation_rad = s.elevation_rad;
  scenario.stations.aim_height_m = 0.0;
  scenario.noise = s.noise;
  scenario.control.rim_auto = false;
  scenario.control.foreground_sigma_m = s.control_sigma_m;
  scenario.control.foreground = layout.grid;
  std::vector<sim::ForegroundPoint>& grid = scenario.control.foreground;
  for (const MovedControl& moved : s.moved_control) {
    if (moved.epoch_id != epoch) continue;
    sim::ForegroundPoint* point = FindBy(grid, &sim::ForegroundPoint::id, moved.point_id);
    if (!point) {
      throw InvalidArgumentError("moved_control.point", "a grid control point",
                                 "'" + moved.point_id + "'");
    }
    point->position_m += moved.offset_m;
  }
  scenario.data_snooping = false;
  return scenario;
}

// Every epoch measures against the grid's one set of surveyed coordinates (the reference
// epoch's draw), and checks the plugs against their machined heights.
void ShareControl(const std::vector<io::ProjectControlPoint>& surveyed, const WingScenario& s,
                  io::Project& project) {
  project.control = surveyed;
  for (const HeightPlug& plug : s.plugs) {
    const adjust::ControlPoint check{
        plug.id, Eigen::Vector3d(plug.xy_m.x(), plug.xy_m.y(), plug.height_m),
        Eigen::Vector3d::Constant(adjust::kFreeAxis), /*check_only=*/true};
    project.control.push_back({check, 0});
  }
}

double TipAt(const DynamicSeries& d, double t) {
  return d.amplitude_m * std::exp(-d.damping_per_s * t) * std::cos(2.0 * kPi * d.frequency_hz * t);
}

capture::ExposureRecord Record(std::int64_t counter, const std::string& image_id,
                               const std::string& camera, int channel, double t_s) {
  // A fictitious monotonic clock starting at 1000 s, the realtime clock at 2026-01-01T00:00Z.
  constexpr std::int64_t kMonotonicStart = 1'000'000'000'000;
  constexpr std::int64_t kRealtimeStart = 1'767'225'600'000'000'000;
  constexpr std::int64_t kSwitchNs = 2'000'000;  // relay switching time before the exposure
  constexpr std::int64_t kSpreadNs = 50'000;     // trigger-calibration uncertainty
  const auto instant = kMonotonicStart + static_cast<std::int64_t>(std::llround(t_s * 1e9));
  capture::ExposureRecord record;
  record.counter = counter;
  record.image_id = image_id;
  record.event.camera = camera;
  record.event.device_id = "SIM01";
  record.event.channel = channel;
  record.event.submit_ns = instant - kSwitchNs - 100'000;
  record.event.complete_ns = instant - kSwitchNs;
  record.event.realtime_ns = kRealtimeStart + (record.event.submit_ns - kMonotonicStart);
  record.event.release_ns = instant + 100'000'000;
  record.event.readback = capture::ReadBack::kOk;
  record.event.readback_mask = static_cast<std::uint8_t>(1u << (channel - 1));
  record.instant = {instant, instant - kSpreadNs, instant + kSpreadNs, true};
  return record;
}

}  // namespace

double CantileverDeflection(double tip_m, double span_m, double s_m) noexcept {
  const double s = std::clamp(s_m, 0.0, span_m);
  return tip_m * s * s * (3.0 * span_m - s) / (2.0 * span_m * span_m * span_m);
}

SimulatedWing SimulateWing(const WingScenario& s) {
  const Layout layout = PlanLayout(s);
  SimulatedWing wing;
  EpochSet& set = wing.set;
  set.name = s.name;
  set.reference_id = s.loads.front().id;
  set.analysis = s.analysis;
  set.model.unit = s.unit;
  set.model.span_axis = 1;
  set.model.root_m = -0.5 * s.span_m;
  const double c = 0.5 * s.chord_m;
  const double l = 0.5 * s.span_m;
  set.model.outline_m = {{-c, -l}, {c, -l}, {c, l}, {-c, l}};

  for (std::size_t k = 0; k < s.loads.size(); ++k) {
    const WingLoad& load = s.loads[k];
    wing.projects.push_back(sim::SimulateProject(
        EpochScenario(s, layout, load.id, load.tip_m, s.seed + static_cast<std::uint64_t>(k))));
    set.epochs.push_back({load.id, load.label, load.id + "/project.yaml", {}, std::nullopt});
  }
  const std::vector<io::ProjectControlPoint> surveyed = wing.projects.front().project.control;

  if (s.dynamic) {
    const DynamicSeries& d = *s.dynamic;
    SeededRandom random(s.seed + 999);
    set.exposure_log_path = "exposures.tsv";
    for (int i = 0; i < d.samples; ++i) {
      const double t1 = i * d.interval_s;
      const double t2 = t1 + d.simultaneity_bias_s + d.simultaneity_sigma_s * random.Gaussian();
      const std::string id = fmt::format("T{:02}", i + 1);
      const auto seed = s.seed + 1000 + 2 * static_cast<std::uint64_t>(i);
      sim::SimulatedProject first =
          sim::SimulateProject(EpochScenario(s, layout, id, TipAt(d, t1), seed));
      const sim::SimulatedProject second =
          sim::SimulateProject(EpochScenario(s, layout, id, TipAt(d, t2), seed + 1));
      first.project.images.at(1) = second.project.images.at(1);
      first.truth.images.at(1) = second.truth.images.at(1);
      const auto counter = static_cast<std::int64_t>(i + 1);
      wing.exposures.push_back(Record(counter, first.project.images[0].id, "left", 1, t1));
      wing.exposures.push_back(Record(counter, first.project.images[1].id, "right", 2, t2));
      wing.projects.push_back(std::move(first));
      set.epochs.push_back(
          {id, fmt::format("oscillation, t = {:.3f} s", t1), id + "/project.yaml", {}, counter});
    }
  }
  // The set is complete in memory too: it can be analysed without writing it.
  for (std::size_t k = 0; k < wing.projects.size(); ++k) {
    ShareControl(surveyed, s, wing.projects[k].project);
    set.epochs[k].project = wing.projects[k].project;
  }
  set.exposures = wing.exposures;
  return wing;
}

void WriteSimulatedWing(const SimulatedWing& wing, const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError("cannot create the output directory: " + error.message(),
                     {directory.string(), 0, 0, ""});
  }
  for (std::size_t k = 0; k < wing.projects.size(); ++k) {
    sim::WriteSimulatedProject(wing.projects[k], directory / wing.set.epochs[k].id);
  }
  if (!wing.exposures.empty()) {
    const std::filesystem::path log = directory / wing.set.exposure_log_path;
    std::filesystem::remove(log, error);
    capture::ExposureLog writer = capture::ExposureLog::Open(log.string());
    for (const capture::ExposureRecord& record : wing.exposures) writer.Append(record);
  }
  WriteEpochSet(wing.set, directory / "epochs.yaml");
}

}  // namespace rtcal::deflection
