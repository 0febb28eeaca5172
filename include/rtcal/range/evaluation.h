#pragma once

/// \file
/// Evaluation of another tracking instrument (a radar, a cinetheodolite, a GNSS track) against
/// the photogrammetric reference: its track is read at its own times, the reference is
/// interpolated to them, and the differences per epoch, their bias per component with its standard
/// error and significance, and their RMS are reported.
///
/// Components: for a position track east, north, up (metres, site frame); for an azimuth /
/// elevation / range track, those three as seen from the instrument's site (radians, radians,
/// metres; azimuth differences reduced to (−π, π]).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/range/station.h"

namespace rtcal::range {

/// What an instrument's track gives per epoch.
enum class InstrumentMeasurement {
  kPositionInSite,         ///< East, north, up in the session's site frame, metres.
  kPositionInEcef,         ///< ECEF x, y, z, metres (converted to the site frame on import).
  kAzimuthElevationRange,  ///< From `InstrumentTrack::site`: rad, rad, m.
};

/// One epoch of the instrument's track.
struct InstrumentSample {
  double time_s = 0.0;
  /// East/north/up or ECEF (metres), or (azimuth rad, elevation rad, range m).
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

/// Another instrument's track, as imported.
struct InstrumentTrack {
  std::string id;
  InstrumentMeasurement measurement = InstrumentMeasurement::kAzimuthElevationRange;
  /// The instrument's surveyed site (kAzimuthElevationRange only); azimuth and elevation are
  /// taken in its own local level frame.
  SurveyedPosition site;
  /// The instrument's stated standard error of each component (same units as `value`), > 0.
  Eigen::Vector3d sigma = Eigen::Vector3d::Ones();
  std::vector<InstrumentSample> samples;  ///< Strictly increasing `time_s`.
};

/// Controls of `RangeSession::Evaluate`.
struct EvaluationOptions {
  double significance_level = 0.05;  ///< Two-sided level of the bias test.
  /// Added to the instrument's times before comparison, seconds (a known clock offset).
  double time_offset_s = 0.0;
};

/// One compared epoch.
struct EvaluationEpoch {
  double time_s = 0.0;
  Eigen::Vector3d error = Eigen::Vector3d::Zero();  ///< Instrument − reference, per component.
  /// √(instrument σ² + reference σ²) per component.
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< The reference in the same components.
};

/// The bias of one component.
struct ComponentBias {
  std::string name;   ///< "east", "north", "up", "azimuth", "elevation", "range".
  std::string unit;   ///< "m" or "rad".
  double bias = 0.0;  ///< Mean of the errors.
  /// Standard error of `bias`: √(s²/n + σ_sys²), s the errors' sample standard deviation and
  /// σ_sys the reference's systematic standard error in this component (common to every epoch,
  /// so it does not average down).
  double standard_error = 0.0;
  double t = 0.0;            ///< bias / standard_error.
  bool significant = false;  ///< |t| above the normal quantile of the two-sided level.
  double rms = 0.0;          ///< Of the errors.
  double scatter = 0.0;      ///< Sample standard deviation of the errors around the bias.
  /// scatter / RMS of the combined σ (1: the instrument's noise is as stated).
  double noise_ratio = 0.0;
};

struct Evaluation {
  std::string instrument_id;
  InstrumentMeasurement measurement = InstrumentMeasurement::kAzimuthElevationRange;
  std::vector<EvaluationEpoch> epochs;  ///< Instrument epochs inside the reference's span.
  int outside_reference = 0;            ///< Instrument epochs outside it, left out.
  ComponentBias components[3];
  double critical_value = 0.0;  ///< |t| above this is significant.
};

}  // namespace rtcal::range
