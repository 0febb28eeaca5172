#pragma once

// The paraboloid's geometry (private header): templated where a test differentiates it
// automatically, and written out with its derivatives for the fit.

#include <cmath>

#include <Eigen/Geometry>

namespace rtcal::surface::internal {

// Signed deviations of a point given in the dish frame (x, y, z) from z = r²/(4f) (DeviationInDish
// below).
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
// in 2–3 steps for points within a fraction of f of the surface, and stops once a step is below
// 1e-15 (for a ceres::Jet the derivative is then that of the converged solution too). Returns
// false, with s = 1, beyond the evolute (z > 2f near the axis): there the foot point is not unique
// and the deviation falls back to the axial one over the secant.
template <typename T>
bool SolveFootScale(const T& r2, const T& z, const T& f, T* s_out) {
  using std::abs;
  // The reciprocal of f once: the fit runs this per point per iteration, and a division costs as
  // much as the rest of a Newton step.
  const T inverse_f = T(1) / f;
  const T a = r2 * (T(0.125) * inverse_f * inverse_f);
  const T b = T(1) - z * (T(0.5) * inverse_f);
  T s(1.0);
  for (int iteration = 0; iteration < 8; ++iteration) {
    const T derivative = T(3) * a * s * s + b;
    if (!(derivative > T(0))) {
      *s_out = T(1.0);
      return false;
    }
    const T step = ((a * s * s + b) * s - T(1)) / derivative;
    s -= step;
    if (abs(step) <= T(1e-15)) break;
  }
  *s_out = s;
  return true;
}

template <typename T>
DishDeviation<T> DeviationInDish(const T& x, const T& y, const T& z, const T& f) {
  using std::sqrt;
  const T r2 = x * x + y * y;
  const T four_f = T(4) * f;
  DishDeviation<T> d;
  d.axial = z - r2 / four_f;
  T s;
  SolveFootScale(r2, z, f, &s);
  // Signed distance along the unit normal (−ρ/2f, 1)/√(1 + ρ²/4f²) at the foot point ρ = s·r.
  const T rho2 = s * s * r2;
  const T secant = sqrt(T(1) + rho2 / (T(4) * f * f));
  d.normal = (z - rho2 / four_f - r2 * s * (T(1) - s) / (T(2) * f)) / secant;
  // Half-path-length error for a normal displacement: normal × cos(ψ/2), cos(ψ/2) = 1/secant.
  d.half_path = d.normal / secant;
  return d;
}

// A deviation and its derivatives by the dish-frame point and by the focal length, written out
// for the fit's Jacobian (checked against automatic differentiation of DeviationInDish).
struct DeviationDerivatives {
  double value = 0;
  double by_x = 0, by_y = 0, by_z = 0;
  double by_focal = 0;
};

// Axial: z − r²/4f.
inline DeviationDerivatives AxialDeviationDerivatives(double x, double y, double z, double f) {
  const double r2 = x * x + y * y;
  return {z - r2 / (4 * f), -x / (2 * f), -y / (2 * f), 1.0, r2 / (4 * f * f)};
}

// Normal: the signed distance, whose gradient by the point is the unit normal at the foot point
// and whose derivative by f is n_z ρ²/4f² (the surface's own change at the foot, the foot's move
// along the surface contributing nothing to first order).
inline DeviationDerivatives NormalDeviationDerivatives(double x, double y, double z, double f) {
  const double inverse_f = 1 / f;
  const double r2 = x * x + y * y;
  double s = 1;
  const bool unique = SolveFootScale(r2, z, f, &s);
  if (!unique) {
    // Beyond the evolute: v = (z − r²/4f)/σ with σ = √(1 + r²/4f²), differentiated as written.
    const double secant = std::sqrt(1 + r2 / (4 * f * f));
    const double v = (z - r2 / (4 * f)) / secant;
    const double by_r2 = -1 / (4 * f * secant) - v / (8 * f * f * secant * secant);
    return {v, 2 * x * by_r2, 2 * y * by_r2, 1 / secant,
            r2 / (4 * f * f * secant) + v * r2 / (4 * f * f * f * secant * secant)};
  }
  const double rho2 = s * s * r2;
  const double inverse_secant = 1 / std::sqrt(1 + rho2 * (0.25 * inverse_f * inverse_f));
  const double v =
      (z - rho2 * (0.25 * inverse_f) - r2 * s * (1 - s) * (0.5 * inverse_f)) * inverse_secant;
  const double lateral = -s * (0.5 * inverse_f) * inverse_secant;
  return {v, lateral * x, lateral * y, inverse_secant,
          rho2 * (0.25 * inverse_f * inverse_f) * inverse_secant};
}

// Rotation start-frame ← dish for the two tilts: R = Ry(tilt_y) · Rx(tilt_x). Applies Rᵀ to v.
/// Ry(tilt_y) Rx(tilt_x): a dish frame turned about its x axis, then its y axis (the tilts of
/// ParaboloidFit's covariance and of the elevation series).
inline Eigen::Matrix3d TiltRotation(double tilt_x, double tilt_y) {
  return (Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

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
