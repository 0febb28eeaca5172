#pragma once

/// \file
/// The simulated wing-deflection measurement (the seed's third system, after Sherby): a wing
/// section flush in a plywood board with a scribed grid (the control) and machined height plugs,
/// photographed by two plate cameras on a bar, in a reference epoch, load epochs with a known
/// cantilever bending and optionally a dynamic series with its exposure log. Every epoch is made
/// by `sim::SimulateProject` (a flat model, rtcal/sim/scenario.h) with its own noise; the grid's
/// measured coordinates are drawn once and shared by every epoch, as a surveyed grid is.
///
/// Scenario file (schema `rtcal_deflection_scenario: 1`; `unit` applies to every bare layout
/// number, lengths elsewhere carry their unit):
/// ```yaml
/// rtcal_deflection_scenario: 1
/// name: Wing section under load
/// seed: 1963
/// unit: in
/// camera: {id: santoni, calibration: ../cameras/santoni-100cm.yaml}
/// stations: {distance: {value: 5.2, unit: m}, elevation_deg: 80}   # two, convergent, on a bar
/// noise:
///   image_sigma: {value: 0.003, unit: mm}
///   fiducial_sigma: {value: 0.002, unit: mm}
///   plate_placement: {shift: {value: 2, unit: mm}, rotation_deg: 0.5}
/// wing: {chord: 10, span: 14, chord_targets: 5, span_targets: 7}   # root at y = −span/2
/// board: {half_width: 6, half_length: 8, grid: 1, control_every: 2,
///         sigma: {value: 0.001, unit: in}}          # grid intersections off the wing: control
/// plugs: [{id: H1, height: 0.250, at: [-5, -8]}]   # machined heights: check points
/// loads:                                            # the first is the reference epoch
///   - {id: ref, load: "no load", tip: {value: 0, unit: mm}}
///   - {id: P1, load: "tip 0.5 mm down", tip: {value: -0.5, unit: mm}}   # w along +z at the tip
/// dynamic:                                          # optional: a decaying oscillation
///   {samples: 8, interval_s: 0.02, frequency_hz: 6, damping_per_s: 2,
///    amplitude: {value: 1.5, unit: mm}, simultaneity: {bias_ms: 0.4, sigma_ms: 0.3}}
/// moved_control: [{epoch: P1, point: G1-1, offset: [0, 0, 0.3], unit: mm}]   # optional
/// analysis: {alpha: 0.05, data_snooping: true}     # optional: the epoch file's (epoch_set.h)
/// ```
///
/// Frame: right-handed metres, origin at the wing's centre on the board plane, x along the chord,
/// y along the span (root at −span/2), z up out of the board. Bending: the cantilever under a tip
/// load, w(s) = tip · s²(3L − s) / (2L³), s = y + L/2 the distance from the root, L the span.
/// Ids: wing targets `W<chord index>-<span index>` (span index 1 nearest the root), grid control
/// `G<column>-<row>` from −x, −y, the plugs as named.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/deflection/epoch_set.h"
#include "rtcal/export.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::deflection {

struct WingLoad {
  std::string id;
  std::string label;
  double tip_m = 0.0;  ///< Deflection of the tip along +z.
};

struct HeightPlug {
  std::string id;
  double height_m = 0.0;  ///< > 0.
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
};

/// A control point that truly moved in one epoch (its known coordinates do not say so).
struct MovedControl {
  std::string epoch_id;
  std::string point_id;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
};

struct DynamicSeries {
  int samples = 0;  ///< ≥ 2.
  double interval_s = 0.0;
  double frequency_hz = 0.0;
  double damping_per_s = 0.0;
  double amplitude_m = 0.0;           ///< Tip deflection at t = 0 along +z.
  double simultaneity_bias_s = 0.0;   ///< Mean of Δt = second camera − first.
  double simultaneity_sigma_s = 0.0;  ///< Its scatter.
};

struct WingScenario {
  std::filesystem::path path;
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  LengthUnit unit = LengthUnit::kInches;
  sim::ScenarioCamera camera;
  double distance_m = 0.0;
  double elevation_rad = 0.0;
  sim::NoiseSpec noise;
  double chord_m = 0.0;
  double span_m = 0.0;
  int chord_targets = 0;
  int span_targets = 0;
  double board_half_width_m = 0.0;
  double board_half_length_m = 0.0;
  double grid_m = 0.0;
  int control_every = 1;
  double control_sigma_m = 0.0;
  std::vector<HeightPlug> plugs;
  std::vector<WingLoad> loads;  ///< The first is the reference.
  std::optional<DynamicSeries> dynamic;
  std::vector<MovedControl> moved_control;
  AnalysisSettings analysis;  ///< Written into the epoch file.
};

/// The most samples a dynamic series may ask for (each simulates two photographs' projects).
inline constexpr int kMaxDynamicSamples = 10'000;

/// Reads and validates a scenario. Throws `InputError` naming file, line and field. The wing's
/// targets and the board's control grid are each held to `sim::kMaxPlannedTargets`, a dynamic
/// series to `kMaxDynamicSamples`.
RTCAL_EXPORT WingScenario ReadWingScenario(const std::filesystem::path& path);

/// The cantilever shape: deflection at span distance `s_m` from the root for tip deflection
/// `tip_m` over span `span_m`.
RTCAL_EXPORT double CantileverDeflection(double tip_m, double span_m, double s_m) noexcept;

struct SimulatedWing {
  /// The epoch set; project paths `<epoch id>/project.yaml` relative to the output directory.
  EpochSet set;
  std::vector<sim::SimulatedProject> projects;     ///< One per epoch, in the set's order.
  std::vector<capture::ExposureRecord> exposures;  ///< Of the dynamic epochs (empty: none).
};

/// Simulates every epoch. Epoch k uses seed `seed + k`; a dynamic epoch's two images come from
/// two simulations at the two cameras' instants (seeds `seed + 1000 + 2i` and `+ 1`), so that
/// the simultaneity offset moves the model between the two exposures; its truth is the first
/// camera's. Throws what `sim::SimulateProject` throws, and `InvalidArgumentError` for more wing
/// targets or control intersections than `ReadWingScenario` allows (a scenario built in memory).
RTCAL_EXPORT SimulatedWing SimulateWing(const WingScenario& scenario);

/// Writes `directory`/epochs.yaml, each epoch's project with its truth.json under
/// `directory`/<epoch id>/ (sim::WriteSimulatedProject), and the exposure log
/// `directory`/exposures.tsv (replaced, so that a rerun gives the same bytes).
RTCAL_EXPORT void WriteSimulatedWing(const SimulatedWing& wing,
                                     const std::filesystem::path& directory);

}  // namespace rtcal::deflection
