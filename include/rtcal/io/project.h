#pragma once

/// \file
/// The calibration project that `rtcal_ba PROJECT` runs: a YAML file (schema `rtcal_project: 1`)
/// and the CSV/TSV measurement files beside it. Everything a calibration needs is stated here:
/// cameras, images and their measurements, control, distances, the adjustment options and the
/// surface analysis. The schema with every field is in docs/project-format.md.
///
/// ```yaml
/// rtcal_project: 1                      # schema version (required)
/// name: Ohio State 40-ft reflector      # free text (required)
/// description: "…"                      # optional
/// frame: {handedness: right, unit: m}   # of every coordinate in this file and the control file
/// site:                                 # optional: the site frame's WGS84 origin (geodetic control)
///   origin: {latitude_deg: 40.0, longitude_deg: -83.0, height_m: 250.0}
/// cameras:
///   - id: p30
///     calibration: ../../cameras/wild-p30.yaml   # relative to this file
///     self_calibration: [c, x0, y0]              # free interior parameters (default none)
///   - id: right                         # or a camera of a rig file (rtcal/io/rig_file.h): its
///     rig: ../stereo/rig.yaml           # calibration file is the rig's; rig_camera names it in
///     rig_camera: right                 # the rig (default: the id). The relative pose is kept
///                                       # (`ProjectCamera::rig`), not imposed on the images
/// targets: ../targets/board-9x6.yaml     # optional: the target definition (targets/target_field.h)
/// images:
///   - id: photo1                        # a photograph instead of measurements: its targets are
///     camera: ff                        # detected (digital cameras, pixels; `targets` needed);
///     image: photos/IMG_0001.tif        # sigma optional (default: each point's own estimate)
///   - id: left
///     camera: p30
///     measurements: left.csv            # point, x_mm, y_mm [, sigma_mm]   (or _px for pixels)
///     frame: comparator                 # comparator | image | pixels
///     fiducials: left-fiducials.csv     # comparator only: fiducial, x_mm, y_mm
///     fiducial_transform: auto          # auto | similarity | affine | projective
///     sigma: {value: 0.002, unit: mm}   # per coordinate, rows without a sigma (px: unit px)
/// control:                              # optional
///   file: control.csv                   # point, x_m, y_m, z_m, sx_m, sy_m, sz_m [, role]
///   frame: site                         # site (this file's frame) | geodetic
///   # columns: [point, x, y, z]         # a file without a header row: its columns, in order
///   # unit: mm                          # of length columns named without a unit suffix
/// distances:                            # optional
///   - {from: pin1, to: pin2, distance: {value: 9.144, unit: m}, sigma: {value: 1, unit: mm}}
/// adjustment:
///   datum: control                      # control | minimal_constraints | free_network
///   fixed_coordinates: [{point: C, axis: x}]   # minimal_constraints
///   inner_constraint_points: [...]      # free_network (default all points)
///   robust_loss: {kind: none, scale: 3} # none | huber | cauchy; scale in sigmas
///   data_snooping: {alpha: 0.001, power: 0.8}  # or false
///   variance_components: false
///   chi_square_alpha: 0.01
///   max_iterations: 100
/// surface:                              # optional: the reflector analysis of the adjusted points
///   exclude_points: [F1, F2]            # adjusted points not on the reflector
///   reference: {focal_length: {value: 17.70, unit: ft}, sigma: {value: 0.02, unit: ft},
///               source: "Ockert (1959)"}  # compared with the fit, never used by it
///   design: {focal_length: {value: 18, unit: ft}}   # the keys of a surface job (surface_job.h),
///   construction_axes: {kind: rim, rim_points: [R1, R2, …]}   # without points and output
///   …
/// output: {directory: results, unit: mm, exports: [ply, vstars]}   # exports: also colmap
/// ```
///
/// ## Measurement files
/// One header row naming the columns, then one row per point; `#` starts a comment line; columns
/// separated by tabs, commas or spaces. Units are column suffixes: `x_mm`, `y_um`, `x_px`.
///   - image measurements: `point`, `x_<u>`, `y_<u>`, optional `sigma_<u>` (per coordinate);
///     `<u>` is a length unit for comparator and image frames, `px` for pixels;
///   - fiducials: `fiducial`, `x_<u>`, `y_<u>`;
///   - control: `point`, `x_<u>`, `y_<u>`, `z_<u>` (or `latitude_deg`, `longitude_deg`,
///     `height_<u>` for geodetic control), `sx_<u>`, `sy_<u>`, `sz_<u>` (0 or `fixed`: held,
///     `free` or empty: not observed; geodetic sigmas are east, north, up), optional `role`
///     (`control` or `check`).
///
/// Everything is converted to SI and right-handed site coordinates on reading; a left-handed
/// `frame` negates y. Errors throw `InputError` naming the file, line and field.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/options.h"
#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/interior_orientation.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/geo/geodetic.h"
#include "rtcal/io/points_file.h"
#include "rtcal/io/rig_file.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/surface/surface_analysis.h"
#include "rtcal/targets/target_field.h"

