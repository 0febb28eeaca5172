#pragma once

/// \file
/// `RangeSession`: time-synchronised multi-station triangulation of a moving target in a
/// geodetic frame — the API range-instrumentation software links.
///
///     rtcal::range::RangeSession session(site_origin);            // WGS84 geodetic
///     session.AddTheodolite(theodolite);                            // az/el readings
///     session.AddCameraByResection(camera_station, control_points); // camera + resection
///     rtcal::range::Track track = session.Triangulate();            // per-epoch intersections
///     rtcal::range::SmoothedTrack smooth = session.Smooth(track);   // positions + velocities
///     rtcal::range::Evaluation radar_eval = session.Evaluate(smooth, radar_track);
///
/// ## The model
/// Every station's reading is reduced to an azimuth and elevation of the target in the
/// station's **own** local level frame (east-north-up at the station, along its WGS84 ellipsoid
/// normal; the deflection of the vertical is neglected). The session's site frame is the
/// east-north-up frame at `site_origin`; each station's frame is rotated from it exactly (a few
/// arc minutes for stations a few km apart), so the network may span tens of km.
///
/// **Intersection** (per epoch, ≥ 2 stations): Gauss–Newton on the observation equations
/// (azimuth, elevation)ᵢ = f(X − Sᵢ), started from the point nearest all rays. Each ray's 2×2
/// observation covariance is Cᵢ = C_noise + Gᵢ C_p Gᵢᵀ: the reading's (or image point's) noise,
/// plus the station's constant errors p — for a theodolite its position (σ per axis), azimuth
/// zero and the tilt of its vertical axis; for a camera the 6×6 covariance of its resection
/// (rotation and projection centre) — through their Jacobian Gᵢ at the current point. The
/// position's covariance is (AᵀPA)⁻¹, P = blockdiag(Cᵢ⁻¹), a priori (σ0 = 1); its systematic
/// part, (AᵀPA)⁻¹ AᵀP G C_p GᵀP A (AᵀPA)⁻¹, is reported separately.
///
/// **Time synchronisation**: a station with a sample within `simultaneity_tolerance_s` of the
/// epoch uses it. Otherwise its azimuth and elevation are interpolated to the epoch by the cubic
/// Lagrange polynomial through its four nearest samples (two before, two after), with weights
/// Lₖ(t); the interpolated noise covariance is Σ Lₖ² C_noise,k (the samples' white noise
/// propagated), plus a truncation term (|ω(t)| / 24 · M₄)² per angle, ω(t) = Π (t − tₖ) and M₄
/// the stated bound `angular_fourth_derivative_rad_s4`. The station's constant errors are added
/// after interpolation (ΣLₖ = 1 carries a constant unchanged).
///
/// **Smoothing**: a Kalman filter with a constant-velocity or constant-acceleration model per
/// axis, driven by white noise of the stated spectral density, and a Rauch–Tung–Striebel pass.
/// It is fed each epoch's random covariance only; the systematic part is added back to the
/// smoothed position's covariance. An interpolated reading shares its samples with the
/// neighbouring epochs, so the filter, which takes the epochs as independent, is given each such
/// station's noise as its samples' covariance times (sample interval / epoch interval) — every
/// reading counted once over the track, not once per epoch (`TrackPoint::smoothing_covariance_m2`).
///
/// Not modelled: atmospheric refraction, the deflection of the vertical, station clock offsets,
/// star (stellar) resection of cameras — give a camera's orientation from control points, or from
/// your own stellar orientation through `AddCamera`.
///
/// Thread safety: the const methods do not modify the session and may run concurrently on one
/// instance; adding stations must not overlap with other calls. No global state.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/geo/geodetic.h"
#include "rtcal/orient/resection.h"
#include "rtcal/range/evaluation.h"
#include "rtcal/range/station.h"
#include "rtcal/range/track.h"

