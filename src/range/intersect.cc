#include "range/intersect.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"

namespace rtcal::range {
namespace {

// Elevations this close to ±90° leave the azimuth undetermined: the observation equations are
// singular there.
constexpr double kMaxElevation_rad = 89.5 * kDegree;

std::string Where(double time_s) { return fmt::format("epoch {:.6f} s", time_s); }

}  // namespace

TrackPoint IntersectRays(const std::vector<StationModel>& stations, const std::vector<Ray>& rays,
                         double time_s, const TrackOptions& options) {
  if (rays.size() < 2) {
    throw GeometryError(
        fmt::format("{}: {} station(s) see the target; an intersection needs at least 2",
                    Where(time_s), rays.size()));
  }
  std::vector<Eigen::Vector3d> origins;
  std::vector<Eigen::Vector3d> directions;
  for (const Ray& ray : rays) {
    const StationModel& station = stations[ray.station];
    origins.push_back(station.position_in_site());
    directions.push_back(station.local_from_site().transpose() *
                         DirectionOfAzimuthElevation(ray.azimuth_elevation));
  }
  const double max_angle = LargestAngleBetween(directions);
  if (max_angle < options.min_intersection_angle_rad) {
    throw GeometryError(fmt::format(
        "{}: the rays are near-parallel (largest angle between two rays {:.4f}°, at least {:.4f}° "
        "needed): the distance along them is undetermined",
        Where(time_s), max_angle / kDegree, options.min_intersection_angle_rad / kDegree));
  }
  Eigen::Vector3d point = NearestPointToRays(origins, directions);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    if ((point - origins[k]).dot(directions[k]) <= 0.0) {
      throw GeometryError(fmt::format("{}: the rays meet behind station '{}'", Where(time_s),
                                      stations[rays[k].station].id()));
    }
  }

  // Gauss–Newton on the observation equations; each ray weighted by the inverse of its full
  // covariance, re-evaluated at the current point (the constant errors' Jacobian depends on it).
  struct Linearised {
    Eigen::Matrix<double, 2, 3> a;
    Eigen::Matrix2d weight;
    Eigen::MatrixXd g;
    Eigen::Vector2d residual;
  };
  std::vector<Linearised> lin(rays.size());
  Eigen::Matrix3d normal;
  auto linearise = [&] {
    normal.setZero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < rays.size(); ++k) {
      const StationModel& station = stations[rays[k].station];
      const Eigen::Vector3d d_local =
          station.local_from_site() * (point - station.position_in_site());
      const Eigen::Vector2d computed = AzimuthElevationOf(d_local);
      if (std::abs(computed.y()) > kMaxElevation_rad) {
        throw GeometryError(fmt::format(
            "{}: the target is {:.2f}° from the zenith of station '{}'; azimuth is undetermined "
            "there (at most {:.1f}° elevation)",
            Where(time_s), 90.0 - std::abs(computed.y()) / kDegree, station.id(),
            kMaxElevation_rad / kDegree));
      }
      Linearised& l = lin[k];
      l.a = station.PointJacobian(point);
      l.g = station.SystematicJacobian(point, rays[k].azimuth_elevation);
      const Eigen::Matrix2d covariance =
          rays[k].noise_covariance + l.g * station.systematic_covariance() * l.g.transpose();
      l.weight = covariance.inverse();
      l.residual = rays[k].azimuth_elevation - computed;
      l.residual.x() = WrappedAngle(l.residual.x());
      normal += l.a.transpose() * l.weight * l.a;
      rhs += l.a.transpose() * l.weight * l.residual;
    }
    return rhs;
  };
  linearise();  // the geometry's conditioning at the start
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> check(normal);
  if (!(check.eigenvalues().minCoeff() > 1e-12 * check.eigenvalues().maxCoeff())) {
    throw GeometryError(fmt::format(
        "{}: the normal equations of the intersection are singular (eigenvalues {:.3g} … {:.3g})",
        Where(time_s), check.eigenvalues().minCoeff(), check.eigenvalues().maxCoeff()));
  }
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const Eigen::Vector3d step = normal.ldlt().solve(linearise());
    point += step;
    if (!point.allFinite()) {
      throw SolveError(
          fmt::format("{}: the intersection diverged (non-finite point)", Where(time_s)));
    }
    if (step.norm() < 1e-9 * std::max(1.0, point.norm())) break;
  }
  linearise();  // at the solution

  TrackPoint result;
  result.time_s = time_s;
  result.position_in_site = point;
  result.covariance_m2 = normal.inverse();
  Eigen::Matrix3d systematic_information = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d smoothing_information = Eigen::Matrix3d::Zero();
  double vtpv = 0.0;
  double range_sum = 0.0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const StationModel& station = stations[rays[k].station];
    const Linearised& l = lin[k];
    const Eigen::Matrix<double, 3, 2> atp = l.a.transpose() * l.weight;
    systematic_information +=
        atp * l.g * station.systematic_covariance() * l.g.transpose() * atp.transpose();
    smoothing_information += atp * rays[k].smoothing_noise_covariance * atp.transpose();
    vtpv += l.residual.dot(l.weight * l.residual);
    range_sum += (point - station.position_in_site()).norm();
    result.station_ids.push_back(station.id());
    if (rays[k].interpolated) ++result.interpolated;
  }
  result.systematic_covariance_m2 =
      result.covariance_m2 * systematic_information * result.covariance_m2;
  result.smoothing_covariance_m2 =
      result.covariance_m2 * smoothing_information * result.covariance_m2;
  result.stations = static_cast<int>(rays.size());
  result.redundancy = 2 * result.stations - 3;
  result.sigma0 = std::sqrt(vtpv / result.redundancy);
  result.max_intersection_angle_rad = max_angle;
  result.mean_range_m = range_sum / static_cast<double>(rays.size());
  return result;
}

}  // namespace rtcal::range
