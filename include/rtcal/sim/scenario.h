#pragma once

/// \file
/// A simulation scenario: the reflector, its targets, the cameras and their stations, the noise,
/// the control and the blunders from which `sim::SimulateProject` (simulate.h) makes a calibration
/// project with known truth. YAML, schema `rtcal_scenario: 1`; every length carries its unit, as
/// in surface_job.h. Paths are relative to the scenario file.
///
/// ```yaml
/// rtcal_scenario: 1                     # schema version (required)
/// name: Ohio State 40-ft reflector      # free text (required)
/// description: "…"                      # optional
/// seed: 1959                            # of every random draw (std::mt19937_64), default 1
/// reflector:                            # the design paraboloid x² + y² = 4 f z, vertex at the origin
///   focal_length: {value: 18, unit: ft}
///   diameter: {value: 40, unit: ft}
///   deviations:                         # of the true surface from the design, along z (optional)
///     kind: table                       # none | table | random
///     file: table4_z_errors.tsv         # table: columns point, dz_<unit>; points not listed: 0
///     rms: {value: 2, unit: mm}         # random: a seeded Gaussian dz per target
/// targets:                              # one of three layouts
///   kind: file                          # rings | grid | file
///   rings:                              # rings: ids R1-01, R1-02, …, ring 1 first, target
///                                       # 01 on +x (R2, R4, …: half a step on)
///     - {radius: {value: 2, unit: m}, count: 8}   # at most 200,000 targets in all
///   spacing: {value: 1, unit: m}        # grid: ids G1, G2, … row by row from −y, inside
///                                       # the diameter; at most 250 spacings to the rim
///   file: table2_model_coordinates.tsv  # file: its x, y (z ignored); io::ReadPointsTable
///   unit: mm                            #   when the columns carry no unit suffix
///   scale: 60                           #   model 1:N → full scale (default 1)
///   handedness: left                    #   of the file's frame (default right)
///   axis: [200, 200]                    #   the file's x, y of the dish axis (default 0, 0)
///   centre_target: C                    # optional: one more target at the vertex
/// cameras:                              # calibration files (camera_calibration.h)
///   - {id: p30, calibration: ../cameras/wild-p30.yaml, self_calibration: [c, x0, y0, K1]}
/// stations:
///   kind: stereo_normal                 # stereo_normal | convergent
///   camera: p30
///   base: {value: 7, unit: m}           # stereo_normal: along world x, left image at −base/2
///   distance: {value: 25.5, unit: m}    # stereo_normal: projection centres above the vertex;
///                                       # convergent: from the aim point
///   images: 12                          # convergent: 2 … 10,000 stations on a ring, alternately
///                                       # rolled 90°
///   elevation_deg: 55                   # convergent: of the stations above the aperture plane
///   aim_height: {value: 0.8, unit: m}   # convergent: aim point on the axis (default: depth / 2)
/// noise:
///   image_sigma: {value: 0.0078, unit: mm}   # per image coordinate; unit px for digital cameras
///   fiducial_sigma: {value: 0.002, unit: mm} # plate cameras
///   noise_free: false                   # true: draw no noise at all (sigmas still stated)
///   plate_placement: {shift: {value: 5, unit: mm}, rotation_deg: 1.0}   # random, per plate
///   plate_deformation: {scale_difference: 2.0e-5, shear: 1.0e-5}        # affine, per plate (σ)
/// control:                              # the datum: DatumKind::kControl
///   rim_levelling: {points: auto, sigma: {value: 1, unit: mm}}  # auto: r ≥ 0.95 r_max; or ids
///   centre: C                           # x, y held fixed
///   azimuth: {point: "1", axis: x,      # one coordinate of a rim target held fixed; that
///             approximate: {value: 0.1, unit: m}}   # alone holds it at two rotations about
///                                       # the axis: its other coordinate, weighted this loosely
///                                       # (optional), says which one (and the start values)
///   chaining_pins: {from: "5", to: "13", sigma: {value: 1, unit: mm}}   # the taped scale
///   check_distances:                    # taped too, but only written to the truth
///     - {from: "57", to: "1", sigma: {value: 1, unit: mm}}
///   foreground:                         # 3-D control in front of the dish
///     sigma: {value: 1, unit: mm}
///     unit: m
///     points: [{id: F1, position: [0, -8, 0]}]
/// adjustment:
///   data_snooping: {alpha: 0.001}       # or false
/// blunders: {fraction: 0.02, size_sigmas: [10, 50]}   # of the image points; recorded in truth
/// surface:                              # optional: the project's surface analysis (project.h),
///   ruze_frequencies: {values: [1.42, 5, 10], unit: GHz}  # its keys but design (the
///   taper: {edge_db: 10, exponent: 2}   # reflector's) and exclude_points (the foreground);
///   error_map: {interval: {value: 10, unit: mm}, axes: construction}
///                                       # construction_axes default: rim, the levelled rim
/// ```
///
/// World frame of the simulation (and of the project it makes): right-handed metres, origin at
/// the design vertex, z along the axis towards the focus. Angles in radians inside.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/error.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::sim {

