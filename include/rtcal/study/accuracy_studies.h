#pragma once

/// \file
/// The accuracy studies: Monte Carlo evidence for what the engine, and the 1959 paper, claim.
///
///  1. `RunPaperStudy` — the standard error of a surface point in the 1959 set-up (Wild P-30
///     plates, the stereo normal case, rim levelling and the chaining-pin scale, image noise
///     equal to the A-7 operator's ±0.02 mm at model scale), then (a) with foreground control
///     (Hallert 1955) and (b) with a wide-angle, larger-format plate camera and foreground
///     control; beside the paper's ±10 mm, "more than 50 %" and ±3 mm.
///  2. `RunAxesStudy` — how well the reflector's axes follow from its shape alone: the spread of
///     axis direction and vertex over trials for the general quadric, the paraboloid-constrained
///     fit and the levelled-rim (construction) axes.
///  3. `RunModernStudy` — a 12 m reflector, a few hundred targets, a calibrated full-frame camera
///     in a convergent network with self-calibration and 1/50 px image noise: RMS point error
///     against the truth as relative precision 1 : (D / RMS), and how it scales with the numbers
///     of images and targets and with the noise.
///
/// Each study gives, for every configuration, the ratio of the empirical RMS error to the
/// predicted standard error with its Monte Carlo uncertainty (monte_carlo.h). `study_report.h`
/// writes the tables and plots; `rtcal_ba study NAME` runs them.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/study/monte_carlo.h"