namespace rtcal::io {

/// The schema version this library reads and writes.
inline constexpr int kProjectSchemaVersion = 1;

/// How an image's measured coordinates are given.
enum class MeasurementFrame {
  kComparator,  ///< Plate comparator coordinates; reduced to the image frame by the fiducials.
  kImage,       ///< Already in the image frame (conventions.h), e.g. after interior orientation.
  kPixels,      ///< Pixel coordinates of a digital camera (conventions.h).
};

/// "comparator", "image" or "pixels".
RTCAL_EXPORT const char* MeasurementFrameName(MeasurementFrame frame) noexcept;

/// The project file's word for a datum: "control", "minimal_constraints" or "free_network".
RTCAL_EXPORT const char* DatumKeyword(adjust::DatumKind kind) noexcept;

/// One measured image point as read.
struct ImagePointRecord {
  std::string point_id;
  /// Metres in the comparator or image frame; pixels for `MeasurementFrame::kPixels`.
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  /// Per-coordinate sigma of this row (metres, or pixels); empty: the image's default.
  std::optional<double> sigma;
  int line = 0;  ///< 1-based line in the measurement file; 0 when not read from a file.
};

/// Where a project camera taken from a rig file came from.
struct ProjectRigCamera {
  std::filesystem::path path;  ///< The rig file, absolute once read.
  RigCamera camera;            ///< The camera's entry: calibration file, cam_from_ref, covariance.
  std::string reference;       ///< The rig's reference camera.
};

struct ProjectCamera {
  std::string id;
  std::filesystem::path calibration_path;  ///< Absolute once read (see `WriteProject`).
  camera::CameraCalibration calibration;
  std::vector<camera::CollinearityModel::Parameter> self_calibration;
  /// Set for a camera taken from a rig file (`rig:`): the file, the camera's entry (its pose
  /// relative to the rig's reference camera with the covariance) and the reference's id. The
  /// adjustment does not impose the relative pose (adjust::Network has no rig constraint);
  /// `WriteProject` writes the camera by its calibration file.
  std::optional<ProjectRigCamera> rig = std::nullopt;
};

struct ProjectImage {
  std::string id;
  std::string camera_id;
  MeasurementFrame frame = MeasurementFrame::kImage;
  std::filesystem::path measurements_path;  ///< Absolute once read (see `WriteProject`).
  std::vector<ImagePointRecord> points;
  /// Comparator frame only: the fiducial marks as measured on this plate, metres.
  std::filesystem::path fiducials_path;
  std::vector<camera::FiducialObservation> fiducials;
  camera::FiducialTransform fiducial_transform = camera::FiducialTransform::kAuto;
  /// Default per-coordinate sigma, metres (pixels for kPixels); > 0. For a photograph (below)
  /// 0 when not given: each detected point then has its own estimated sigma.
  double sigma = 0.0;
  /// A photograph whose targets are detected (instead of `measurements_path`, which is then
  /// empty); absolute once read. `points` stay empty until pipeline::RunProject detects them.
  std::filesystem::path image_path;
};

/// A control or check point with the line it came from.
struct ProjectControlPoint {
  adjust::ControlPoint control;  ///< Site frame, metres; per-axis sigmas as in network.h.
  int line = 0;
};

/// The surface analysis of the adjusted points.
struct ProjectSurface {
  surface::SurfaceAnalysisOptions
      analysis;  ///< A given construction-axes vertex is in the site frame.
  /// Adjusted points that are not on the reflector (foreground control, stations, …).
  std::vector<std::string> exclude_points;
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;
};

/// What `rtcal_ba PROJECT` writes beside its report for other programs (`output.exports`; the
/// files are listed in rtcal/report/project_report.h).
struct ProjectExports {
  bool colmap = false;  ///< `colmap/`: the COLMAP text model (rtcal/io/colmap_project.h).
  bool ply = true;      ///< points.ply and cameras.ply with standard errors and covariances.
  bool vstars = true;   ///< points-vstars-<unit>.txt: label X Y Z σX σY σZ (V-STARS' layout).

