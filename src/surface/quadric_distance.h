#pragma once

// The general quadric fit's residual (private header): the first-order orthogonal distance
// f(p)/‖∇f(p)‖ of a point p from the quadric of coefficients c (order A … J), templated for the
// test that differentiates it automatically, and with its derivative written out for the fit.

#include <cmath>

#include <Eigen/Core>

namespace rtcal::surface::internal {

template <typename T>
T QuadricDistance(const T* c, const Eigen::Vector3d& p) {
  using std::sqrt;
  const double x = p.x(), y = p.y(), z = p.z();
  const T f = c[0] * x * x + c[1] * y * y + c[2] * z * z + c[3] * x * y + c[4] * x * z +
              c[5] * y * z + c[6] * x + c[7] * y + c[8] * z + c[9];
  const T gx = T(2) * c[0] * x + c[3] * y + c[4] * z + c[6];
  const T gy = T(2) * c[1] * y + c[3] * x + c[5] * z + c[7];
  const T gz = T(2) * c[2] * z + c[4] * x + c[5] * y + c[8];
  return f / sqrt(gx * gx + gy * gy + gz * gz + T(1e-300));
}

// The same with its derivative by c (when `by_coefficients` is not null): with G = ‖∇f‖ and m the
// monomials, ∂r/∂c = (m − r ∂G/∂c)/G and G ∂G/∂c = gx ∂gx/∂c + gy ∂gy/∂c + gz ∂gz/∂c. The value
// comes from the gradient by Euler's identity f = ½ (p·∇f + b·p) + J, which saves the monomials
// when only the distance is wanted.
inline double QuadricDistanceWithDerivative(const Eigen::Matrix<double, 10, 1>& c,
                                            const Eigen::Vector3d& p,
                                            Eigen::Matrix<double, 10, 1>* by_coefficients) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double gx = 2 * c[0] * x + c[3] * y + c[4] * z + c[6];
  const double gy = 2 * c[1] * y + c[3] * x + c[5] * z + c[7];
  const double gz = 2 * c[2] * z + c[4] * x + c[5] * y + c[8];
  const double f = 0.5 * (x * gx + y * gy + z * gz + c[6] * x + c[7] * y + c[8] * z) + c[9];
  const double gradient = std::sqrt(gx * gx + gy * gy + gz * gz + 1e-300);
  const double r = f / gradient;
  if (by_coefficients != nullptr) {
    Eigen::Matrix<double, 10, 1> g_dg;  // G ∂G/∂c
    g_dg << 2 * x * gx, 2 * y * gy, 2 * z * gz, y * gx + x * gy, z * gx + x * gz, z * gy + y * gz,
        gx, gy, gz, 0;
    Eigen::Matrix<double, 10, 1> m;
    m << x * x, y * y, z * z, x * y, x * z, y * z, x, y, z, 1;
    *by_coefficients = (m - (r / gradient) * g_dg) / gradient;
  }
  return r;
}

}  // namespace rtcal::surface::internal
