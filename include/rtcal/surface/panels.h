#pragma once

/// \file
/// Panels and adjusters: the screw settings that bring a reflector's panels onto a reference
/// paraboloid, from a survey's points (as holography tools such as NRAO astrohack give them).
///
/// Frames. Panels and adjusters are (x, y) in the aperture plane of the dish frame of the layout
/// axes (`Paraboloid::ToDish`: origin at the vertex, +z along the axis towards the focus,
/// right-handed), metres; azimuth is measured from the dish x axis towards y, radians. A paraboloid
/// of revolution does not fix its frame's rotation about the axis, so the panels' frame fixes it
/// (`WithDataAzimuth`): its x axis is the data frame's x axis projected onto the aperture plane.
/// Points are assigned to panels by their (x, y) in that frame. The layout axes are the structure's
/// own: in a surface analysis the construction axes (A) where it has them, else the reference. The
/// best-fit paraboloid's lateral vertex is weakly determined (it trades against the axis tilts: a
/// 12 m dish with millimetre panel errors moves it by centimetres), which would shift every panel
/// boundary; the deviations from it do not depend on that trade, the panel boundaries do.
///
/// Model. Per panel, the normal deviations d of its points from the reference (positive towards
/// the focus, `SurfaceDeviation::normal_m`) are fitted by weighted least squares as
///
///     d(u, v) = piston + tilt_x · u + tilt_y · v  [+ bending · (u² + v²)],
///
/// u, v the dish (x, y) about the panel's area centroid, metres. The normal deviation is used
/// (not the axial one) because the best fit minimises it, so the panel fits start from the
/// residuals the refocused RMS is made of, and because a rigid motion of a small panel moves its
/// surface along the normal; the adjusters are taken to move the panel along the reference's
/// normal at the panel centre. The tilts are slopes of that motion (m/m) along dish x and y.
///
/// Corrections. An adjuster at (u, v) is set by c = −(piston + tilt_x·u + tilt_y·v): positive c
/// moves the panel surface towards the focus. The bending term, when fitted, is reported but not
/// corrected (three or four screws move a panel rigidly), so it stays in the predicted residual.
/// Turns are c / thread pitch: positive turns move the panel towards the focus.
///
/// Weights. When `use_point_covariances` and every point carries a covariance, each point has
/// σ = √(nᵀ C n) along the reference normal n, and the covariance of a panel's parameters is the
/// a-priori N⁻¹ (σ0 is reported as a check). Otherwise the points are weighted alike and σ0 is
/// estimated: pooled over all determined panels (Σ v² / Σ redundancy) by default, since one survey
/// measures every panel alike, or per panel where `per_panel_sigma0` and the panel's redundancy is
/// at least `min_redundancy_for_own_sigma0` (`PanelFit::sigma0_source` says which).
///
///     surface::PanelOptions options;
///     options.layout = surface::RingSectorLayout({0, 2, 4, 6}, {8, 16, 24});
///     options.thread_pitch_m = 1e-3;
///     const surface::PanelAnalysis panels = surface::AnalysePanels(
///         points, best_fit.paraboloid, construction_axes, options, blunder_ids, {});

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/export.h"
#include "rtcal/surface/paraboloid.h"

namespace rtcal::surface {

/// A ring sector of the aperture: inner_radius_m ≤ r ≤ outer_radius_m and azimuth from
/// start_azimuth_rad through end_azimuth_rad (counter-clockwise seen from the focus, i.e. from x
/// towards y; end > start, at most 2π apart; either may exceed 2π or be negative).
struct RingSector {
  double inner_radius_m = 0;
  double outer_radius_m = 0;
  double start_azimuth_rad = 0;
  double end_azimuth_rad = 0;
};

/// One adjuster (screw) of a panel at (x, y) in the dish frame, metres.
struct PanelAdjuster {
  std::string id;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
};

/// One panel: its outline in the aperture plane and its adjusters.
struct RTCAL_EXPORT Panel {
  enum class Shape { kRingSector, kPolygon };
  std::string id;
  Shape shape = Shape::kRingSector;
  RingSector sector;                       ///< For kRingSector.
  std::vector<Eigen::Vector2d> polygon_m;  ///< For kPolygon: vertices in order (either sense).
  std::vector<PanelAdjuster> adjusters;

