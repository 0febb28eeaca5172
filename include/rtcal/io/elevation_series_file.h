#pragma once

/// \file
/// The elevation-series file that `rtcal_ba elevation SERIES.yaml` runs (YAML, schema version 1):
/// surveys of one reflector at several elevation angles, each a surface job (surface_job.h) or a
/// project with a `surface` section (project.h), for the analysis of
/// rtcal/surface/elevation_series.h. docs/elevation-series.md describes it with an example.
///
/// ```yaml
/// rtcal_elevation_series: 1                   # schema version (required)
/// name: 12 m antenna, gravity campaign        # free text (default: the file's stem)
/// rigging_elevation: {value: 45, unit: deg}   # ε_r, deg or rad, 0 … 90° (default 45°)
/// model: auto                                 # auto | homologous | linear | constant
/// reference: E45                              # survey whose axes are the reference axes
///                                             # (default: the one nearest ε_r)
/// output: {directory: elevation}              # relative to this file (default "elevation");
///                                             # --output overrides
/// surveys:                                    # every survey in one antenna-fixed frame
///   - {id: E15, elevation: {value: 15, unit: deg}, surface: E15/surface.yaml}
///   - {id: E45, elevation: {value: 45, unit: deg}, project: E45/project.yaml}
/// ```
///
/// Each survey gives exactly one of `surface` and `project`; paths are relative to the series
/// file. A survey's id defaults to "E" and its elevation in degrees ("E30", "E22.5"). Angles are
/// converted to radians here, at the io boundary.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/surface/elevation_series.h"

namespace rtcal::io {

/// The schema version `ReadElevationSeriesFile` reads.
inline constexpr int kElevationSeriesSchemaVersion = 1;

struct ElevationSeriesEntry {
  std::string id;
  double elevation_rad = 0.0;
  /// The surface job (`surface:`), read; its points are read when the survey is run.
  std::optional<SurfaceJob> surface_job;
  /// The project (`project:`), read; it has a surface section.
  std::optional<Project> project;
  std::filesystem::path path;  ///< Of the job or project file, resolved.
};

struct ElevationSeriesFile {
  std::filesystem::path path;  ///< Of the series file.
  std::string name;
  surface::ElevationSeriesOptions options;
  std::filesystem::path output_directory;  ///< Resolved against the series file's directory.
  std::vector<ElevationSeriesEntry> surveys;
};

/// Reads and validates a series file and the jobs and projects it names. Throws `InputError`
/// naming the file, line and field for YAML syntax errors, missing, unknown or mistyped fields,
/// angles without a known unit (deg, rad) or outside 0 … 90°, a survey with neither or both of
/// `surface` and `project`, duplicate ids, an unknown reference, a project without a `surface`
/// section, an empty survey list; and what `ReadSurfaceJob` and `ReadProject` throw for the files
/// they read.
RTCAL_EXPORT ElevationSeriesFile ReadElevationSeriesFile(const std::filesystem::path& path);

/// Every file the series reads: the series file, the jobs and their points files, the projects
/// and what they name (what a run may not write over, `OutputPolicy::inputs`).
RTCAL_EXPORT std::vector<std::filesystem::path> ElevationSeriesInputFiles(
    const ElevationSeriesFile& series);

}  // namespace rtcal::io
