#pragma once

/// \file
/// The stations of a range network: where they stand and what they observe.
///
/// Two kinds of station see the target:
///   - a **theodolite-type instrument** (cinetheodolite, tracking mount with encoders) reads the
///     target's azimuth and elevation directly; its orientation errors — the azimuth zero and the
///     levelling of its vertical axis — are stated as standard errors;
///   - a **camera station**: a calibrated fixed camera (rtcal/camera/) whose exterior orientation
///     comes from a control-point resection (`orient::Resect`); the resection's 6×6 covariance of
///     rotation and projection centre is carried into every intersection.
///
/// Every station reads the target at its own instants (`time_s` on one time scale shared by the
/// network, seconds); `RangeSession` brings them to common epochs. Frames: the session's local
/// east-north-up site frame (rtcal/geo/site_frame.h), metres, right-handed; azimuth from north
/// towards east, elevation above the horizontal plane of the **station** (its own ellipsoid normal
/// is taken as the site frame's up: a few km apart the normals differ by a few arc minutes, which
/// the session corrects exactly — see range_session.h).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/rigid.h"
#include "rtcal/geo/geodetic.h"

namespace rtcal::range {

/// A surveyed position in any of the three systems the range survey may give.
struct SurveyedPosition {
  enum class System { kGeodetic, kUtmUps, kEcef };
  System system = System::kGeodetic;
  geo::Geodetic geodetic;                                   ///< kGeodetic (WGS84).
  geo::UtmUps grid;                                         ///< kUtmUps, with `grid_height_m`.
  double grid_height_m = 0.0;                               ///< Ellipsoidal height, metres.
  Eigen::Vector3d point_in_ecef = Eigen::Vector3d::Zero();  ///< kEcef, metres.

  static SurveyedPosition Geodetic(const geo::Geodetic& geodetic) {
    return {System::kGeodetic, geodetic, {}};
  }
  static SurveyedPosition UtmUps(const geo::UtmUps& grid, double height_m) {
    return {System::kUtmUps, {}, grid, height_m};
  }
  static SurveyedPosition Ecef(const Eigen::Vector3d& point_in_ecef) {
    return {System::kEcef, {}, {}, 0.0, point_in_ecef};
  }
};

/// One azimuth/elevation reading of a theodolite-type station, in the instrument's own frame
/// (its circle zero and its vertical axis).
struct DirectionSample {
  double time_s = 0.0;         ///< Instant of the reading, seconds on the network's time scale.
  double azimuth_rad = 0.0;    ///< Horizontal circle reading, from north towards east.
  double elevation_rad = 0.0;  ///< Vertical circle reading, above the instrument's horizon.
};

/// A theodolite-type station. The readings are taken as azimuth = true azimuth + azimuth zero
/// error + effect of the vertical axis' tilt; both errors are unknown constants of the station,
/// stated by their standard errors and carried into the covariance of every intersection (they are
/// common to all epochs: smoothing does not average them down, see track.h).
struct TheodoliteStation {
  std::string id;
  SurveyedPosition position;         ///< The trunnion-axis centre.
  double position_sigma_m = 0.0;     ///< Survey standard error of each coordinate, metres, ≥ 0.
  double sigma_azimuth_rad = 0.0;    ///< Of one azimuth reading (white), > 0.
  double sigma_elevation_rad = 0.0;  ///< Of one elevation reading (white), > 0.
  double azimuth_zero_sigma_rad = 0.0;  ///< Of the circle's orientation to north, ≥ 0.
  /// Of the vertical axis' tilt about each horizontal axis (east, north), ≥ 0.
  double level_sigma_rad = 0.0;
  std::vector<DirectionSample> samples;  ///< Strictly increasing `time_s`.
};

/// One image of the target in a camera station.
struct ImageSample {
  double time_s = 0.0;  ///< Exposure instant (mid-exposure), seconds on the network's time scale.
  Eigen::Vector2d point_in_image_m = Eigen::Vector2d::Zero();  ///< Image frame, metres.
};

/// A calibrated, fixed camera station, oriented by resection. Use
/// `RangeSession::AddCameraByResection` to have the session run `orient::Resect` from control
/// points, or fill `cam_from_site` and `orientation_covariance` from an orientation of your own.
struct CameraStation {
  std::string id;
  camera::CollinearityModel camera;  ///< Interior orientation and distortion (image-frame metres).
  Rigid3d cam_from_site;             ///< Site → camera (rtcal/camera/conventions.h).
  /// 6×6 covariance of (δ rotation [rad] about the camera axes, R ← exp([δ]×)·R; projection centre
  /// [m], site frame), as `orient::ResectionResult::covariance` gives it.
  Eigen::Matrix<double, 6, 6> orientation_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double image_sigma_m = 1e-6;       ///< Of each image coordinate (white), metres, > 0.
  std::vector<ImageSample> samples;  ///< Strictly increasing `time_s`.
};

}  // namespace rtcal::range
