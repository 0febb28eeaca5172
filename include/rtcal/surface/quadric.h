#pragma once

/// \file
/// The general second-degree surface
///
///     A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J = 0,
///
/// with its coefficients always in the order A … J (Ockert 1959, equation 2, with the constant
/// term J written out). In matrix form xᵀ M x + bᵀ x + J = 0 with the symmetric quadratic-form
/// matrix M = [[A, D/2, E/2], [D/2, B, F/2], [E/2, F/2, C]] and b = (G, H, I).

#include <optional>

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::surface {

using QuadricCoefficients = Eigen::Matrix<double, 10, 1>;

/// The ten monomials x², y², z², xy, xz, yz, x, y, z, 1 at `p`, in coefficient order.
template <typename T>
Eigen::Matrix<T, 10, 1> QuadricMonomials(const Eigen::Matrix<T, 3, 1>& p) {
  Eigen::Matrix<T, 10, 1> m;
  m << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), p.x() * p.y(), p.x() * p.z(), p.y() * p.z(),
      p.x(), p.y(), p.z(), T(1);
  return m;
}

/// A quadric surface given by its coefficients (defined up to a non-zero factor).
struct RTCAL_EXPORT Quadric {
  QuadricCoefficients coefficients = QuadricCoefficients::Zero();

  /// The algebraic value f(p); zero on the surface.
  double Evaluate(const Eigen::Vector3d& p) const;
  /// ∇f(p) = 2 M p + b.
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p) const;
  /// The symmetric matrix M of the quadratic part.
  Eigen::Matrix3d QuadraticForm() const;
  /// b = (G, H, I).
  Eigen::Vector3d LinearPart() const { return coefficients.segment<3>(6); }
  double Constant() const { return coefficients[9]; }

  /// The centre from the full quadratic form, the solution of ∇f = 2 M c + b = 0, when M is
  /// invertible (|det M| above `relative_tolerance` × ‖M‖³); none for paraboloids and cylinders.
  std::optional<Eigen::Vector3d> Centre(double relative_tolerance = 1e-12) const;

  /// The same surface in coordinates p' = scale · (p − origin): the coefficients of f expressed
  /// in p', so that quadric.Evaluate(p) ∝ transformed.Evaluate(scale · (p − origin)).
  Quadric InFrame(const Eigen::Vector3d& origin, double scale) const;
};

}  // namespace rtcal::surface
