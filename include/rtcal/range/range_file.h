#pragma once

/// \file
/// The range file (`rtcal_range: 1`, YAML) and the batch run of `rtcal_ba range`: read the
/// stations, their observations and the instruments to evaluate, triangulate, smooth, evaluate,
/// and write the report. The schema, units and frames are in docs/range.md; in short:
///
///     rtcal_range: 1
///     units: {length: m, angle: deg, time: s}      # the only units; stated so no one guesses
///     frame: east-north-up                          # the site frame at `site`, right-handed
///     site: {latitude_deg: 32.5, longitude_deg: -106.4, height_m: 1250}
///     stations:
///       - {id: T1, kind: theodolite, position: {...}, observations: T1.csv, ...}
///       - {id: C1, kind: camera, camera: ../cameras/x.yaml, control: C1-control.csv, ...}
///     instruments:
///       - {id: radar, measurement: azimuth-elevation-range, site: {...}, observations: ...}
///     track: {epoch_station: T1}
///     smoothing: {model: constant-acceleration, process_noise: 1.0}
///     truth: truth.csv                              # optional (simulations)
///
/// Paths are relative to the range file. Everything is converted to SI on reading.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/geo/geodetic.h"
#include "rtcal/orient/resection.h"
#include "rtcal/range/range_session.h"

namespace rtcal::range {

/// A camera station as a file gives it: the station (without orientation) and its control.
struct CameraStationInput {
  CameraStation station;
  std::vector<orient::ResectionPoint> control;  ///< Site frame; at least 4.
};

/// The true trajectory of a simulated range (site frame).
struct TruthSample {
  double time_s = 0.0;
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_in_site = Eigen::Vector3d::Zero();
};

/// Everything a range file says.
struct RangeJob {
  std::string source;  ///< The file.
  geo::Geodetic site_origin;
  std::vector<TheodoliteStation> theodolites;
  std::vector<CameraStationInput> cameras;
  std::vector<InstrumentTrack> instruments;
  TrackOptions track;
  bool smooth = true;
  SmoothingOptions smoothing;
  EvaluationOptions evaluation;
  std::vector<TruthSample> truth;  ///< Empty unless the file names a truth table.
};

/// Reads a range file and the tables, camera files and exposure logs it names. Throws
/// `InputError` (file, line, field) for anything missing, malformed or out of range.
RTCAL_EXPORT RangeJob ReadRangeFile(const std::filesystem::path& path);

/// The session of a job: its stations added, cameras resected from their control (the
/// resections returned in `resections` when not null, in the job's camera order).
RTCAL_EXPORT RangeSession MakeSession(const RangeJob& job,
                                      std::vector<orient::ResectionResult>* resections = nullptr);

/// Errors of a track against the truth.
struct TruthComparison {
  int epochs = 0;
  double rms_error_m = 0.0;      ///< Per coordinate.
  double rms_predicted_m = 0.0;  ///< √(mean trace C / 3).
  double ratio = 0.0;            ///< rms_error_m / rms_predicted_m.
  /// Mean of the squared Mahalanobis distances eᵀC⁻¹e / 3 (1 for a consistent covariance).
  double mean_normalised_square = 0.0;
};

/// Compares a track with the truth, interpolated to its epochs (cubic through the four nearest
/// truth samples). Throws `InvalidArgumentError` for a truth of fewer than 4 samples or no track
/// epoch inside it.
RTCAL_EXPORT TruthComparison CompareWithTruth(const Track& track,
                                              const std::vector<TruthSample>& truth);

/// What `RunRangeJob` computed.
struct RangeRun {
  std::vector<StationInfo> stations;
  std::vector<orient::ResectionResult> resections;  ///< Per camera station, in the job's order.
  Track track;
  std::optional<SmoothedTrack> smoothed;
  std::vector<Evaluation> evaluations;  ///< Per instrument (against the smoothed track if any).
  RelativePrecision precision;
  std::optional<RelativePrecision> smoothed_precision;
  std::optional<TruthComparison> truth;           ///< When the job has a truth.
  std::optional<TruthComparison> smoothed_truth;  ///< When the job has a truth and smooths.
};

/// Triangulates, smooths and evaluates a job. Progress: stage "range", one step per phase.
/// Throws what the session throws.
RTCAL_EXPORT RangeRun RunRangeJob(const RangeJob& job, const Reporter& reporter = {});

/// Writes the report into `directory` (created if missing), every file atomically: report.md,
/// track.csv (per epoch: site ENU, WGS84, covariance, smoothed position and velocity),
/// evaluation-<instrument>.csv, errors-<instrument>.svg (errors against time with ±σ bands),
/// plan.svg (the stations and the track seen from above). Returns the paths written. Throws
/// `InputError` when a file cannot be written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteRangeReport(
    const RangeJob& job, const RangeRun& run, const std::filesystem::path& directory);

}  // namespace rtcal::range
