#pragma once

// The paraboloid's geometry, templated so that Ceres can differentiate it (private header).

#include <cmath>

namespace rtcal::surface::internal {

// Signed deviations of a point given in the dish frame (x, y, z) from z = r²/(4f).
template <typename T>
struct DishDeviation {
  T axial;
  T normal;
  T half_path;
};

// The foot point on the paraboloid is (s·x, s·y, s²r²/4f) for the s that solves
//   s³ r²/(8f²) + s (1 − z/(2f)) − 1 = 0,
// the condition that the offset from the point is normal to the surface. Writing the foot as a
// scaling of (x, y) keeps everything smooth in r² (no √r at the axis). Newton from s = 1 converges
// in 2–3 steps for points within a fraction of f of the surface; a fixed count keeps the autodiff
// derivative that of the converged solution.
template <typename T>
DishDeviation<T> DeviationInDish(const T& x, const T& y, const T& z, const T& f) {
  using std::sqrt;
  const T r2 = x * x + y * y;
  const T four_f = T(4) * f;
  DishDeviation<T> d;
  d.axial = z - r2 / four_f;
  const T a = r2 / (T(8) * f * f);
  const T b = T(1) - z / (T(2) * f);
  T s(1.0);
  for (int iteration = 0; iteration < 8; ++iteration) {
    const T derivative = T(3) * a * s * s + b;
    if (!(derivative > T(0))) {
      s = T(1.0);  // beyond the evolute (z > 2f): no unique foot point; fall back to the axial
      break;
    }
    s -= ((a * s * s + b) * s - T(1)) / derivative;
  }
  // Signed distance along the unit normal (−ρ/2f, 1)/√(1 + ρ²/4f²) at the foot point ρ = s·r.
  const T rho2 = s * s * r2;
  const T secant = sqrt(T(1) + rho2 / (T(4) * f * f));
  d.normal = (z - rho2 / four_f - r2 * s * (T(1) - s) / (T(2) * f)) / secant;
  // Half-path-length error for a normal displacement: normal × cos(ψ/2), cos(ψ/2) = 1/secant.
  d.half_path = d.normal / secant;
  return d;
}

// Rotation start-frame ← dish for the two tilts: R = Ry(tilt_y) · Rx(tilt_x). Applies Rᵀ to v.
template <typename T>
void RotateIntoDish(const T* tilts, const T* v, T* out) {
  using std::cos;
  using std::sin;
  const T cx = cos(tilts[0]), sx = sin(tilts[0]);
  const T cy = cos(tilts[1]), sy = sin(tilts[1]);
  // Ryᵀ v
  const T u0 = cy * v[0] - sy * v[2];
  const T u1 = v[1];
  const T u2 = sy * v[0] + cy * v[2];
  // Rxᵀ u
  out[0] = u0;
  out[1] = cx * u1 + sx * u2;
  out[2] = -sx * u1 + cx * u2;
}

}  // namespace rtcal::surface::internal
