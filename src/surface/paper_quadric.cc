#include "rtcal/surface/paper_quadric.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::surface {
namespace {

constexpr int kUnknowns = 9;  // A … I; J is fixed to 1.

// Gauss–Doolittle forward solution of the augmented normal equations, as tabulated in Table III.
// Written out rather than taken from Eigen because the paper prints the unpivoted reduced and
// divided rows, which no pivoting LU/LDLT exposes.
void GaussDoolittle(PaperNormalEquations& equations) {
  const auto& n = equations.augmented;
  auto& reduced = equations.reduced;
  auto& divided = equations.divided;
  reduced.setZero();
  divided.setZero();
  for (int k = 0; k < 10; ++k) {
    for (int j = k; j < 10; ++j) {
      double value = n(k, j);
      for (int i = 0; i < k; ++i) value -= reduced(i, k) * divided(i, j);
      reduced(k, j) = value;
    }
    if (k < kUnknowns && !(reduced(k, k) > 1e-13 * n(k, k))) {
      throw GeometryError(fmt::format(
          "quadric normal equations are singular at unknown {} (pivot {:.3g}): the points do not "
          "determine a general quadric with constant term 1 (too few, coplanar, on a conic, or a "
          "surface through the origin)",
          "ABCDEFGHI"[k], reduced(k, k)));
    }
    for (int j = k; j < 10; ++j) divided(k, j) = reduced(k, j) / reduced(k, k);
  }
}

// Order of the eigenpairs as the paper lists them: the two lateral roots (largest magnitude)
// ascending, then the axial root (smallest magnitude).
std::array<int, 3> PaperEigenOrder(const Eigen::Vector3d& values) {
  std::array<int, 3> order{0, 1, 2};
  const int axial = static_cast<int>(
      std::min_element(order.begin(), order.end(),
                       [&](int a, int b) { return std::abs(values[a]) < std::abs(values[b]); }) -
      order.begin());
  std::swap(order[axial], order[2]);
  if (values[order[0]] > values[order[1]]) std::swap(order[0], order[1]);
  return order;
}

// Solves the singular homogeneous system (equation 16) as the paper does: eliminate between two
// of its equations, i.e. the cross product of two rows; of the three pairs the one with the largest
// cross product is the best conditioned (the paper's pair for λ3 is rows 1 and 2).
Eigen::Vector3d NullVectorByElimination(const Eigen::Matrix3d& singular) {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& pair : pairs) {
    const Eigen::Vector3d candidate =
        singular.row(pair[0]).transpose().cross(singular.row(pair[1]).transpose());
    if (candidate.norm() > best.norm()) best = candidate;
  }
  if (best.norm() == 0.0) {
    throw GeometryError("the quadratic form has a repeated eigenvalue: its axes are undetermined");
  }
  return best.normalized();
}

}  // namespace

