#pragma once

// A simulated paneled reflector with known per-panel misalignments, for the panel tests.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/surface/panels.h"
#include "rtcal/surface/paraboloid.h"

#include "synthetic_dish.h"

namespace rtcal::testing {

// The true motion of one panel along the surface normal: piston + tilt·(u, v) + bending·|uv|².
struct PanelMotion {
  double piston_m = 0;
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();  // m/m along dish x, y
  double bending_per_m = 0;

  double At(const Eigen::Vector2d& uv) const {
    return piston_m + tilt.dot(uv) + bending_per_m * uv.squaredNorm();
  }
};

// One target stuck to a panel: its place on the true paraboloid (dish frame of the truth).
struct PanelTarget {
  int panel = 0;
  Eigen::Vector3d on_surface_in_dish = Eigen::Vector3d::Zero();
};

struct PanelDish {
  DishScenario dish;  // the 12 m f/D 0.4 reflector, placed and tilted in the data frame
  surface::PanelLayout layout;
  std::vector<PanelMotion> truth;
  std::vector<PanelTarget> targets;
};

// 3 rings (8/16/24 sectors) over the 12 m aperture, pistons and tilts of 0.2–1 mm (per metre)
// either sign, `per_panel` targets uniform over each panel's area.
inline PanelDish MakePanelDish(std::mt19937& rng, int per_panel = 30, double bending_m = 0) {
  PanelDish out;
  out.dish.vertex_m = Eigen::Vector3d(0.3, -0.2, 1.5);
  // Tilted about x only: the truth's dish x is then the data's x projected onto the aperture,
  // the azimuth the panel frame takes (WithDataAzimuth).
  out.dish.tilt_x_rad = 0.02;
  out.dish.noise_m = 0.1e-3;
  out.layout = surface::RingSectorLayout({0.0, 2.0, 4.0, 6.0}, {8, 16, 24});
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto signed_size = [&](double low, double high) {
    return (unit(rng) < 0.5 ? -1 : 1) * (low + (high - low) * unit(rng));
  };
  const double f = out.dish.focal_length_m;
  for (std::size_t k = 0; k < out.layout.panels.size(); ++k) {
    PanelMotion m;
    m.piston_m = signed_size(0.2e-3, 1e-3);
    m.tilt = Eigen::Vector2d(signed_size(0.2e-3, 1e-3), signed_size(0.2e-3, 1e-3));
    m.bending_per_m = bending_m == 0 ? 0 : signed_size(0.2 * bending_m, bending_m);
    out.truth.push_back(m);
    const surface::RingSector& s = out.layout.panels[k].sector;
    for (int i = 0; i < per_panel; ++i) {
      const double ri2 = s.inner_radius_m * s.inner_radius_m;
      const double r = std::sqrt(ri2 + unit(rng) * (s.outer_radius_m * s.outer_radius_m - ri2));
      const double a = s.start_azimuth_rad + unit(rng) * (s.end_azimuth_rad - s.start_azimuth_rad);
      const double x = r * std::cos(a), y = r * std::sin(a);
      out.targets.push_back(
          {static_cast<int>(k), Eigen::Vector3d(x, y, (x * x + y * y) / (4 * f))});
    }
  }
  return out;
}

// The surface's own displacement of a target along the normal (besides its panel's motion):
// zero by default; a re-measurement adds the adjusters' corrections here.
using ExtraMotion = std::vector<double>;

// The targets measured with fresh noise (isotropic covariance `noise_m`²): each displaced along
// the true normal by its panel's motion (about the panel centroid) plus `extra[i]`.
inline MeasuredPoints MeasurePanelDish(const PanelDish& d, std::mt19937& rng,
                                       const ExtraMotion& extra = {}, bool covariances = true) {
  const surface::Paraboloid truth = TruthOf(d.dish);
  std::normal_distribution<double> noise(0.0, d.dish.noise_m);
  const double f = d.dish.focal_length_m;
  MeasuredPoints points;
  for (std::size_t i = 0; i < d.targets.size(); ++i) {
    const PanelTarget& t = d.targets[i];
    const Eigen::Vector3d& q = t.on_surface_in_dish;
    const Eigen::Vector2d uv = q.head<2>() - d.layout.panels[t.panel].Centre();
    const Eigen::Vector3d normal =
        Eigen::Vector3d(-q.x() / (2 * f), -q.y() / (2 * f), 1).normalized();
    const double offset = d.truth[t.panel].At(uv) + (extra.empty() ? 0.0 : extra[i]) + noise(rng);
    MeasuredPoint p;
    p.id = "T" + std::to_string(i + 1);
    p.position_m = truth.vertex_m + truth.data_from_dish * (q + offset * normal);
    if (covariances) {
      p.covariance_m2 = Eigen::Matrix3d::Identity() * d.dish.noise_m * d.dish.noise_m;
    }
    points.push_back(p);
  }
  return points;
}

}  // namespace rtcal::testing
