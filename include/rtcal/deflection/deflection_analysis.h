#pragma once

/// \file
/// Deflection measurement: the epochs of an epoch set (epoch_set.h) adjusted on the common datum
/// of the control grid, the displacement of every point between the reference and each other
/// epoch with its covariance and significance, the congruence of the control, the height check of
/// the plugs and the time series of the dynamic epochs.
///
///     EpochSet set = ReadEpochSet("calib/wing/epochs.yaml");
///     DeflectionAnalysis analysis = AnalyseDeflection(set);
///     analysis.comparisons[0].points[i].displacement_m;   // epoch − reference, metres
///     analysis.comparisons[0].congruence.congruent;        // the control did not move
///
/// ## The two adjustments of every epoch
/// 1. **Control datum** (`pipeline::RunProject`, the project's own settings: the grid as weighted
///    control with its sigmas, the plugs as check points): the epoch's coordinates in the grid
///    frame, its σ0 and χ² test, and the plug heights against their machined values.
/// 2. **Datum of the stable control** (for the displacements): the epoch's image measurements
///    alone, as a free network whose defect is removed by inner constraints over the control
///    points found congruent, with their known grid coordinates as start values. Every epoch is
///    then in the same S-system (the one the known grid coordinates define), and since no
///    observation is shared the epochs are independent: Q_d = Q_k + Q_ref holds exactly. The
///    control-datum coordinates would not do: the grid's coordinate errors enter every epoch
///    alike and cancel in d, while Q_k + Q_ref would count them twice (too pessimistic a test).
///
/// ## Blunders
/// With `AnalysisSettings::data_snooping` (the default) an epoch with a standardised residual
/// beyond the family-wise critical value is adjusted again with data snooping (epoch_set.h says at
/// which level), and its free networks leave out what that removed; a point left on fewer than two
/// rays gets no displacement. An epoch whose σ0 still fails its χ² test is kept but warned about
/// (`DeflectionAnalysis::warnings`), naming its largest standardised residual: its displacements
/// rest on measurements the model does not fit.
///
/// ## Tests (all at `AnalysisSettings::alpha`)
/// - Per point (a-priori covariances, σ0 = 1): T = dᵀ Q_d⁻¹ d against χ²(3), and the vertical
///   alone, w = d_z / σ(d_z) against the two-sided normal quantile.
/// - Congruence of the control: ΔΩ = Ω_joint − Ω_ref − Ω_k, where Ω is vᵀPv of the free
///   adjustments and "joint" adjusts both epochs' image measurements together with the congruent
///   control points shared (one set of coordinates for both epochs). ΔΩ is the quadratic form
///   d_cᵀ Q_d⁺ d_c of the control's differences with the pseudo-inverse (Pelzer's global
///   congruence test) without forming either; h = 3·n − 7 (a free network's datum defect). The
///   test is F = (ΔΩ / h) / s0² against F(h, f), with s0² = (Ω_ref + Ω_k) / f the variance factor
///   of the two epochs (f their redundancy): a σ0 somewhat above 1 (unmodelled fiducial or plate
///   errors) would otherwise pile up over the h coordinates into false alarms.
///   Localisation: the point whose release (own coordinates per epoch) lowers Ω_joint most is
///   taken as moved; repeat until the remaining control is congruent. Moved points leave the
///   datum of the displacements.
///
/// Progress: stage "deflection", one step per adjustment of an epoch and comparison.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/options.h"
#include "rtcal/adjust/result.h"
#include "rtcal/core/progress.h"
#include "rtcal/deflection/epoch_set.h"
#include "rtcal/export.h"

namespace rtcal::deflection {

/// One epoch's control-datum adjustment, with its time when it is a dynamic epoch.
struct EpochSummary {
  std::string id;
  std::string load;
  int points = 0;
  int images = 0;
  double sigma0 = 0.0;
  int redundancy = 0;
  bool chi_square_passed = false;
  double rms_point_sigma_m = 0.0;
  std::string datum;                                ///< In words, as the adjustment states it.
  std::vector<adjust::RemovedObservation> removed;  ///< By data snooping, in the order found.
  std::vector<std::string> dropped_points;          ///< Left without displacement by the removals.
  /// Dynamic epochs: the mean exposure instant of the pair (s, from the series' first pair) and the simultaneity offset Δt = second camera − first (s).
  std::optional<double> time_s;
  std::optional<double> simultaneity_s;
};

/// A plug's measured height (adjusted z of its top in the grid frame, control datum) against its
/// machined height (the check point's known z).
struct PlugCheck {
  std::string epoch_id;
  std::string point_id;
  double known_height_m = 0.0;
  double measured_height_m = 0.0;
  double difference_m = 0.0;  ///< Measured − known.
  double sigma_m = 0.0;       ///< Predicted σ of the difference (adjusted z; the known one exact).
  double w = 0.0;             ///< difference / sigma.
  bool within = false;        ///< |w| below the two-sided normal quantile at α.
};

/// The displacement of one point from the reference epoch to another.
struct PointDisplacement {
  std::string point_id;
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();  ///< Stable-control datum.
  Eigen::Vector3d epoch_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();  ///< epoch − reference.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();      ///< Q_k + Q_ref, m², a priori.
  double test_statistic = 0.0;  ///< dᵀ Q_d⁻¹ d, χ²(3) under "not displaced".
  bool significant = false;     ///< test_statistic above the χ²(3) quantile 1 − α.
  double w_vertical = 0.0;      ///< d_z / σ(d_z).
  bool vertical_significant = false;

