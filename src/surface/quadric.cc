#include "rtcal/surface/quadric.h"

#include <cmath>

#include <Eigen/LU>

namespace rtcal::surface {

double Quadric::Evaluate(const Eigen::Vector3d& p) const {
  return coefficients.dot(QuadricMonomials<double>(p));
}

Eigen::Matrix3d Quadric::QuadraticForm() const {
  const QuadricCoefficients& c = coefficients;
  Eigen::Matrix3d m;
  m << c[0], c[3] / 2, c[4] / 2,  //
      c[3] / 2, c[1], c[5] / 2,   //
      c[4] / 2, c[5] / 2, c[2];
  return m;
}

Eigen::Vector3d Quadric::Gradient(const Eigen::Vector3d& p) const {
  return 2.0 * QuadraticForm() * p + LinearPart();
}

std::optional<Eigen::Vector3d> Quadric::Centre(double relative_tolerance) const {
  const Eigen::Matrix3d m = QuadraticForm();
  const double norm = m.norm();
  if (!(std::abs(m.determinant()) > relative_tolerance * norm * norm * norm)) return std::nullopt;
  return Eigen::Vector3d(-0.5 * m.partialPivLu().solve(LinearPart()));
}

Quadric Quadric::InFrame(const Eigen::Vector3d& origin, double scale) const {
  // p = origin + p'/s: f = (p'/s)ᵀ M (p'/s) + (2 M origin + b)ᵀ p'/s + f(origin).
  const Eigen::Matrix3d m = QuadraticForm() / (scale * scale);
  const Eigen::Vector3d b = Gradient(origin) / scale;
  Quadric out;
  out.coefficients << m(0, 0), m(1, 1), m(2, 2), 2 * m(0, 1), 2 * m(0, 2), 2 * m(1, 2), b.x(),
      b.y(), b.z(), Evaluate(origin);
  return out;
}

}  // namespace rtcal::surface
