#pragma once

/// \file
/// The simulator: a calibration project (io::Project, project.h) with known truth, from a scenario
/// (scenario.h). Frames, signs and units follow rtcal/camera/conventions.h: world right-handed
/// metres (origin at the design vertex, z along the axis), poses `cam_from_world`, image frame x
/// right y down. Every random draw comes from one std::mt19937_64 seeded with `Scenario::seed`
/// (Gaussians by Box–Muller on its raw 64-bit output, so that the numbers do not depend on the
/// standard library's distributions): the same scenario gives the same project and truth. The
/// draws come in this order, so that a change to one part shows up in everything after it:
/// random surface deviations (per target), plate placement and deformation (per plate: rotation,
/// shift x, y, scale difference, shear), the blunders (which points, then size and direction of
/// each), image noise (per image point, in image order), fiducial noise, control (rim heights,
/// the azimuth point's approximate coordinate, foreground points), taped distances.
///
/// How a measured image point is made:
///   1. true object point → camera frame by the true pose → image frame by the true
///      camera::CollinearityModel (points outside the format are not measured);
///   2. a blunder, when one is drawn for that point, then Gaussian noise (image frame, or pixels);
///   3. plate cameras: plate deformation (affine: x scale 1 + s, shear h) and placement on the
///      comparator (rotation, shift) → comparator coordinates; the calibrated fiducials go the
///      same way (with their own noise), so that an affine interior orientation undoes step 3
///      exactly; digital cameras: image frame → pixels (DigitalSensor::PixelFromImage).
///
///     sim::Scenario scenario = sim::ReadScenario("calib/ohio40.yaml");
///     sim::SimulatedProject simulated = sim::SimulateProject(scenario);
///     sim::WriteSimulatedProject(simulated, "calib/ohio40");
///
/// ## truth.json (schema `rtcal.truth/1`; SI units: metres, radians, dimensionless)
/// ```json
/// {
///   "schema": "rtcal.truth/1",
///   "scenario": "Ohio State 40-ft reflector", "seed": 1959,
///   "frame": "world: right-handed, metres, origin at the design vertex, z along the axis",
///   "reflector": {"design_focal_length_m": 5.4864, "diameter_m": 12.192,
///                 "best_fit_focal_length_m": 5.41,   // of the true targets (null: < 7 targets)
///                 "deviations": "table"},
///   "points": [{"id": "1", "role": "target", "position_m": [x, y, z], "dz_m": 0.049}, …],
///                                     // role: target | foreground
///   "cameras": [{"id": "p30", "parameters": {"c": 0.165, "x0": 0, …, "B2": 0}}],
///   "images": [{"id": "left", "camera": "p30",
///               "cam_from_world": {"quaternion_wxyz": [w, x, y, z], "translation_m": [x, y, z]},
///               "centre_m": [x, y, z],
///               "comparator_from_image": [[a, b, tx], [c, d, ty]]}],   // plates only
///   "control": {"rim": ["1", …], "centre": "C", "azimuth": {"point": "1", "axis": "x"}},
///   "distances": [{"from": "5", "to": "13", "role": "scale", "true_m": 12.16,
///                  "taped_m": 12.161, "sigma_m": 0.001}],     // role: scale | check
///   "blunders": [{"image": "left", "point": "17", "offset_m": [dx, dy], "size_sigmas": 23.4}]
/// }
/// ```
/// Numbers are printed to 1e-10 m (positions), 1e-12 (quaternions) or 12 significant digits.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/sim/scenario.h"

namespace rtcal::sim {

enum class PointRole { kTarget, kForeground };

struct TruePoint {
  std::string id;
  PointRole role = PointRole::kTarget;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< World frame.
  double dz_m = 0.0;  ///< Of the true surface from the design, along +z (targets).
};

struct TrueCamera {
  std::string id;
  camera::CollinearityModel model;
};

struct TrueImage {
  std::string id;
  std::string camera_id;
  Rigid3d cam_from_world;
  /// Plates: the affine comparator ← image map that deformation and placement made (2×3, m).
  std::optional<Eigen::Matrix<double, 2, 3>> comparator_from_image;
};

struct TrueDistance {
  std::string from;
  std::string to;
  bool check = false;  ///< A check distance (not in the project).
  double true_m = 0.0;
  double taped_m = 0.0;  ///< As written to the project (with noise).
  double sigma_m = 0.0;
};

/// An injected blunder: added to the image point before the noise, image frame.
struct Blunder {
  std::string image_id;
  std::string point_id;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  double size_sigmas = 0.0;  ///< |offset| / image sigma.
};

struct Truth {
  std::string scenario_name;
  std::uint64_t seed = 0;
  double design_focal_length_m = 0.0;
  double diameter_m = 0.0;
  DeviationKind deviations = DeviationKind::kNone;
  bool flat = false;  ///< A flat model (`ReflectorSpec::flat`): truth.json says so in its frame.
  /// Focal length of the paraboloid best fitting all true targets (normal residuals, free axis,
  /// unweighted, no snooping); empty with fewer than 7 targets.
  std::optional<double> best_fit_focal_length_m;
  std::vector<TruePoint> points;
  std::vector<TrueCamera> cameras;
  std::vector<TrueImage> images;
  std::vector<std::string> rim_ids;
  std::string centre_id;
  std::string azimuth_id;
  int azimuth_axis = 0;
  std::vector<TrueDistance> distances;
  std::vector<Blunder> blunders;
};

struct SimulatedProject {
  /// Paths of measurement and control files relative (to the directory it will be written
  /// to); camera calibration paths as the scenario resolved them.
  io::Project project;
  Truth truth;
};

/// Simulates the scenario. Throws `InputError` (located at the scenario's `stations`) when a
/// target is seen in fewer than two images, and `InvalidArgumentError` for a scenario built in
/// memory that `ReadScenario` would have rejected (unknown camera or ids).
RTCAL_EXPORT SimulatedProject SimulateProject(const Scenario& scenario);

/// truth.json's text (see the file comment).
RTCAL_EXPORT std::string TruthJson(const Truth& truth);

/// Writes `directory`/project.yaml with its measurement and control files (io::WriteProject) and
/// `directory`/truth.json, each atomically. Creates `directory` when missing. Throws `InputError`
/// when a file cannot be written.
RTCAL_EXPORT void WriteSimulatedProject(const SimulatedProject& simulated,
                                        const std::filesystem::path& directory);

}  // namespace rtcal::sim