  /// The names the project file and `--export` use, in this order.
  static constexpr const char* kNames[] = {"colmap", "ply", "vstars"};
  /// The flag of the export called `name`; null for a name that is none of `kNames`.
  bool* Named(const std::string& name) {
    return name == "colmap" ? &colmap : name == "ply" ? &ply : name == "vstars" ? &vstars : nullptr;
  }
  bool operator==(const ProjectExports& o) const {
    return colmap == o.colmap && ply == o.ply && vstars == o.vstars;
  }
  bool operator!=(const ProjectExports& o) const { return !(*this == o); }
};

struct Project {
  std::filesystem::path path;  ///< Of the project file.
  std::string name;
  std::string description;
  /// Of the coordinates in the project and control files (written back the same way).
  Handedness handedness = Handedness::kRight;
  LengthUnit unit = LengthUnit::kMetres;
  std::optional<geo::Geodetic> site_origin;  ///< The site frame's WGS84 origin, when given.
  std::vector<ProjectCamera> cameras;
  std::vector<ProjectImage> images;
  /// The target definition the photographs are measured against (empty: none); absolute once
  /// read. Its known coordinates join the control (in the site frame, sigma as the file says).
  std::filesystem::path targets_path;
  std::optional<targets::TargetField> targets;
  std::filesystem::path control_path;  ///< Empty: no control file.
  bool control_geodetic = false;       ///< The control file gives WGS84 latitude/longitude/height.
  std::vector<ProjectControlPoint> control;
  std::vector<adjust::DistanceObservation> distances;
  adjust::AdjustmentOptions adjustment;
  std::optional<ProjectSurface> surface;
  std::filesystem::path output_directory;  ///< Absolute once read (see `WriteProject`).
  LengthUnit output_unit = LengthUnit::kMillimetres;
  ProjectExports exports;
};

/// Reads and validates a project and every file it names (cameras, measurements, control).
/// Throws `InputError` naming file, line and field for a missing or unreadable file, YAML or CSV
/// syntax, missing or unknown fields, wrong types or units, impossible values, duplicate ids and
/// references that do not resolve (an image's unknown camera, a distance to an unknown point).
/// Photographs are not read here (RunProject detects their targets), so with photographs the
/// checks that every point is measured often enough wait until the detection.
RTCAL_EXPORT Project ReadProject(const std::filesystem::path& path);

/// Every file `project` was read from or names as input: the project file, the camera
/// calibrations, the measurement, fiducial, photograph, target-field and control files (empty
/// paths left out). What a run may not write over (`rtcal::OutputPolicy::inputs`).
RTCAL_EXPORT std::vector<std::filesystem::path> ProjectInputFiles(const Project& project);

/// The `cameras` list of a project or a scenario: `{id, calibration, self_calibration}` each (or
/// `{id, rig, rig_camera, self_calibration}`, the calibration file the rig file's), the files
/// relative to `base` (held absolute when `base` is), loaded and validated.
/// Throws `InputError` for a repeated camera id or parameter and for a bad calibration file.
RTCAL_EXPORT std::vector<ProjectCamera> ReadCameraList(const Field& cameras,
                                                       const std::filesystem::path& base);

/// Writes `project` as `project_file` plus its measurement, fiducial and control files, each
/// atomically. Paths: absolute ones (what `ReadProject` holds) are stated relative to the project
/// file's directory; relative ones are taken as relative to that directory already; empty
/// measurement paths get `<image id>.csv`, `<image id>-fiducials.csv` and `control.csv`. Camera
/// calibration files are referenced, not copied. Coordinates are written in the project's
/// `unit` and `handedness`; image measurements in mm (comparator, image) or px.
/// `ReadProject(project_file)` gives back the same project to the printed precision.
RTCAL_EXPORT void WriteProject(const Project& project, const std::filesystem::path& project_file);

}  // namespace rtcal::io
