#pragma once

/// \file
/// An epoch set: the projects of one deflection measurement — a reference epoch and any number of
/// load epochs or time-series exposures — named by a small YAML file (schema `rtcal_epochs: 1`).
/// Each epoch is an ordinary project (`rtcal_project: 1`, rtcal/io/project.h) holding its own
/// image measurements; the cameras and the control (the scribed grid, with its sigmas) are the
/// same in every epoch, and object points keep their ids across epochs. Check points (control
/// file role `check`) are the height plugs whose measured heights are checked.
///
/// ```yaml
/// rtcal_epochs: 1                       # schema version (required)
/// name: Wing section under load         # free text (required)
/// reference: ref                        # the epoch every other is compared with (required)
/// exposure_log: dynamic/exposures.tsv   # optional: capture::ExposureLog of the dynamic epochs
/// model:                                # optional: drawing and span of the report's plots
///   unit: in                            #   of outline and root (m, mm, um, ft, in)
///   outline: [[-5, -7], [5, -7], [5, 7], [-5, 7]]   # plan polygon x, y
///   span_axis: y                        #   x | y: along which the deflection curve is drawn
///   root: -7                            #   span coordinate of the clamped root
///   series_points: [W5-8, W3-8]         #   points the time series shows (default: the tip row)
/// analysis:                             # optional: how the epochs are tested
///   alpha: 0.05                         #   significance level of every test (default 0.05)
///   data_snooping: true                 #   screen each epoch for blunders (default true)
/// epochs:
///   - {id: ref, load: "no load", project: ref/project.yaml}
///   - {id: P1, load: "tip load 0.5 mm", project: P1/project.yaml}
///   - {id: T01, load: "oscillating", project: dynamic/T01/project.yaml, exposure: 1}
/// ```
///
/// `exposure` is the exposure counter in the log: its records (one per camera) give the epoch's
/// time and the simultaneity of its two exposures; their image ids must be the project's.
/// Paths are relative to the epoch file. Units inside: metres, seconds.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"

namespace rtcal::deflection {

/// The schema version `ReadEpochSet` reads and `WriteEpochSet` writes.
inline constexpr int kEpochSchemaVersion = 1;

struct Epoch {
  std::string id;
  std::string load;                    ///< Free text describing the load case.
  std::filesystem::path project_path;  ///< Absolute once read; relative to the epoch file to write.
  io::Project project;  ///< As read (`ReadEpochSet`); not written by `WriteEpochSet`.
  std::optional<std::int64_t> exposure;  ///< Counter in the exposure log (dynamic epochs).
};

/// How the epochs are tested (`analysis` of an epoch file or of a wing scenario).
struct AnalysisSettings {
  double alpha = 0.05;  ///< Significance level of every test of the analysis.
  /// Screen every epoch for blunders: when a standardised residual of its control-datum
  /// adjustment exceeds the family-wise critical value (Šidák: α0 = 1 − (1 − alpha)^(1/n) over
  /// its n observations), the epoch is adjusted again with data snooping at α0, and its free
  /// networks leave the removed observations out. A project that snoops itself keeps its own
  /// level. One blunder in a stereo pair otherwise passes as displacements: an error that is
  /// mostly x-parallax moves its point along the ray by decimetres while hardly raising σ0.
  /// False: the projects' own settings only.
  bool data_snooping = true;
};

/// The model's drawing and span, in the site frame (metres).
struct ModelGeometry {
  std::vector<Eigen::Vector2d> outline_m;  ///< Plan polygon; may be empty.
  int span_axis = 1;                       ///< 0: x, 1: y.
  double root_m = 0.0;                     ///< Span coordinate of the root.
  std::vector<std::string> series_points;  ///< Empty: the points farthest from the root.
  LengthUnit unit = LengthUnit::kInches;   ///< How the file states it (written back so).
};

struct RTCAL_EXPORT EpochSet {
  std::filesystem::path path;  ///< Of the epoch file.
  std::string name;
  std::string reference_id;
  std::filesystem::path exposure_log_path;         ///< Empty: none; absolute once read.
  std::vector<capture::ExposureRecord> exposures;  ///< As read from the log.
  ModelGeometry model;
  AnalysisSettings analysis;
  std::vector<Epoch> epochs;

  /// The epoch `id`; throws `InvalidArgumentError` when there is none.
  const Epoch& Find(const std::string& id) const;
};

/// Reads the epoch file, every project it names and the exposure log. Throws `InputError` naming
/// file, line and field for YAML syntax, a missing, unknown or mistyped field, duplicate epoch
/// ids, an unknown reference, an epoch with an exposure but no log, an exposure counter the log
/// does not hold or whose image ids are not the project's, and whatever `io::ReadProject` finds
/// in a project.
RTCAL_EXPORT EpochSet ReadEpochSet(const std::filesystem::path& path);

/// Writes the epoch file (not the projects), atomically. Paths as `Epoch::project_path` says.
RTCAL_EXPORT void WriteEpochSet(const EpochSet& set, const std::filesystem::path& path);

}  // namespace rtcal::deflection