  Eigen::Vector3d StandardErrors() const { return covariance.diagonal().cwiseSqrt(); }
};

/// The global congruence test of the control between two epochs, with the localisation.
struct CongruenceTest {
  int control_points = 0;        ///< Tested (all control points of both epochs).
  double statistic = 0.0;        ///< ΔΩ = Ω_joint − Ω_ref − Ω_k over all control points.
  int degrees_of_freedom = 0;    ///< h = 3·n − 7.
  int redundancy = 0;            ///< f of the two separate free adjustments.
  double variance_factor = 1.0;  ///< s0² = (Ω_ref + Ω_k) / f.
  double f_statistic = 0.0;      ///< (ΔΩ / h) / s0².
  double critical = 0.0;         ///< F(h, f) quantile 1 − α.
  bool congruent = true;         ///< f_statistic ≤ critical.
  /// Localised moved points in the order found, each with the Ω reduction its release gave.
  std::vector<std::string> moved;
  std::vector<double> moved_reduction;
  /// The congruent rest: the datum points of the displacements.
  std::vector<std::string> stable;
  double remaining_f_statistic = 0.0;  ///< Of the stable points, after the localisation.
  int remaining_degrees_of_freedom = 0;
  double remaining_critical = 0.0;
};

/// The reference against one other epoch.
struct EpochComparison {
  std::string epoch_id;
  CongruenceTest congruence;
  /// Every point but the control, in the epoch's order (the plugs included: they must not move).
  std::vector<PointDisplacement> points;
  int significant = 0;  ///< Points whose 3-D test rejects.
  std::string datum;    ///< The displacements' datum, in words.
};

/// A dynamic epoch's deflection of the series points, against time.
struct SeriesSample {
  std::string epoch_id;
  double time_s = 0.0;
  double simultaneity_s = 0.0;
  std::vector<double> dz_m;     ///< Per `DeflectionAnalysis::series_points`.
  std::vector<double> sigma_m;  ///< σ(d_z).
};

/// The simultaneity's effect: a point moving at v is seen by the second camera v·Δt away from
/// where the first saw it; the intersection errs by up to about that much.
struct SimultaneityEffect {
  double max_offset_s = 0.0;       ///< Largest |Δt| of the series.
  double max_speed_m_per_s = 0.0;  ///< Largest |dz/dt| of the series points (finite differences).
  double error_bound_m = 0.0;      ///< max |v| · max |Δt|.
  double median_sigma_m = 0.0;     ///< Median σ(d_z) of the series, for comparison.
};

struct DeflectionAnalysis {
  std::string name;
  std::string reference_id;
  double alpha = 0.05;
  std::vector<EpochSummary> epochs;          ///< In the set's order.
  std::vector<PlugCheck> plugs;              ///< Every epoch's check points.
  std::vector<EpochComparison> comparisons;  ///< Every epoch but the reference, in order.
  std::vector<std::string> series_points;
  std::vector<SeriesSample> series;                ///< Dynamic epochs, by time.
  std::optional<SimultaneityEffect> simultaneity;  ///< With at least two dynamic epochs.
  ModelGeometry model;
  /// What a reader must not miss, each naming its epoch: a σ0 the χ² test rejects, with the
  /// largest standardised residual; the warnings of each epoch's run.
  std::vector<std::string> warnings;
};

struct DeflectionOptions {
  /// Threads of each adjustment (`AdjustmentOptions::num_threads`; 0: all). A deflection epoch
  /// is a stereo pair of some tens of points, where threads cost more than they give.
  int num_threads = 1;
};

/// Runs the analysis the file comment describes. Throws what the adjustments throw
/// (`GeometryError`, `RankDefectError`, `SolveError`), `InvalidArgumentError` when the reference is
/// no epoch of the set, the epochs share fewer than 3 control points or a series point is no point of the dynamic epochs.
RTCAL_EXPORT DeflectionAnalysis AnalyseDeflection(const EpochSet& set,
                                                  const DeflectionOptions& options = {},
                                                  const Reporter& reporter = {});

/// The congruence test of `control_ids` between two free networks (the start values of the
/// control points their known coordinates, as `AnalyseDeflection` prepares them), with the
/// localisation; exposed for the tests and for callers with their own networks.
RTCAL_EXPORT CongruenceTest TestCongruence(const adjust::Network& reference,
                                           const adjust::Network& epoch,
                                           const std::vector<std::string>& control_ids,
                                           const adjust::AdjustmentOptions& options, double alpha);

}  // namespace rtcal::deflection
