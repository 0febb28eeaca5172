#pragma once

// Private: a thin-plate smoothing spline over scattered 2-D data, for the error map.

#include <vector>

#include <Eigen/Core>

namespace rtcal::surface::internal {

// f(p) = a0 + a1 u + a2 v + sum_k w_k phi(|p - c_k|), phi(r) = r^2 log r, with p = (u, v) the
// position divided by `scale_m` (so the kernel is O(1) whatever the dish size). The weights solve
//
//   [ K + lambda I   P ] [ w ]   [ z ]
//   [ P^T            0 ] [ a ] = [ 0 ],   K_ij = phi(|c_i - c_j|), P_i = (1, u_i, v_i),
//
// the smoothing spline that minimises sum (z_i - f(c_i))^2 + lambda * bending energy (Wahba 1990,
// sec. 2.4). lambda = 0 interpolates.
class ThinPlateSpline {
 public:
  // `nodes_m` (x, y) in metres with their values `values`; `scale_m` > 0 normalises positions.
  // Throws SolveError when the system is singular (callers reject collinear nodes beforehand).
  ThinPlateSpline(const std::vector<Eigen::Vector2d>& nodes_m, const std::vector<double>& values,
                  double scale_m, double lambda);

  double Evaluate(const Eigen::Vector2d& point_m) const;

 private:
  std::vector<Eigen::Vector2d> nodes_;  // normalised
  Eigen::VectorXd weights_;
  Eigen::Vector3d affine_;
  double scale_m_;
};

// Averages points (position and value) over square bins so that at most `max_nodes` remain; the
// bins split the points' bounding box into floor(sqrt(max_nodes)) bins per side.
// Returns the input unchanged when it already has at most `max_nodes` points.
void BinScatteredPoints(std::vector<Eigen::Vector2d>& positions_m, std::vector<double>& values,
                        int max_nodes);

}  // namespace rtcal::surface::internal