/// The schema version `ReadScenario` reads.
inline constexpr int kScenarioSchemaVersion = 1;

enum class DeviationKind {
  kNone,    ///< The true surface is the design.
  kTable,   ///< A dz per point id (`ReflectorSpec::table_dz_m`).
  kRandom,  ///< A seeded Gaussian dz per target, `ReflectorSpec::random_rms_m`.
};

struct ReflectorSpec {
  double focal_length_m = 0.0;  ///< Design f, > 0 (ignored when `flat`).
  /// A flat model instead of a reflector (deflection measurements, rtcal/deflection/): the design
  /// surface is the plane z = 0 and the deviations are the model's displacements along z. The
  /// project then has no surface analysis and the truth no best-fit focal length. Set in memory
  /// only (the scenario file describes reflectors).
  bool flat = false;
  double diameter_m = 0.0;  ///< > 0.
  DeviationKind deviations = DeviationKind::kNone;
  std::filesystem::path deviation_file;      ///< Where the table came from (kTable).
  std::map<std::string, double> table_dz_m;  ///< kTable: dz along +z, metres.
  double random_rms_m = 0.0;                 ///< kRandom.
};

/// A target position on the dish before its height is known: dish frame x, y, metres.
struct PlannedTarget {
  std::string id;
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
};

enum class TargetLayout { kRings, kGrid, kFile };

struct TargetRing {
  double radius_m = 0.0;  ///< ≥ 0.
  int count = 0;          ///< ≥ 1.
};

struct TargetSpec {
  TargetLayout layout = TargetLayout::kRings;
  std::vector<TargetRing> rings;  ///< kRings.
  double grid_spacing_m = 0.0;    ///< kGrid.
  std::filesystem::path file;     ///< kFile: where `file_targets` came from.
  /// kFile: the file's points converted to the dish frame (axis at the origin, right-handed, m).
  std::vector<PlannedTarget> file_targets;
  std::string centre_target;  ///< Non-empty: one more target at the vertex.
};

/// A camera of the scenario as the project it makes lists it: its calibration file (resolved
/// against the scenario's directory), the calibration and the parameters to self-calibrate.
using ScenarioCamera = io::ProjectCamera;

enum class StationLayout {
  /// The 1959 normal case: two stations at (∓base/2, 0, distance), both optical axes parallel to
  /// −z (looking down onto the dish), image x along the base.
  kStereoNormal,
  /// `images` stations on a ring around the aim point, alternately rolled by 90°.
  kConvergent,
};

struct StationSpec {
  StationLayout layout = StationLayout::kStereoNormal;
  std::string camera_id;
  double base_m = 0.0;                 ///< kStereoNormal, > 0.
  double distance_m = 0.0;             ///< > 0, see `StationLayout`.
  int images = 0;                      ///< kConvergent, ≥ 2.
  double elevation_rad = 0.0;          ///< kConvergent.
  std::optional<double> aim_height_m;  ///< kConvergent; default half the dish depth.
};

