#pragma once

/// \file
/// The surface-analysis job file that `rtcal_ba surface JOB.yaml` runs (YAML, schema version 1).
///
/// ```yaml
/// rtcal_surface: 1                      # schema version (required)
/// name: Ohio State 40-ft reflector      # free text
/// points:
///   file: table2_model_coordinates.tsv  # CSV/TSV (see points_file.h), relative to this file
///   unit: mm                            # needed only when the columns carry no unit suffix
///   scale: 60                           # model scale 1:60 (default 1)
///   handedness: left                    # of the file's frame (default right); left: y negated
///   # columns: [id, x, y, z]            # a file without a header row: its columns, in order
/// design:                               # the designed paraboloid, one of:
///   focal_length: {value: 18, unit: ft} #   f, or
///   # k: {value: 72, unit: ft}          #   x² + y² = k z, k = 4f
/// construction_axes:                    # Ockert's reference axes A (optional)
///   kind: given                         # given | rim | none
///   vertex: [200, 200, 166.70]          # kind given: in the points file's unit and frame
///   rim_points: ["1", "2", …]           # kind rim: ids of rim points
///   estimate_vertex_height: true        # default true
/// best_fit:                             # the paraboloid-constrained fit (axes B)
///   focal_length: free                  # free | design
///   fix_tilts: false
///   fix_lateral_shift: false
///   residual: normal                    # normal | axial
///   use_point_covariances: true
///   weight_by_taper: false              # weight the fit by the taper below too
/// general_quadric: true                 # also fit and classify the general quadric
/// paper_mode: true                      # also run the 1959 computation on the file's numbers
/// snooping_alpha: 0.001                 # significance (of each test by default); 0 = off
/// snooping_level: test                  # test | family: α for each point's test, or for all
///                                       # of a round's together (Šidák; core/significance.h)
/// taper: {edge_db: 10, exponent: 2}     # illumination taper of the weighted RMS figures
/// focal_zones: 4
/// ruze_frequencies: {values: [1.4, 5, 10], unit: GHz}   # GHz or Hz
/// reference:                            # a published focal length to compare with (optional)
///   focal_length: {value: 17.70, unit: ft}
///   sigma: {value: 0.02, unit: ft}      # optional
///   source: "Ockert (1959)"
/// error_map: {interval: {value: 10, unit: mm}, axes: construction}  # construction | best_fit
/// panels: {layout: panels.yaml, thread_pitch: {value: 1, unit: mm}, bending: false,
///          reference: best_fit}     # panel settings (docs/panels.md); layout relative to here
/// output:
///   directory: results                  # relative to this file; --output overrides
///   unit: mm                            # of the CSV and the error-map labels
/// ```
///
/// Lengths are always given with their unit; the job is converted to SI here, at the io boundary.

#include <filesystem>
#include <optional>
#include <string>

#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/io/points_file.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::io {

struct SurfaceJob {
  std::filesystem::path path;  ///< Of the job file.
  std::string name;
  std::filesystem::path points_file;  ///< Resolved against the job file's directory.
  PointsFileOptions points_options;
  /// Given construction-axes vertex in the points file's unit and frame (converted with the points,
  /// by `ToRightHandedMetres`, once the file's unit is known).
  std::optional<Eigen::Vector3d> given_vertex_in_file;
  surface::SurfaceAnalysisOptions analysis;
  bool paper_mode = false;
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;
  std::filesystem::path output_directory;  ///< Resolved against the job file's directory.
  LengthUnit output_unit = LengthUnit::kMillimetres;
};

/// Reads and validates a job file. Throws `InputError` naming the file, line and field for YAML
/// syntax errors, missing or unknown fields, wrong types, unknown units and impossible values.
RTCAL_EXPORT SurfaceJob ReadSurfaceJob(const std::filesystem::path& path);

/// A job's points, read: the table as written and the points in metres, right-handed.
struct SurfaceJobPoints {
  PointsTable table;
  MeasuredPoints points;
};

/// Reads `job`'s points file and puts a given construction-axes vertex into `job.analysis` in the
/// points' frame (it needs the file's unit). Throws what `ReadPointsTable` throws.
RTCAL_EXPORT SurfaceJobPoints ReadSurfaceJobPoints(SurfaceJob& job);

}  // namespace rtcal::io
