#pragma once

// A station as the session works with it: its position and local level frame in the site frame,
// its samples reduced to azimuth/elevation in that frame with their noise covariances, and its
// constant errors (covariance C_p and Jacobian G) — for both kinds of station alike.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/geo/site_frame.h"
#include "rtcal/range/station.h"
#include "rtcal/range/track.h"

namespace rtcal::range {

// One station's observation at one epoch.
struct Ray {
  int station = 0;                                              // index into the session's stations
  Eigen::Vector2d azimuth_elevation = Eigen::Vector2d::Zero();  // local level frame, rad
  Eigen::Matrix2d noise_covariance = Eigen::Matrix2d::Zero();   // rad², white part
  // The noise as a smoother over many epochs must count it: an interpolated reading shares its
  // samples with the neighbouring epochs, so each sample's information is spread over the epochs
  // between its neighbours (see range_session.h).
  Eigen::Matrix2d smoothing_noise_covariance = Eigen::Matrix2d::Zero();
  bool interpolated = false;
};

class StationModel {
 public:
  static StationModel FromTheodolite(const TheodoliteStation& station, const geo::SiteFrame& site);
  static StationModel FromCamera(const CameraStation& station, const geo::SiteFrame& site);

  const std::string& id() const { return id_; }
  bool camera() const { return camera_; }
  const Eigen::Vector3d& position_in_site() const { return position_in_site_; }
  const Eigen::Matrix3d& local_from_site() const { return local_from_site_; }
  const std::vector<double>& times_s() const { return times_s_; }
  const Eigen::MatrixXd& systematic_covariance() const { return systematic_covariance_; }

  // The observation at `time_s`: a simultaneous sample, or the four-sample interpolation of
  // range_session.h; empty when the station has neither. `epoch_spacing_s`: the track's epoch
  // interval there.
  std::optional<Ray> Observe(int index, double time_s, double epoch_spacing_s,
                             const TrackOptions& options) const;

  // ∂(azimuth, elevation)/∂(target point in site) at `point_in_site`.
  Eigen::Matrix<double, 2, 3> PointJacobian(const Eigen::Vector3d& point_in_site) const;
  // ∂(azimuth, elevation)/∂(constant errors) for a ray of direction `azimuth_elevation` to
  // `point_in_site`; columns in the order of `systematic_covariance()`.
  Eigen::MatrixXd SystematicJacobian(const Eigen::Vector3d& point_in_site,
                                     const Eigen::Vector2d& azimuth_elevation) const;

 private:
  std::string id_;
  bool camera_ = false;
  Eigen::Vector3d position_in_site_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d local_from_site_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d cam_from_site_ = Eigen::Matrix3d::Identity();  // cameras only
  std::vector<double> times_s_;
  std::vector<Eigen::Vector2d> azimuth_elevation_;  // azimuth unwrapped along the samples
  std::vector<Eigen::Matrix2d> noise_covariance_;
  Eigen::MatrixXd systematic_covariance_;
};

// Site-frame coordinates of a surveyed position, metres.
Eigen::Vector3d PointInSiteOf(const SurveyedPosition& position, const geo::SiteFrame& site);

// The rotation from the site frame into the local level (east-north-up) frame at `point_in_site`.
Eigen::Matrix3d LocalFromSite(const geo::SiteFrame& site, const Eigen::Vector3d& point_in_site);

}  // namespace rtcal::range
