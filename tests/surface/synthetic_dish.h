#pragma once

// Synthetic reflectors with known truth for the surface tests.

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "rtcal/core/measured_point.h"
#include "rtcal/surface/paraboloid.h"

namespace rtcal::testing {

struct DishScenario {
  double focal_length_m = 4.8;  // a 12 m dish, f/D = 0.4
  double radius_m = 6.0;
  double inner_radius_m = 0.0;  // > 0: an annulus
  double min_x_m = -1e9;        // > −radius: an off-axis patch x ≥ min_x_m
  Eigen::Vector3d vertex_m{0.3, -0.2, 1.5};
  double tilt_x_rad = 0.0;
  double tilt_y_rad = 0.0;
  int points = 300;
  double noise_m = 0.5e-3;  // along the surface normal
  int blunders = 0;
  double blunder_m = 30e-3;
};

inline surface::Paraboloid TruthOf(const DishScenario& s) {
  surface::Paraboloid truth;
  truth.vertex_m = s.vertex_m;
  const Eigen::Matrix3d rx =
      Eigen::AngleAxisd(s.tilt_x_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d ry =
      Eigen::AngleAxisd(s.tilt_y_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  truth.data_from_dish = ry * rx;
  truth.focal_length_m = s.focal_length_m;
  return truth;
}

// Points on the true paraboloid, displaced along the normal by Gaussian noise; the first
// `blunders` points get `blunder_m` more. Each point carries its isotropic covariance.
inline MeasuredPoints MakeDish(const DishScenario& s, std::mt19937& rng) {
  const surface::Paraboloid truth = TruthOf(s);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, s.noise_m);
  MeasuredPoints points;
  while (static_cast<int>(points.size()) < s.points) {
    // Uniform over the aperture area.
    const double r =
        std::sqrt(s.inner_radius_m * s.inner_radius_m +
                  unit(rng) * (s.radius_m * s.radius_m - s.inner_radius_m * s.inner_radius_m));
    const double phi = 2 * M_PI * unit(rng);
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    if (x < s.min_x_m) continue;
    const double f = s.focal_length_m;
    const Eigen::Vector3d on_surface(x, y, (x * x + y * y) / (4 * f));
    const Eigen::Vector3d normal = Eigen::Vector3d(-x / (2 * f), -y / (2 * f), 1).normalized();
    double offset = noise(rng);
    if (static_cast<int>(points.size()) < s.blunders) offset += s.blunder_m;
    MeasuredPoint p;
    p.id = "P" + std::to_string(points.size() + 1);
    p.position_m = truth.vertex_m + truth.data_from_dish * (on_surface + offset * normal);
    p.covariance_m2 = Eigen::Matrix3d::Identity() * s.noise_m * s.noise_m;
    points.push_back(p);
  }
  return points;
}

}  // namespace rtcal::testing