Eigen::Vector3d CharacteristicCubicRoots(const Eigen::Vector3d& abc) {
  // Depressed cubic t³ + p t + q with λ = t − a/3; three real roots need p ≤ 0 and are then
  // 2√(−p/3) cos((θ − 2πk)/3) − a/3 with cos θ = (3q / 2p) √(−3/p) (Viète).
  const double a = abc[0], b = abc[1], c = abc[2];
  const double p = b - a * a / 3;
  const double q = 2 * a * a * a / 27 - a * b / 3 + c;
  const double scale = std::max({1.0, std::abs(a), std::abs(b), std::abs(c)});
  const double raw_cos_theta = p < 0 ? 3 * q / (2 * p) * std::sqrt(-3 / p) : 1.0;
  // |cos θ| > 1: a negative discriminant, one real root.
  if (!std::isfinite(p) || !std::isfinite(q) || p > 1e-14 * scale ||
      std::abs(raw_cos_theta) > 1 + 1e-9) {
    throw InvalidArgumentError("characteristic cubic", "one with three real roots",
                               fmt::format("λ³ + {} λ² + {} λ + {}", a, b, c));
  }
  const double radius = 2 * std::sqrt(-p / 3);
  const double cos_theta = std::clamp(raw_cos_theta, -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  Eigen::Vector3d roots;
  for (int k = 0; k < 3; ++k) {
    double x = radius * std::cos((theta - 2 * kPi * k) / 3) - a / 3;
    for (int iteration = 0; iteration < 20; ++iteration) {
      const double f = ((x + a) * x + b) * x + c;
      const double derivative = (3 * x + 2 * a) * x + b;
      if (derivative == 0.0) break;
      const double step = f / derivative;
      x -= step;
      if (std::abs(step) <= 1e-15 * std::max(1.0, std::abs(x))) break;
    }
    roots[k] = x;
  }
  std::sort(roots.data(), roots.data() + 3);
  return roots;
}

double PaperNormalEquations::PrintedScale(int row, int column) {
  const bool quadratic_row = row < 6;
  const bool quadratic_column = column < 6;
  if (quadratic_row && quadratic_column) return 1e-6;
  if (quadratic_row || quadratic_column) return 1e-3;
  return 1.0;
}

PaperQuadricFit FitQuadricPaper(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < kUnknowns) {
    throw GeometryError(
        fmt::format("the paper's quadric fit needs at least 9 points for its 9 unknowns, got {}",
                    points.size()));
  }
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) {
      throw InvalidArgumentError("point coordinates", "finite", "a non-finite coordinate");
    }
  }
  PaperQuadricFit fit;
  auto& augmented = fit.normal_equations.augmented;
  augmented.setZero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Matrix<double, 10, 1> m = QuadricMonomials<double>(p);
    augmented.noalias() += m * m.transpose();
  }
  GaussDoolittle(fit.normal_equations);

  // Back substitution on the divided rows (the paper's "backward solution").
  const auto& divided = fit.normal_equations.divided;
  Eigen::Matrix<double, kUnknowns, 1> a;
  for (int k = kUnknowns - 1; k >= 0; --k) {
    double value = -divided(k, 9);
    for (int j = k + 1; j < kUnknowns; ++j) value -= divided(k, j) * a[j];
    a[k] = value;
  }
  fit.quadric.coefficients << a, 1.0;
  fit.residuals.resize(static_cast<Eigen::Index>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    fit.residuals[static_cast<Eigen::Index>(i)] = fit.quadric.Evaluate(points[i]);
  }
  return fit;
}

PaperStandardPosition StandardPositionPaper(const Quadric& quadric) {
  const QuadricCoefficients& c = quadric.coefficients;
  PaperStandardPosition result;
  double constant = c[9];
  for (int k = 0; k < 3; ++k) {
    const double a = c[k];
    const double b = c[6 + k];
    if (a == 0.0) {
      throw GeometryError(fmt::format(
          "cannot complete the square on axis {}: its squared coefficient is 0", "xyz"[k]));
    }
    // a x² + b x = a (x + b/2a)² − b²/4a  →  X = x + b/2a.
    result.translation[k] = -b / (2 * a);
    constant -= b * b / (4 * a);
  }
  result.constant_k = constant;

  const Eigen::Matrix3d m = quadric.QuadraticForm();
  // |M − λI| = −(λ³ + aλ² + bλ + c): a = −trace, b = sum of principal 2×2 minors, c = −det.
  const double minors = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1) + m(0, 0) * m(2, 2) -
                        m(0, 2) * m(2, 0) + m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  result.characteristic_polynomial << -m.trace(), minors, -m.determinant();
  const Eigen::Vector3d roots = CharacteristicCubicRoots(result.characteristic_polynomial);
  const std::array<int, 3> order = PaperEigenOrder(roots);
  for (int k = 0; k < 3; ++k) {
    result.eigenvalues[k] = roots[order[k]];
    Eigen::Vector3d column =
        NullVectorByElimination(m - roots[order[k]] * Eigen::Matrix3d::Identity());
    Eigen::Index largest = 0;
    column.cwiseAbs().maxCoeff(&largest);
    if (column[largest] < 0) column = -column;
    result.p.col(k) = column;
  }
  result.determinant = result.p.determinant();
  if (result.determinant < 0) {
    result.p.col(1) = -result.p.col(1);
    result.reflection_corrected = true;
  }
  return result;
}

}  // namespace rtcal::surface