namespace rtcal::range {

/// A summary of one station as the session holds it.
struct StationInfo {
  std::string id;
  bool camera = false;                                         ///< false: theodolite type.
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();  ///< Metres.
  int samples = 0;
  double first_time_s = 0.0;
  double last_time_s = 0.0;
};

class RTCAL_EXPORT RangeSession {
 public:
  /// A session whose site frame is east-north-up at `site_origin` (WGS84). Throws
  /// `InvalidArgumentError` for an invalid latitude or non-finite values.
  explicit RangeSession(const geo::Geodetic& site_origin);
  RangeSession(RangeSession&& other) noexcept;
  RangeSession& operator=(RangeSession&& other) noexcept;
  RangeSession(const RangeSession&) = delete;
  RangeSession& operator=(const RangeSession&) = delete;
  ~RangeSession();

  /// The site origin as given.
  const geo::Geodetic& site_origin() const noexcept;
  /// Site-frame coordinates of a surveyed position, metres.
  Eigen::Vector3d PointInSite(const SurveyedPosition& position) const;
  /// WGS84 geodetic coordinates of a site-frame point.
  geo::Geodetic GeodeticFromSite(const Eigen::Vector3d& point_in_site) const;

  /// Adds a theodolite-type station. Throws `InvalidArgumentError` for a duplicate or empty id, a
  /// sigma ≤ 0 (readings) or < 0 (orientation, position), no samples, times not strictly
  /// increasing or non-finite values.
  void AddTheodolite(const TheodoliteStation& station);
  /// Adds an oriented camera station; its position is its projection centre. Throws
  /// `InvalidArgumentError` as `AddTheodolite`, and for an orientation covariance that is not
  /// symmetric positive semi-definite; a sample whose image point has no ray (see
  /// `CollinearityModel::CamFromImage`) gives `GeometryError` naming station and time.
  void AddCamera(const CameraStation& station);
  /// Orients `station` by resection from `control` (control points in the site frame and their
  /// images; `orient::Resect`), sets its `cam_from_site` and `orientation_covariance` from the
  /// result, adds it and returns the resection. Throws what `orient::Resect` throws.
  orient::ResectionResult AddCameraByResection(CameraStation station,
                                               const std::vector<orient::ResectionPoint>& control,
                                               const orient::ResectionOptions& options = {});

  /// The stations in the order added.
  std::vector<StationInfo> Stations() const;

  /// Intersects the target at each epoch (see the file comment). Throws `GeometryError` for an
  /// epoch seen by fewer than two stations (unless skipped by the options), rays whose largest
  /// angle is below the limit, a point behind or at the zenith of a station, or no stations;
  /// `InvalidArgumentError` for epochs not strictly increasing or an unknown `epoch_station`.
  Track Triangulate(const TrackOptions& options = {}) const;

  /// Smooths `track` (see the file comment). Throws `InvalidArgumentError` for fewer than two
  /// points, times not strictly increasing or process noise ≤ 0.
  SmoothedTrack Smooth(const Track& track, const SmoothingOptions& options = {}) const;

  /// Compares `instrument` with `reference` (see evaluation.h). The reference is interpolated to
  /// the instrument's times by the cubic through its four nearest epochs, its covariance linearly
  /// between the two bracketing ones. Throws `InvalidArgumentError` for instrument times not
  /// strictly increasing, a sigma ≤ 0, or fewer than three epochs inside the reference's span.
  Evaluation Evaluate(const SmoothedTrack& reference, const InstrumentTrack& instrument,
                      const EvaluationOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The relative precision 1 : N of a track (see `RelativePrecision`). Throws
/// `InvalidArgumentError` for an empty track.
RTCAL_EXPORT RelativePrecision TrackRelativePrecision(const Track& track);

/// A smoothed track as a `Track` of its positions (for `TrackRelativePrecision`).
RTCAL_EXPORT Track TrackOfSmoothed(const SmoothedTrack& smoothed);

/// A per-epoch track as a `SmoothedTrack` without velocities: the reference for `Evaluate` when
/// the track is not smoothed.
RTCAL_EXPORT SmoothedTrack ReferenceOfTrack(const Track& track);

}  // namespace rtcal::range