namespace rtcal::study {

// ---- Geometry of the 1959 set-up --------------------------------------------------------------

/// Stereo-normal stations for a plate camera over a reflector (both looking down its axis):
/// as close to the dish as full coverage of the rim on the short side of the format allows, and
/// the base as long as stereo coverage of the whole rim on the long side allows — the paper's
/// rule. `margin_m`: kept free at the format's edges (image frame).
struct StereoNormalGeometry {
  double distance_m = 0;  ///< Projection centres above the vertex.
  double base_m = 0;
};

/// Throws `InvalidArgumentError` for a camera without a plate format or a reflector that leaves
/// no base (the rim wider than the long side allows).
RTCAL_EXPORT StereoNormalGeometry FillFormat(const camera::CameraCalibration& camera,
                                             const sim::ReflectorSpec& reflector,
                                             double margin_m = 1e-3);

/// Foreground control in the Hallert manner: `count` points (a multiple of 3 is used as given:
/// three depths, the rest spread across) between the cameras and the dish, on the lower part of
/// both images' formats (where the ground would be in front of a dish turned to the horizon), at
/// 40 %, 60 % and 80 % of the distance to the vertex, across the stereo overlap. Ids F1, F2, ….
RTCAL_EXPORT std::vector<sim::ForegroundPoint> HallertForeground(
    const camera::CameraCalibration& camera, const StereoNormalGeometry& geometry, int count = 6);

/// The targets' standard errors from their image measurements alone (every image's orientation
/// and camera known): per target the intersection's (Σ JᵀJ / σ²)⁻¹ over the images that measure
/// it, J the true projection's Jacobian, σ the project's image sigma (px converted to metres).
/// Pooled over the targets as in `PointPrecision::predicted`.
RTCAL_EXPORT PooledErrors IntersectionPrecision(const sim::SimulatedProject& simulated);

// ---- 1. The paper's claims --------------------------------------------------------------------

struct PaperStudyOptions {
  sim::Scenario scenario;  ///< The 1959 set-up: calib/ohio40.yaml.
  /// The wide-angle larger-format plate camera of variant (b): calib/cameras/wide-angle-plate.yaml.
  sim::ScenarioCamera wide_angle_camera;
  int trials = 200;
  int threads = 0;
  double foreground_sigma_m = 1e-3;  ///< Per axis, surveyed by theodolite intersection.
  int foreground_points = 6;
};

struct PaperVariant {
  std::string name;    ///< "1959 set-up", "(a) + foreground control", …
  std::string camera;  ///< Calibration name.
  StereoNormalGeometry geometry;
  int foreground_points = 0;
  std::string paper_claim;  ///< What the paper says of this set-up.
  PointPrecision precision;
  /// The reading (image measurement) error alone: the targets' standard errors by intersection
  /// with every orientation known, from the true geometry — the paper's "±1.2 mm on the
  /// antenna" before the orientations add theirs.
  PooledErrors reading_error_alone;
};

struct PaperStudy {
  PaperStudyOptions options;
  /// The 1959 set-up; the same with the image noise for a reading error of ±1.2 mm in all three
  /// directions (not in plan only); (a); (b).
  std::vector<PaperVariant> variants;
  /// 1 − σ(a) / σ(1959), empirical with its Monte Carlo standard error, and predicted (the
  /// paper: "more than 50 %").
  double foreground_reduction = 0;
  double foreground_reduction_standard_error = 0;
  double foreground_reduction_predicted = 0;
};

/// Runs the three variants, each with `trials` seeds; the scenario's data snooping is turned off
/// (there are no blunders, and a removed observation would bias the comparison).
RTCAL_EXPORT PaperStudy RunPaperStudy(const PaperStudyOptions& options,
                                      const Reporter& reporter = {});

// ---- 2. Axes from shape -----------------------------------------------------------------------

/// The spread of one way of finding the axes over the trials, against the design axes (world z
/// through the origin).
struct AxisSpread {
  std::string method;  ///< "general quadric", "paraboloid fit", "levelled rim".
  int trials = 0;      ///< That gave axes (a quadric without a vertex gives none).
  /// Mean tilt of the axis from world z (the length of the mean x, y components of the unit
  /// axis), and the RMS spread of those components about their mean; radians.
  double tilt_bias_rad = 0;
  double tilt_spread_rad = 0;
  Eigen::Vector3d vertex_bias_m = Eigen::Vector3d::Zero();  ///< Mean vertex.
  double vertex_lateral_spread_m = 0;  ///< RMS spread of the vertex's x, y about their mean.
  double vertex_axial_spread_m = 0;    ///< Standard deviation of its z.
  /// The RMS over the trials of the standard errors the fit reported for the tilt (both
  /// components together) and the vertex across the axis; 0 for a way that reports none (the
  /// quadric's axis, the rim's). Against the spreads they say whether the fit knows its
  /// precision — when the surface is drawn afresh per trial, as a fit's residuals assume.
  double reported_tilt_sigma_rad = 0;
  double reported_vertex_lateral_sigma_m = 0;
};

struct AxesStudyCase {
  std::string surface;  ///< Which built surface the trials share or draw.
  std::vector<AxisSpread> methods;
};

struct AxesStudyOptions {
  sim::Scenario scenario;  ///< calib/ohio40.yaml; needs a surface analysis.
  int trials = 200;
  int threads = 0;
  /// The second case: a built surface drawn afresh per trial with this RMS (along z).
  double random_surface_rms_m = 0.020;
};

struct AxesStudy {
  AxesStudyOptions options;
  std::vector<AxesStudyCase> cases;  ///< Table IV's surface (noise only), random surfaces.
};

RTCAL_EXPORT AxesStudy RunAxesStudy(const AxesStudyOptions& options, const Reporter& reporter = {});

// ---- 3. A modern network ----------------------------------------------------------------------

struct ModernConfiguration {
  int images = 0;
  int targets = 0;  ///< Requested; the rings give `precision.points` (± rounding).
  double noise_px = 0;
};

struct ModernResult {
  ModernConfiguration configuration;
  PointPrecision precision;
  /// D / RMS, D = the targets' diameter, RMS per coordinate: empirical and predicted.
  double relative_precision = 0;
  double predicted_relative_precision = 0;
};

struct ModernStudyOptions {
  /// calib/studies/modern-12m.yaml: the main configuration; targets in rings, noise in px.
  sim::Scenario scenario;
  int trials = 100;         ///< Of the main configuration.
  int scaling_trials = 20;  ///< Of each configuration of the scaling series.
  int threads = 0;
  std::vector<int> images = {12, 20, 40, 60};
  std::vector<int> targets = {100, 300, 600};
  std::vector<double> noise_px = {0.01, 0.02, 0.05, 0.1};
};

struct ModernStudy {
  ModernStudyOptions options;
  ModernResult main;
  std::vector<ModernResult> by_images;   ///< The main configuration, images varied.
  std::vector<ModernResult> by_targets;  ///< Targets varied.
  std::vector<ModernResult> by_noise;    ///< Noise varied.
};

/// Free network (inner constraints over all targets, compared after a similarity transformation,
/// monte_carlo.h), the scenario's self-calibration. The scaling series run when their lists are
/// not empty.
RTCAL_EXPORT ModernStudy RunModernStudy(const ModernStudyOptions& options,
                                        const Reporter& reporter = {});

/// The scenario with `configuration` applied: `images` stations, the rings' counts scaled to
/// about `targets` in all, the image noise in pixels.
RTCAL_EXPORT sim::Scenario ConfigureModernScenario(const sim::Scenario& base,
                                                   const ModernConfiguration& configuration);

}  // namespace rtcal::study
