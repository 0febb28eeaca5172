#include "surface/thin_plate_spline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <Eigen/LU>
#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::surface::internal {
namespace {

// r^2 log r written with the squared distance, so no square root is taken: r^2 log r =
// 0.5 r^2 log r^2. The limit at r = 0 is 0.
double Kernel(double r_squared) {
  return r_squared > 0.0 ? 0.5 * r_squared * std::log(r_squared) : 0.0;
}

}  // namespace

// Hand-written because OpenCV's core and imgproc (the parts rtcal links) have no scattered-data
// interpolator — cv::remap/resize need a regular grid — and the system is small enough (at most
// 2003 unknowns after binning) for one dense LU factorisation with Eigen.
ThinPlateSpline::ThinPlateSpline(const std::vector<Eigen::Vector2d>& nodes_m,
                                 const std::vector<double>& values, double scale_m, double lambda)
    : scale_m_(scale_m) {
  const Eigen::Index n = static_cast<Eigen::Index>(nodes_m.size());
  nodes_.reserve(nodes_m.size());
  for (const Eigen::Vector2d& p : nodes_m) nodes_.push_back(p / scale_m);

  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      const double k = Kernel((nodes_[i] - nodes_[j]).squaredNorm());
      system(i, j) = k;
      system(j, i) = k;
    }
    system(i, i) = lambda;
    system(i, n) = system(n, i) = 1.0;
    system(i, n + 1) = system(n + 1, i) = nodes_[i].x();
    system(i, n + 2) = system(n + 2, i) = nodes_[i].y();
    rhs(i) = values[static_cast<std::size_t>(i)];
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(system);
  const Eigen::VectorXd solution = lu.solve(rhs);
  // PartialPivLU does not report singularity; a singular or badly conditioned system shows as a
  // solution that is not finite or does not reproduce the right-hand side.
  const double residual = (system * solution - rhs).norm();
  if (!solution.allFinite() || !(residual <= 1e-6 * (1.0 + rhs.norm()))) {
    throw SolveError(fmt::format(
        "thin-plate spline over {} nodes is singular (residual {:.3g}); the points must not all "
        "lie on one line",
        n, residual));
  }
  weights_ = solution.head(n);
  affine_ = solution.tail<3>();
}

double ThinPlateSpline::Evaluate(const Eigen::Vector2d& point_m) const {
  const Eigen::Vector2d p = point_m / scale_m_;
  double value = affine_(0) + affine_(1) * p.x() + affine_(2) * p.y();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    value += weights_(static_cast<Eigen::Index>(k)) * Kernel((p - nodes_[k]).squaredNorm());
  }
  return value;
}

// A dense solve costs O(n^3): 2000 nodes take well under a second, 20000 would take minutes.
// Averaging neighbours into bins no wider than the spacing the map can show loses nothing a
// contour map at a usable interval would draw.
void BinScatteredPoints(std::vector<Eigen::Vector2d>& positions_m, std::vector<double>& values,
                        int max_nodes) {
  if (static_cast<int>(positions_m.size()) <= max_nodes) return;
  const int bins_per_side =
      std::max(1, static_cast<int>(std::sqrt(static_cast<double>(max_nodes))));
  const Eigen::Map<const Eigen::Matrix2Xd> all(positions_m.front().data(), 2,
                                               static_cast<Eigen::Index>(positions_m.size()));
  const Eigen::Vector2d lo = all.rowwise().minCoeff(), hi = all.rowwise().maxCoeff();
  const Eigen::Vector2d size = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  struct Sum {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    double value = 0.0;
    int count = 0;
  };
  std::map<std::pair<int, int>, Sum> bins;  // ordered, so the result does not depend on hashing
  for (std::size_t k = 0; k < positions_m.size(); ++k) {
    const Eigen::Vector2d cell = (positions_m[k] - lo).cwiseQuotient(size) * bins_per_side;
    const int i = std::clamp(static_cast<int>(cell.x()), 0, bins_per_side - 1);
    const int j = std::clamp(static_cast<int>(cell.y()), 0, bins_per_side - 1);
    Sum& sum = bins[{i, j}];
    sum.position += positions_m[k];
    sum.value += values[k];
    ++sum.count;
  }
  positions_m.clear();
  values.clear();
  for (const auto& [cell, sum] : bins) {
    positions_m.push_back(sum.position / sum.count);
    values.push_back(sum.value / sum.count);
  }
}

}  // namespace rtcal::surface::internal
