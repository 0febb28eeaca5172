#pragma once

/// \file
/// The simulated range: a scenario (`rtcal_range_scenario: 1`, YAML) of stations a few km apart,
/// a target on a drag-free ballistic path and a second instrument with a known bias and noise,
/// turned into a range job (range_file.h) with its truth, in memory or as files.
///
///     auto scenario = rtcal::range::ReadRangeScenario("calib/range.yaml");
///     auto simulated = rtcal::range::SimulateRange(scenario, scenario.seed);
///     rtcal::range::WriteSimulatedRange(scenario, simulated, "calib/range");   // range.yaml, …
///
/// What is drawn per seed: every reading's and image point's noise, each theodolite's azimuth
/// zero, level (tilt) and survey error, each camera's control-point image noise (so its
/// resection differs), and the instrument's noise; its bias is the scenario's, fixed.
/// Frames: the site frame of range_session.h; gravity along −up (flat-Earth trajectory, adequate
/// over the few km and tens of seconds simulated).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/export.h"
#include "rtcal/range/range_file.h"

namespace rtcal::range {

/// Bounds ReadRangeScenario holds a scenario to, so that a mistyped rate or count is refused at
/// its field rather than simulating for hours (or overflowing a sample index): samples per station,
/// instrument or truth track over the target's duration (from the first sample's time offset), and
/// control points per camera, and the target's flight (whose nanosecond time tags must stay far
/// inside 64 bits).
inline constexpr double kMaxSimulatedSamples = 1'000'000;
inline constexpr double kMaxSimulatedDurationS = 1'000'000;
inline constexpr int kMaxSimulatedControlPoints = 10'000;

/// One station of a scenario.
struct SimulatedStation {
  std::string id;
  bool camera = false;
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();  ///< True position, metres.
  /// How the range file gives the position: "geodetic", "utm" or "ecef".
  std::string position_system = "geodetic";
  double rate_hz = 20.0;       ///< Samples per second.
  double time_offset_s = 0.0;  ///< First sample's time (non-simultaneous stations: ≠ 0).
  // Theodolite stations.
  double sigma_rad = 0.0;  ///< Azimuth and elevation reading noise.
  double azimuth_zero_sigma_rad = 0.0;
  double level_sigma_rad = 0.0;
  double position_sigma_m = 0.0;
  // Camera stations.
  std::string camera_file;  ///< As the range file names it (relative to the output directory).
  camera::CameraCalibration calibration;  ///< Digital.
  double image_sigma_px = 0.3;
  int control_points = 8;
  double control_min_distance_m = 400.0;
  double control_max_distance_m = 1500.0;
  bool exposure_log = false;  ///< Time tags through a capture exposure log rather than a column.
};

/// The instrument under evaluation: a tracking radar giving azimuth, elevation and range.
struct SimulatedInstrument {
  std::string id = "radar";
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();
  double rate_hz = 10.0;
  double time_offset_s = 0.0;
  Eigen::Vector3d sigma = Eigen::Vector3d::Ones();  ///< rad, rad, m; > 0.
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();   ///< rad, rad, m: the known answer.
};

struct RangeScenario {
  std::string source;
  std::uint64_t seed = 1;
  geo::Geodetic site_origin;
  Eigen::Vector3d start_in_site = Eigen::Vector3d::Zero();   ///< Target at t = 0, metres.
  Eigen::Vector3d start_velocity = Eigen::Vector3d::Zero();  ///< m/s.
  double duration_s = 30.0;
  double gravity_m_s2 = 9.80665;
  double truth_rate_hz = 100.0;
  std::vector<SimulatedStation> stations;
  std::optional<SimulatedInstrument> instrument;
  TrackOptions track;
  SmoothingOptions smoothing;
};

/// Reads a scenario; camera files are relative to it. Throws `InputError` (file, line, field).
RTCAL_EXPORT RangeScenario ReadRangeScenario(const std::filesystem::path& path);

/// The true target position (site frame, metres) at `time_s`.
RTCAL_EXPORT Eigen::Vector3d TruePosition(const RangeScenario& scenario, double time_s);

struct SimulatedRange {
  RangeJob job;  ///< With its truth; its exposure times as columns (see WriteSimulatedRange).
  /// Per camera station of the job: the exposure log's clock reading of t = 0, ns.
  std::int64_t exposure_clock_origin_ns = 1'000'000'000'000;
};

/// Simulates the scenario with `seed`. Throws `InvalidArgumentError` for a scenario that leaves
/// the target outside a camera's view at every epoch, a station inside the target's path, or a
/// rate past `kMaxSimulatedSamples` (a scenario built in memory, which the reader would refuse).
RTCAL_EXPORT SimulatedRange SimulateRange(const RangeScenario& scenario, std::uint64_t seed);

/// Writes `simulated` into `directory`: range.yaml, one observation table per station
/// (<id>.csv), control tables (<id>-control.csv), exposure logs (<id>-exposures.tsv, for the
/// stations that use one; replaced, not appended), the instrument's track and truth.csv, every
/// file atomically. Returns the paths written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteSimulatedRange(
    const RangeScenario& scenario, const SimulatedRange& simulated,
    const std::filesystem::path& directory);

}  // namespace rtcal::range
