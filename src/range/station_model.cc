#include "range/station_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"

#include "range/time_checks.h"

namespace rtcal::range {
namespace {

void CheckSigma(const std::string& station, const char* name, double value, bool zero_allowed) {
  if (!std::isfinite(value) || value < 0.0 || (!zero_allowed && value == 0.0)) {
    throw InvalidArgumentError(fmt::format("station '{}' {}", station, name),
                               zero_allowed ? ">= 0" : "> 0", fmt::format("{}", value));
  }
}

// Unwraps azimuths along the samples so that interpolation never straddles ±π.
void UnwrapAzimuths(std::vector<Eigen::Vector2d>& azimuth_elevation) {
  for (std::size_t k = 1; k < azimuth_elevation.size(); ++k) {
    const double previous = azimuth_elevation[k - 1].x();
    azimuth_elevation[k].x() = previous + WrappedAngle(azimuth_elevation[k].x() - previous);
  }
}

}  // namespace

Eigen::Vector3d PointInSiteOf(const SurveyedPosition& position, const geo::SiteFrame& site) {
  switch (position.system) {
    case SurveyedPosition::System::kGeodetic:
      return site.PointInSiteFromGeodetic(position.geodetic);
    case SurveyedPosition::System::kUtmUps:
      return site.PointInSiteFromUtmUps(position.grid, position.grid_height_m);
    case SurveyedPosition::System::kEcef:
      return site.PointInSiteFromEcef(position.point_in_ecef);
  }
  throw InternalError("unknown SurveyedPosition::System");
}

Eigen::Matrix3d LocalFromSite(const geo::SiteFrame& site, const Eigen::Vector3d& point_in_site) {
  const geo::SiteFrame local(site.GeodeticFromPointInSite(point_in_site));
  return local.site_from_ecef_rotation() * site.site_from_ecef_rotation().transpose();
}

StationModel StationModel::FromTheodolite(const TheodoliteStation& station,
                                          const geo::SiteFrame& site) {
  StationModel model;
  model.id_ = station.id;
  CheckSigma(station.id, "sigma_azimuth_rad", station.sigma_azimuth_rad, false);
  CheckSigma(station.id, "sigma_elevation_rad", station.sigma_elevation_rad, false);
  CheckSigma(station.id, "azimuth_zero_sigma_rad", station.azimuth_zero_sigma_rad, true);
  CheckSigma(station.id, "level_sigma_rad", station.level_sigma_rad, true);
  CheckSigma(station.id, "position_sigma_m", station.position_sigma_m, true);
  std::vector<double> times;
  for (const DirectionSample& s : station.samples) {
    if (!std::isfinite(s.azimuth_rad) || !std::isfinite(s.elevation_rad)) {
      throw InvalidArgumentError(fmt::format("station '{}' sample at {} s", station.id, s.time_s),
                                 "finite azimuth and elevation",
                                 fmt::format("{}, {}", s.azimuth_rad, s.elevation_rad));
    }
    times.push_back(s.time_s);
    model.azimuth_elevation_.emplace_back(s.azimuth_rad, s.elevation_rad);
  }
  CheckStrictlyIncreasing(times, fmt::format("station '{}' sample times", station.id));
  model.times_s_ = std::move(times);
  UnwrapAzimuths(model.azimuth_elevation_);
  const Eigen::Vector2d variance(station.sigma_azimuth_rad * station.sigma_azimuth_rad,
                                 station.sigma_elevation_rad * station.sigma_elevation_rad);
  model.noise_covariance_.assign(model.times_s_.size(), variance.asDiagonal());
  model.position_in_site_ = PointInSiteOf(station.position, site);
  model.local_from_site_ = LocalFromSite(site, model.position_in_site_);
  // Constant errors: position (3, site axes), azimuth zero, tilt about east and north.
  Eigen::VectorXd sigma(6);
  sigma << Eigen::Vector3d::Constant(station.position_sigma_m), station.azimuth_zero_sigma_rad,
      station.level_sigma_rad, station.level_sigma_rad;
  model.systematic_covariance_ = sigma.array().square().matrix().asDiagonal();
  return model;
}

StationModel StationModel::FromCamera(const CameraStation& station, const geo::SiteFrame& site) {
  StationModel model;
  model.id_ = station.id;
  model.camera_ = true;
  CheckSigma(station.id, "image_sigma_m", station.image_sigma_m, false);
  const Eigen::Matrix<double, 6, 6>& c = station.orientation_covariance;
  const double scale = std::max(c.cwiseAbs().maxCoeff(), 1e-300);
  if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(c).eigenvalues().minCoeff() <
          -1e-9 * scale) {
    throw InvalidArgumentError(fmt::format("station '{}' orientation_covariance", station.id),
                               "a symmetric positive semi-definite 6x6 matrix",
                               "a matrix that is not");
  }
  model.systematic_covariance_ = c;
  model.cam_from_site_ = station.cam_from_site.rotation.normalized().toRotationMatrix();
  model.position_in_site_ = station.cam_from_site.OriginOfBInA();
  model.local_from_site_ = LocalFromSite(site, model.position_in_site_);
  const Eigen::Matrix3d local_from_cam = model.local_from_site_ * model.cam_from_site_.transpose();
  auto azimuth_elevation = [&](const Eigen::Vector2d& point_in_image, double time_s) {
    const camera::RayResult ray = station.camera.CamFromImage(point_in_image);
    if (!ray.ok()) {
      throw GeometryError(fmt::format(
          "station '{}' image point ({:.6g}, {:.6g}) m at {} s has no ray through the camera "
          "model (undistortion did not converge)",
          station.id, point_in_image.x(), point_in_image.y(), time_s));
    }
    return AzimuthElevationOf(local_from_cam * ray.ray_in_cam);
  };
  // The image noise reaches the angles through ∂(az, el)/∂(image point), by central differences
  // (the inverse distortion has no closed form); a step of 1e-7 m keeps both truncation and
  // rounding far below the image noise.
  constexpr double kStep_m = 1e-7;
  const double variance = station.image_sigma_m * station.image_sigma_m;
  std::vector<double> times;
  for (const ImageSample& s : station.samples) {
    if (!s.point_in_image_m.allFinite()) {
      throw InvalidArgumentError(fmt::format("station '{}' sample at {} s", station.id, s.time_s),
                                 "a finite image point", "a non-finite one");
    }
    times.push_back(s.time_s);
    model.azimuth_elevation_.push_back(azimuth_elevation(s.point_in_image_m, s.time_s));
    Eigen::Matrix2d jacobian;
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step[axis] = kStep_m;
      Eigen::Vector2d difference = azimuth_elevation(s.point_in_image_m + step, s.time_s) -
                                   azimuth_elevation(s.point_in_image_m - step, s.time_s);
      difference.x() = WrappedAngle(difference.x());
      jacobian.col(axis) = difference / (2.0 * kStep_m);
    }
    model.noise_covariance_.push_back(variance * jacobian * jacobian.transpose());
  }
  CheckStrictlyIncreasing(times, fmt::format("station '{}' sample times", station.id));
  model.times_s_ = std::move(times);
  UnwrapAzimuths(model.azimuth_elevation_);
  return model;
}

