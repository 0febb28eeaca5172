#include "rtcal/core/geometry.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {

Eigen::Matrix3d CamFromWorldLookingAt(const Eigen::Vector3d& centre,
                                      const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d reference =
      std::abs(z.z()) > 0.999 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x = z.cross(reference).normalized();
  const Eigen::Vector3d y = z.cross(x);  // completes a right-handed frame: y downward in the image
  Eigen::Matrix3d cam_from_world;
  cam_from_world << x.transpose(), y.transpose(), z.transpose();
  return cam_from_world;
}

Eigen::Vector3d NearestPointToRays(const std::vector<Eigen::Vector3d>& origins,
                                   const std::vector<Eigen::Vector3d>& directions) {
  if (origins.size() != directions.size()) {
    throw InvalidArgumentError("directions", fmt::format("one per origin ({})", origins.size()),
                               fmt::format("{}", directions.size()));
  }
  if (origins.size() < 2) {
    throw GeometryError(fmt::format(
        "nearest point to rays: {} ray(s) given; a point needs at least 2", origins.size()));
  }
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < origins.size(); ++k) {
    const Eigen::Matrix3d projector =
        Eigen::Matrix3d::Identity() - directions[k] * directions[k].transpose();
    normal += projector;
    right += projector * origins[k];
  }
  // Parallel rays leave the normal matrix singular along them; its smallest eigenvalue is about
  // the squared angle between the rays. 1e-12 is an angle of about 1e-6 rad.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(normal, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d eigenvalues = eigen.eigenvalues();
  if (!(eigenvalues.minCoeff() > 1e-12 * eigenvalues.maxCoeff()) || !right.allFinite()) {
    throw GeometryError(fmt::format(
        "nearest point to rays: the {} rays are parallel or not finite (normal matrix eigenvalues "
        "{:.3g}, {:.3g}, {:.3g}; a point needs rays at an angle)",
        origins.size(), eigenvalues.x(), eigenvalues.y(), eigenvalues.z()));
  }
  return normal.ldlt().solve(right);
}

double LargestAngleBetween(const std::vector<Eigen::Vector3d>& directions) {
  double largest = 0.0;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    for (std::size_t j = i + 1; j < directions.size(); ++j) {
      largest = std::max(largest, std::atan2(directions[i].cross(directions[j]).norm(),
                                             directions[i].dot(directions[j])));
    }
  }
  return largest;
}

}  // namespace rtcal
