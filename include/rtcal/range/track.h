#pragma once

/// \file
/// A triangulated track: the target's position per epoch, intersected from the stations' rays,
/// and the same track smoothed by a Kalman filter with a Rauch–Tung–Striebel pass.
///
/// Frame: the session's east-north-up site frame, metres, seconds. Covariances are a priori: they
/// follow from the stated standard errors of the readings, image points and station orientations
/// (σ0 = 1); each epoch's a-posteriori σ0 is reported beside it so that a caller can scale.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/units.h"

namespace rtcal::range {

/// Controls of `RangeSession::Triangulate`.
struct TrackOptions {
  /// The epochs to intersect at, seconds, strictly increasing. Empty: the sample times of the
  /// station named `epoch_station` (or, if that is empty, of the first station added).
  std::vector<double> epochs_s;
  std::string epoch_station;
  /// A sample this close to an epoch is taken as simultaneous with it, seconds.
  double simultaneity_tolerance_s = 1e-4;
  /// Non-simultaneous samples are interpolated (see `RangeSession`) only from four samples that
  /// span at most this long, seconds; a station without them sits the epoch out.
  double max_interpolation_span_s = 0.5;
  /// A bound on the fourth time derivative of the station's azimuth and elevation, rad/s⁴, for the
  /// interpolation's truncation error (0: negligible — the target is sampled fast against its
  /// angular motion).
  double angular_fourth_derivative_rad_s4 = 0.0;
  /// The largest angle between two rays of an epoch must reach this, radians; below it the
  /// intersection is unstable and the epoch fails with `GeometryError`.
  double min_intersection_angle_rad = 2.0 * kDegree;
  /// Epochs that fewer than two stations see: false: `GeometryError`; true: left out of the track
  /// and listed in `Track::skipped_epochs_s`.
  bool skip_underdetermined_epochs = false;
  int max_iterations = 20;  ///< Gauss–Newton iterations per epoch.
};

/// One epoch of a triangulated track.
struct TrackPoint {
  double time_s = 0.0;
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();  ///< Metres.
  /// A-priori covariance of the position, m²: (AᵀPA)⁻¹ with P the inverse of each ray's full
  /// observation covariance (reading or image noise, interpolation, station orientation and
  /// position).
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
  /// The part of `covariance_m2` due to the stations' constant errors (orientation, azimuth zero,
  /// level, position): the same error at neighbouring epochs, so averaging does not reduce it.
  Eigen::Matrix3d systematic_covariance_m2 = Eigen::Matrix3d::Zero();
  /// The random part as a smoother must count it over many epochs: an interpolated station's
  /// readings serve several epochs, so each reading's noise is counted once per reading, not once
  /// per epoch (its sample covariance times the station's sample interval over the epoch
  /// interval). Zero in a track built by hand: the smoother then takes covariance − systematic.
  Eigen::Matrix3d smoothing_covariance_m2 = Eigen::Matrix3d::Zero();
  int stations = 0;      ///< Rays intersected.
  int interpolated = 0;  ///< Of them, interpolated to the epoch.
  double sigma0 = 0.0;   ///< A-posteriori √(vᵀPv / redundancy), dimensionless (1: as stated).
  int redundancy = 0;    ///< 2·stations − 3 (≥ 1).
  double max_intersection_angle_rad = 0.0;
  double mean_range_m = 0.0;             ///< Mean distance from the stations, metres.
  std::vector<std::string> station_ids;  ///< Of the rays, in the session's station order.
};

/// A triangulated track.
struct Track {
  std::vector<TrackPoint> points;        ///< In time order.
  std::vector<double> skipped_epochs_s;  ///< With fewer than two stations (when allowed).
};

/// Motion model of the smoother.
enum class MotionModel {
  kConstantVelocity,      ///< State (p, v); white-noise acceleration of spectral density q.
  kConstantAcceleration,  ///< State (p, v, a); white-noise jerk of spectral density q.
};

/// Controls of `RangeSession::Smooth`.
struct SmoothingOptions {
  MotionModel model = MotionModel::kConstantAcceleration;
  /// Spectral density of the driving white noise per axis: m²/s³ (constant velocity) or m²/s⁵
  /// (constant acceleration). Larger follows manoeuvres, smaller smooths harder.
  double process_noise = 1.0;
};

/// One epoch of a smoothed track.
struct SmoothedPoint {
  double time_s = 0.0;
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();  ///< Metres.
  Eigen::Vector3d velocity_in_site = Eigen::Vector3d::Zero();  ///< m/s.
  Eigen::Vector3d acceleration_in_site =
      Eigen::Vector3d::Zero();  ///< m/s²; 0 for kConstantVelocity.
  /// Covariance of the position, m²: the smoother's, plus the epoch's systematic part
  /// (`TrackPoint::systematic_covariance_m2`), which the filter cannot average away.
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d systematic_covariance_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d velocity_covariance_m2_s2 = Eigen::Matrix3d::Zero();  ///< (m/s)², random part.
  double mean_range_m = 0.0;
};

struct SmoothedTrack {
  MotionModel model = MotionModel::kConstantAcceleration;
  double process_noise = 0.0;
  std::vector<SmoothedPoint> points;
};

/// The relative precision of a track, 1 : N with N = range / σ, per epoch: the mean distance from
/// the stations over the position's standard error per coordinate, √(trace C / 3).
struct RelativePrecision {
  double median = 0.0;  ///< Of N over the epochs.
  double worst = 0.0;   ///< Smallest N.
  double best = 0.0;    ///< Largest N.
};

}  // namespace rtcal::range