struct NoiseSpec {
  /// Per image coordinate: metres, or pixels when `image_sigma_in_pixels`. > 0.
  double image_sigma = 0.0;
  bool image_sigma_in_pixels = false;
  double fiducial_sigma_m = 0.0;    ///< Per fiducial coordinate, ≥ 0 (plate cameras).
  bool noise_free = false;          ///< Draw no noise (the stated sigmas remain in the project).
  double plate_shift_m = 0.0;       ///< σ of each shift component on the comparator.
  double plate_rotation_rad = 0.0;  ///< σ of the plate's rotation on the comparator.
  double plate_scale_difference = 0.0;  ///< σ of the plate's x/y scale difference.
  double plate_shear = 0.0;             ///< σ of the plate's shear.
};

/// A taped distance between two object points.
struct TapedDistance {
  std::string from;
  std::string to;
  double sigma_m = 0.0;  ///< > 0.
};

struct ForegroundPoint {
  std::string id;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< World frame.
};

struct ControlSpec {
  bool rim_auto = true;              ///< Rim = targets with r ≥ 0.95 × the largest r.
  std::vector<std::string> rim_ids;  ///< When not `rim_auto`.
  double rim_sigma_m = 0.0;          ///< Of the levelled heights, > 0.
  std::string centre_id;             ///< x, y held (empty: none).
  std::string azimuth_id;            ///< One coordinate held (empty: none).
  int azimuth_axis = 0;              ///< 0: x, 1: y.
  /// > 0: the azimuth point's other plan coordinate is observed with this sigma (0: free).
  double azimuth_approximate_sigma_m = 0.0;
  std::optional<TapedDistance> chaining_pins;
  std::vector<TapedDistance> check_distances;
  double foreground_sigma_m = 0.0;  ///< Per axis, > 0 when there are foreground points.
  std::vector<ForegroundPoint> foreground;
};

struct BlunderSpec {
  double fraction = 0.0;  ///< Of the image points, [0, 1).
  double min_sigmas = 10.0;
  double max_sigmas = 50.0;
};

/// The project's surface analysis; its design focal length is the reflector's.
struct SurfaceSpec {
  surface::SurfaceAnalysisOptions analysis;
  /// Whether the scenario chose the construction axes; if not, they come from the rim targets.
  bool construction_axes_given = false;
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;
};

struct Scenario {
  std::filesystem::path path;  ///< Of the scenario file (empty when built in memory).
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  ReflectorSpec reflector;
  TargetSpec targets;
  std::vector<ScenarioCamera> cameras;
  StationSpec stations;
  NoiseSpec noise;
  ControlSpec control;
  bool data_snooping = true;
  double snooping_alpha = 0.001;
  BlunderSpec blunders;
  SurfaceSpec surface;
};

/// Reads and validates a scenario and the files it names (calibrations, points and deviation
/// tables). Throws `InputError` naming file, line and field for YAML syntax, missing or unknown
/// fields, wrong types or units, impossible values, and ids that do not resolve (a pin, the
/// centre or a rim point that is no target; a station camera that is not listed).
RTCAL_EXPORT Scenario ReadScenario(const std::filesystem::path& path);

/// The camera of `scenario`'s stations. Throws `InvalidArgumentError` when it is not among the
/// scenario's cameras (a scenario built in memory; `ReadScenario` refuses one).
RTCAL_EXPORT const ScenarioCamera& StationCamera(const Scenario& scenario);

/// The most targets a scenario's rings or grid may plan (5 times the largest network rtcal is
/// benchmarked on), and the most convergent stations: bounds on what a file can ask for, checked
/// before anything is made.
constexpr int kMaxPlannedTargets = 200000;
constexpr int kMaxConvergentImages = 10000;

/// The targets of `targets` in the dish frame (x, y; heights come from the reflector), in a
/// fixed order: the layout's, then the centre target. Throws `InvalidArgumentError` for a
/// layout without targets, more than `kMaxPlannedTargets` in its rings, a grid of more than 250
/// spacings across the radius (about as many targets), or duplicate ids.
RTCAL_EXPORT std::vector<PlannedTarget> PlanTargets(const TargetSpec& targets, double diameter_m);

}  // namespace rtcal::sim