  /// Whether (x, y) lies in the panel, its boundary included, or within `tolerance_m` of it.
  bool Contains(const Eigen::Vector2d& xy_m, double tolerance_m = 0) const;
  /// Area, m² (a polygon's absolute shoelace area).
  double Area() const;
  /// The area centroid: the origin of the panel's (u, v).
  Eigen::Vector2d Centre() const;
  /// The outline as a closed polygon (first vertex not repeated); arcs in steps of at most
  /// `max_arc_step_rad`.
  std::vector<Eigen::Vector2d> Outline(double max_arc_step_rad = 0.02) const;
  /// What makes the panel unusable, naming it: an empty or repeated id, an empty shape (inner ≥
  /// outer radius, end ≤ start azimuth or more than a turn, fewer than 3 polygon vertices or zero
  /// area), non-finite numbers, fewer than 3 adjusters, adjusters on one line, an adjuster more
  /// than 1 mm outside the panel, repeated adjuster ids; empty when there is nothing.
  std::string Problem() const;
};

/// The most panels a layout may hold: a bound on what a file can ask for (a rings × sectors line
/// multiplies), well above the largest reflectors built (Arecibo's 38,778 panels).
constexpr int kMaxLayoutPanels = 100000;
/// The most adjusters a rings × sectors layout may place (`RingSectorLayout`), all panels
/// together, and the most adjuster positions it may give each sector.
constexpr int kMaxLayoutAdjusters = 1000000;
constexpr int kMaxSectorAdjusters = 64;

/// The panels of a reflector, in the dish frame of the reference paraboloid.
struct RTCAL_EXPORT PanelLayout {
  std::vector<Panel> panels;

