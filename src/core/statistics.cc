#include "rtcal/core/statistics.h"

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal {
namespace {

void CheckProbability(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw InvalidArgumentError("probability", "in (0, 1)", fmt::format("{}", p));
  }
}

void CheckDof(double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw InvalidArgumentError("degrees of freedom", "a finite number > 0", fmt::format("{}", dof));
  }
}

}  // namespace

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  CheckProbability(p);
  // Acklam's coefficients for the central and tail regions.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // One Halley step brings the approximation (1e-9) to full double precision.
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2 * kPi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double StudentTQuantile(double p, double dof) {
  CheckProbability(p);
  CheckDof(dof);
  // Hill's algorithm works on the two-sided tail probability.
  const bool upper = p > 0.5;
  const double two_sided = 2 * (upper ? 1 - p : p);
  const double n = dof;
  double t;
  if (n == 1) {
    t = 1 / std::tan(two_sided * kPi / 2);
  } else if (n == 2) {
    t = std::sqrt(2 / (two_sided * (2 - two_sided)) - 2);
  } else {
    const double a = 1 / (n - 0.5);
    const double b = 48 / (a * a);
    double c = ((20700 * a / b - 98) * a - 16) * a + 96.36;
    const double d = ((94.5 / (b + c) - 3) / b + 1) * std::sqrt(a * kPi / 2) * n;
    double x = d * two_sided;
    double y = std::pow(x, 2 / n);
    if (y > 0.05 + a) {
      x = NormalQuantile(two_sided / 2);
      y = x * x;
      if (n < 5) c += 0.3 * (n - 4.5) * (x + 0.6);
      c = (((0.05 * d * x - 5) * x - 7) * x - 2) * x + b + c;
      y = (((((0.4 * y + 6.3) * y + 36) * y + 94.5) / c - y - 3) / b + 1) * x;
      y = std::expm1(a * y * y);
    } else {
      y = ((1 / (((n + 6) / (n * y) - 0.089 * d - 0.822) * (n + 2) * 3) + 0.5 / (n + 4)) * y - 1) *
              (n + 1) / (n + 2) +
          1 / y;
    }
    t = std::sqrt(n * y);
  }
  return upper ? t : -t;
}

double ChiSquareQuantile(double p, double dof) {
  CheckProbability(p);
  CheckDof(dof);
  // Wilson–Hilferty: (χ²/ν)^(1/3) is nearly normal with mean 1 − 2/(9ν) and variance 2/(9ν).
  const double z = NormalQuantile(p);
  const double h = 2 / (9 * dof);
  const double cube = 1 - h + z * std::sqrt(h);
  return dof * cube * cube * cube;
}

}  // namespace rtcal