std::optional<Ray> StationModel::Observe(int index, double time_s, double epoch_spacing_s,
                                         const TrackOptions& options) const {
  const auto after = std::lower_bound(times_s_.begin(), times_s_.end(), time_s);
  const std::ptrdiff_t next = after - times_s_.begin();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(times_s_.size());
  // A simultaneous sample: the nearer of the two neighbours.
  for (const std::ptrdiff_t k : {next - 1, next}) {
    if (k >= 0 && k < count && std::abs(times_s_[k] - time_s) <= options.simultaneity_tolerance_s) {
      Ray ray;
      ray.station = index;
      ray.azimuth_elevation = azimuth_elevation_[k];
      ray.noise_covariance = noise_covariance_[k];
      ray.smoothing_noise_covariance = ray.noise_covariance;
      return ray;
    }
  }
  // Cubic Lagrange interpolation through two samples before and two after.
  const std::ptrdiff_t first = next - 2;
  if (first < 0 || next + 1 >= count) return std::nullopt;
  if (times_s_[next + 1] - times_s_[first] > options.max_interpolation_span_s) return std::nullopt;
  Ray ray;
  ray.station = index;
  ray.interpolated = true;
  double omega = 1.0;
  for (std::ptrdiff_t k = first; k <= next + 1; ++k) {
    double weight = 1.0;
    for (std::ptrdiff_t m = first; m <= next + 1; ++m) {
      if (m != k) weight *= (time_s - times_s_[m]) / (times_s_[k] - times_s_[m]);
    }
    omega *= time_s - times_s_[k];
    ray.azimuth_elevation += weight * azimuth_elevation_[k];
    ray.noise_covariance += weight * weight * noise_covariance_[k];
  }
  const double truncation = std::abs(omega) / 24.0 * options.angular_fourth_derivative_rad_s4;
  ray.noise_covariance += Eigen::Matrix2d::Identity() * truncation * truncation;
  const double share = std::max(1.0, (times_s_[next] - times_s_[next - 1]) / epoch_spacing_s);
  ray.smoothing_noise_covariance =
      share * 0.5 * (noise_covariance_[next - 1] + noise_covariance_[next]) +
      Eigen::Matrix2d::Identity() * truncation * truncation;
  return ray;
}

Eigen::Matrix<double, 2, 3> StationModel::PointJacobian(
    const Eigen::Vector3d& point_in_site) const {
  return AzimuthElevationJacobian(local_from_site_ * (point_in_site - position_in_site_)) *
         local_from_site_;
}

Eigen::MatrixXd StationModel::SystematicJacobian(const Eigen::Vector3d& point_in_site,
                                                 const Eigen::Vector2d& azimuth_elevation) const {
  const Eigen::Matrix<double, 2, 3> point = PointJacobian(point_in_site);
  const Eigen::Vector3d d_local = DirectionOfAzimuthElevation(azimuth_elevation);
  const Eigen::Matrix<double, 2, 3> direction = AzimuthElevationJacobian(d_local);
  Eigen::MatrixXd g(2, 6);
  if (camera_) {
    // An error δ of the resected rotation (R̂ = exp([δ]×)·R) turns the computed direction by
    // R̂ᵀ·[d_cam]×·δ; an error of the centre moves the ray's origin as the target's opposite.
    const Eigen::Vector3d d_cam = cam_from_site_ * local_from_site_.transpose() * d_local;
    g.leftCols<3>() = direction * local_from_site_ * cam_from_site_.transpose() * Skew(d_cam);
    g.rightCols<3>() = point;
  } else {
    // Position error: as the camera's centre. Azimuth zero adds to the azimuth. A tilt t of the
    // vertical axis reads the direction d as d − t × d = d + [d]×·t (t about east and north).
    g.leftCols<3>() = point;
    g.col(3) << 1.0, 0.0;
    g.rightCols<2>() = (direction * Skew(d_local)).leftCols<2>();
  }
  return g;
}

}  // namespace rtcal::range