  /// Index of the first panel containing (x, y); -1 when none does.
  int PanelAt(const Eigen::Vector2d& xy_m) const;
  /// The first problem of the layout: more than `kMaxLayoutPanels` panels, a panel's `Problem`, a
  /// repeated panel id or two panels that overlap, naming them, with the index of the (later)
  /// panel it is about; none when the layout is usable. No panels at all is a problem of panel
  /// -1, and so is a layout of too many. Two panels overlap when one holds a point a little inside
  /// the other: its interior point (a polygon's centroid, a ring sector's middle radius and
  /// azimuth) or a vertex or edge midpoint of its outline drawn 2% towards that point (in radius
  /// and azimuth for a ring sector), so panels that share an edge do not. Only panels whose
  /// bounding boxes meet are compared: time near-linear in the panels.
  struct Problem {
    int panel = -1;
    std::string message;
  };
  std::optional<Problem> FirstProblem() const;
  /// Throws `InvalidArgumentError` with `FirstProblem`'s message when there is one.
  void Validate() const;
};

/// A rings × sectors layout: ring k spans ring_radii_m[k] … ring_radii_m[k + 1] (ascending, the
/// first ≥ 0) and is cut into sectors_per_ring[k] equal sectors starting at `start_azimuth_rad`.
/// Adjusters sit at fractional positions (radial, azimuthal) ∈ [0, 1]² of each sector (0, 0:
/// inner radius and start azimuth); by default the four corners. Ids are "R<ring>S<sector>"
/// (from 1) and "A1", "A2", … in the order of `adjuster_fractions`, a position that repeats an
/// earlier one of the panel left out (the inner corners of a sector at radius 0: 3 adjusters). Throws
/// `InvalidArgumentError` for radii that do not ascend, a count that is not ≥ 1 per ring,
/// fractions outside [0, 1], more than `kMaxSectorAdjusters` fractions, or more panels or
/// adjusters in all than `kMaxLayoutPanels` and `kMaxLayoutAdjusters`.
RTCAL_EXPORT PanelLayout RingSectorLayout(const std::vector<double>& ring_radii_m,
                                          const std::vector<int>& sectors_per_ring,
                                          double start_azimuth_rad = 0.0,
                                          const std::vector<Eigen::Vector2d>& adjuster_fractions = {
                                              {0, 0}, {0, 1}, {1, 0}, {1, 1}});

/// Which surface the panels are set to.
enum class PanelReference {
  kBestFit,  ///< The best-fit paraboloid: the surface the feed is refocused on (default).
  kDesign,   ///< The design paraboloid on the construction axes (A), else on the best-fit axes (B).
};

/// "best_fit", "design".
RTCAL_EXPORT const char* PanelReferenceName(PanelReference reference);

struct PanelOptions {
  PanelLayout layout;
  /// Where the layout was read from, for the record (reports); may be empty.
  std::string layout_source;
  double thread_pitch_m = 1e-3;  ///< > 0: the adjusters' axial travel per turn.
  bool bending = false;          ///< Also fit bending · (u² + v²).
  PanelReference reference = PanelReference::kBestFit;
  bool use_point_covariances = true;
  bool per_panel_sigma0 = false;
  int min_redundancy_for_own_sigma0 = 10;
};

/// Parameter indices of `PanelFit::parameters`.
enum PanelParameter : int { kPiston = 0, kPanelTiltX, kPanelTiltY, kBending };

/// "piston", "tilt_x", "tilt_y", "bending".
RTCAL_EXPORT const char* PanelParameterName(int parameter);

/// Where a panel's σ0 (scale of its covariance) comes from.
enum class Sigma0Source {
  kAPriori,   ///< The points' covariances (σ0 = 1 assumed; the estimate is a check).
  kPooled,    ///< Estimated from the residuals of all determined panels together.
  kOwnPanel,  ///< Estimated from this panel's residuals.
};
RTCAL_EXPORT const char* Sigma0SourceName(Sigma0Source source);

/// One adjuster's setting.
struct AdjusterSetting {
  std::string id;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double correction_m = 0;  ///< Positive: towards the focus.
  double sigma_m = 0;       ///< From the panel's covariance.
  double turns = 0;         ///< correction / thread pitch.
  double sigma_turns = 0;
};

/// One panel's fit.
struct PanelFit {
  std::string panel_id;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< Origin of (u, v).
  int points = 0;  ///< Points inside the panel used (blunders excluded).
  /// False when the panel's parameters could not be found; `undetermined_reason` says why, the
  /// numbers below are zero and the adjusters have no settings.
  bool determined = false;
  std::string undetermined_reason;
  int redundancy = 0;  ///< points − parameters.
  /// piston (m), tilt_x, tilt_y (m/m) [, bending (1/m)], in the order of `PanelParameter`.
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;
  std::vector<double> standard_errors;
  double sigma0 = 0;  ///< √(Σ w v² / redundancy) of this panel (0 without redundancy).
  Sigma0Source sigma0_source = Sigma0Source::kPooled;
  double rms_residual_m = 0;  ///< Of the points' residuals about the fitted model.
  std::vector<AdjusterSetting> adjusters;
};

/// RMS figures of the panel points, metres; `sigma_*` is the sampling σ of each RMS.
struct PanelFigures {
  int points = 0;
  double rms_normal_m = 0;
  double rms_half_path_m = 0;
  double sigma_rms_normal_m = 0;
  double sigma_rms_half_path_m = 0;
};

/// Ruze (1966) at one frequency before and after the adjustment: G/G₀ = exp(−(4π ε/λ)²) with ε the
/// half-path RMS. Valid only where ε ≤ λ/(4π); elsewhere the gain factor is left 0 (the loss in
/// dB is still given).
struct PanelRuze {
  double frequency_hz = 0;
  bool valid_before = false;
  bool valid_after = false;
  double gain_factor_before = 0;
  double gain_factor_after = 0;
  double loss_db_before = 0;
  double loss_db_after = 0;
};

/// One point's part.
struct PanelPoint {
  int panel = -1;          ///< Index in the layout; -1 outside every panel.
  bool used = false;       ///< In a panel and not excluded.
  double deviation_m = 0;  ///< Normal deviation from the reference.
  double sigma_m = 0;      ///< σ of the deviation used for the weights (0 when unit weights).
  /// The deviation once the panel's fitted rigid motion is taken out (unchanged for points of
  /// undetermined panels, outside panels or excluded).
  double residual_after_m = 0;
};

struct PanelAnalysis {
  Paraboloid reference;    ///< The surface the deviations are taken from.
  Paraboloid layout_axes;  ///< The frame of the layout, turned by `WithDataAzimuth`.
  PanelLayout layout;      ///< As given (outlines and adjusters for the pictures).
  PanelReference reference_kind = PanelReference::kBestFit;
  std::string layout_source;
  double thread_pitch_m = 0;
  bool bending = false;
  bool weighted_by_covariances = false;
  /// Pooled over the determined panels: √(Σ w v² / Σ redundancy); 0 without redundancy.
  double pooled_sigma0 = 0;
  int pooled_redundancy = 0;
  std::vector<PanelFit> panels;    ///< In layout order.
  std::vector<PanelPoint> points;  ///< Every input point, in input order.
  int points_outside = 0;          ///< Points in no panel (not excluded).
  /// The used points' deviations from the reference before the adjustment.
  PanelFigures before;
  /// Their residuals once each determined panel's fitted rigid motion is removed (points of
  /// undetermined panels as they are).
  PanelFigures residual;
  /// What a re-measurement after the adjustment is expected to show, with the same point
  /// precision: mean over the points of (residual² + 2 var(fitted motion at the point)), since the
  /// fit absorbs part of the survey's noise that a fresh survey would not, and the settings carry
  /// their estimation error into the surface (first order). Comparable with
  /// `SurfaceAnalysis::refocused.figures`. Its σ is the sampling σ of an RMS of N values,
  /// RMS / √(2N) (a mean of N squares has relative σ √(2/N)).
  PanelFigures predicted;
  std::vector<PanelRuze> ruze;  ///< Before (`before`) and after (`predicted`) the adjustment.
  std::vector<std::string> warnings;
};

/// Fits every panel of `options.layout` (given in the dish frame of `layout_axes`, turned by
/// `WithDataAzimuth`) to the points' normal deviations from `reference`, leaving out the ids in
/// `exclude` (e.g. the best fit's blunders), and gives the settings, the predicted RMS and Ruze at
/// `ruze_frequencies_hz`. Panels with fewer than parameters + 1 points, or whose points do not
/// determine the tilts (collinear) or the bending, are reported as undetermined, never as NaN.
/// Throws `InvalidArgumentError` for a layout that fails `Validate`, a thread pitch that is not
/// > 0, a non-positive frequency, or a point covariance with no variance along the normal.
RTCAL_EXPORT PanelAnalysis AnalysePanels(const MeasuredPoints& points, const Paraboloid& reference,
                                         const Paraboloid& layout_axes, const PanelOptions& options,
                                         const std::set<std::string>& exclude = {},
                                         const std::vector<double>& ruze_frequencies_hz = {});

struct SurfaceAnalysis;

/// The panels of a finished surface analysis of `points`: the reference as `options.reference`
/// says (kDesign: the design on the construction axes, else on the best-fit axes), the layout on
/// the construction axes where the analysis has them, else on the reference.
RTCAL_EXPORT PanelAnalysis AnalysePanels(const SurfaceAnalysis& analysis,
                                         const MeasuredPoints& points, const PanelOptions& options,
                                         const std::set<std::string>& exclude,
                                         const std::vector<double>& ruze_frequencies_hz);

}  // namespace rtcal::surface
