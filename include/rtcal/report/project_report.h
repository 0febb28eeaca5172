#pragma once

/// \file
/// The outputs of `rtcal_ba PROJECT`: everything a calibration run produced, written into one
/// output directory, atomically as a whole.
///
/// | file | content |
/// |---|---|
/// | `results.json` | everything, SI units, schema `rtcal.results/1` (docs/results-format.md) |
/// | `points.csv` | the adjusted points with standard errors and error ellipsoids, output unit |
/// | `images.csv` | the adjusted orientations: projection centre with σ, quaternion of cam_from_world, ω φ κ with σ (rtcal/camera/omega_phi_kappa.h) |
/// | `report.md`, `report.html` | the tables an antenna engineer asks for (HTML self-contained) |
/// | `residuals.csv` | every image residual (x, y in mm, v in µm, w), one row per image point |
/// | `residuals.svg` | image residual vectors per image, magnified, and the histogram of w; at most 12 images (the largest RMS w) and, past 500 points in one, cell means and the flagged residuals |
/// | `error-map.svg`, `error-map.png`, `deviations.csv` | the surface error map (surface stage only) |
/// | `panel-corrections.csv`, `panel-fits.csv`, `panel-map.svg` | adjuster settings, panel fits and their map, when the surface section has `panels` (rtcal/report/panel_files.h, docs/panels.md) |
/// | `cameras/<camera id>.yaml` | each self-calibrated camera's adjusted calibration, an rtcal-camera file (rtcal/camera/camera_calibration.h): the project's camera file with the adjusted model, status calibrated for the interior orientation and the distortion where a parameter of theirs was free; the id made a safe file name |
/// | `points.ply`, `cameras.ply` | export `ply` (default): points and projection centres with σ and covariance as PLY vertex properties, metres |
/// | `points-vstars-<unit>.txt` | export `vstars` (default): `label X Y Z σX σY σZ` per line, output unit |
/// | `colmap/cameras.txt`, `images.txt`, `points3D.txt` | export `colmap`: the COLMAP text model (rtcal/io/colmap_project.h) |
///
/// The exports are those of `io::Project::exports` (the project's `output.exports`).
///
///     CheckOutputDirectory(project.output_directory,                   // before any work
///                          {force, io::ProjectInputFiles(project)});
///     const pipeline::ProjectRun run = pipeline::RunProject(project, reporter);
///     report::ReportOptions options;
///     options.force = force;
///     auto written = report::WriteProjectReport(project, run, project.output_directory, options);
///
/// `project` is the project given to RunProject; where the run measured photographs, the report
/// reads the project the stages ran on (`ProjectRun::StagesProject`).
///
/// Atomicity. The directory is written whole by `rtcal::WriteOutputDirectory`
/// (rtcal/core/output_directory.h): into a fresh sibling, then moved into place in one rename or
/// exchange; a failure at any point leaves an earlier `dir` exactly as it was. It may not be,
/// hold or lie above any of the project's input files (`io::ProjectInputFiles`), `force` or not.
///
/// Units and frames. `results.json` is SI (metres, radians, seconds, hertz) in the project's
/// site (world) frame, right-handed. `points.csv`, the report and the pictures use
/// `ReportOptions::output_unit` for lengths. Standard errors are a priori (σ0 = 1, what the
/// stated observation sigmas predict) unless `ReportOptions::aposteriori_sigmas` asks for them
/// scaled by the estimated σ0.
///
/// Nothing here prints or exits; failures are `rtcal::Error` subclasses naming the file.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/pipeline/run_project.h"

namespace rtcal::report {

/// The schema name written into results.json.
inline constexpr const char* kResultsSchema = "rtcal.results/1";

struct ReportOptions {
  /// Replace an existing, non-empty output directory.
  bool force = false;
  /// Length unit of points.csv, the report tables and the pictures; empty: the project's
  /// `output_unit`. results.json is always in metres.
  std::optional<LengthUnit> output_unit;
  /// Title of the report; empty: the project's name.
  std::string title;
  /// Scale every standard error, covariance and error ellipsoid by the estimated σ0 (σ0² for
  /// covariances; correlations are unchanged): the a-posteriori figures, as is customary when
  /// the χ² test rejects the a-priori sigmas.
  bool aposteriori_sigmas = false;
};

/// Writes the files listed in the file comment into `dir` (its parent is created when missing).
/// Returns the paths written, inside `dir`. Throws `InputError` naming `dir` when it is occupied
/// and `options.force` is false or when it holds an input; `OutputError` naming the path when a
/// file or directory cannot be written or moved; the errors of the surface error map (`GeometryError`, `InvalidArgumentError`,
/// `SolveError`) when the surface stage's map cannot be computed; `InvalidArgumentError` when the
/// run is inconsistent (a residual indexing a missing observation). After any throw an earlier
/// `dir` is unchanged and no temporary directory is left.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteProjectReport(
    const io::Project& project, const pipeline::ProjectRun& run, const std::filesystem::path& dir,
    const ReportOptions& options = {});

/// The results.json document (schema `rtcal.results/1`, docs/results-format.md).
RTCAL_EXPORT std::string ProjectResultsJson(const io::Project& project,
                                            const pipeline::ProjectRun& run,
                                            const ReportOptions& options = {});

/// The points.csv text: `#` comment lines (frame, handedness, unit, sigma scale), a header
/// `id,x_<u>,y_<u>,z_<u>,sx_<u>,sy_<u>,sz_<u>,a_<u>,b_<u>,c_<u>,images,role`, then one row per
/// adjusted point in the result's order; sigma columns empty where there is no covariance.
RTCAL_EXPORT std::string PointsCsv(const io::Project& project, const pipeline::ProjectRun& run,
                                   const ReportOptions& options = {});

/// The residuals.csv text: `#` comment lines (frame, units, the w-test's critical value), a header
/// `image,point,x_mm,y_mm,vx_um,vy_um,wx,wy`, then one row per image point of the network in its
/// order (residual = adjusted − measured).
RTCAL_EXPORT std::string ResidualsCsv(const io::Project& project, const pipeline::ProjectRun& run,
                                      const ReportOptions& options = {});

}  // namespace rtcal::report
