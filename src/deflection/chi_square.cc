// The χ² and F distribution functions and their quantiles for the deflection tests
// (deflection_analysis.h).

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/deflection/deflection_analysis.h"

namespace rtcal::deflection {
namespace {

// Regularised lower incomplete gamma P(a, x): the series below a + 1, the continued fraction
// (modified Lentz) above it, where each converges fast (Numerical Recipes §6.2).
double RegularisedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return sum * std::exp(log_prefix);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

// Continued fraction of the regularised incomplete beta function (modified Lentz, Numerical
// Recipes §6.4), converging for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return h;
}

// I_x(a, b).
double RegularisedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - std::exp(log_front) * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

void CheckDof(double dof, const char* name) {
  if (!(dof > 0.0)) throw InvalidArgumentError(name, "> 0", fmt::format("{}", dof));
}

// The quantile of a distribution function on [0, ∞) by bisection.
template <typename Cdf>
double Quantile(double p, double start, const Cdf& cdf) {
  if (!(p > 0.0 && p < 1.0)) throw InvalidArgumentError("p", "in (0, 1)", fmt::format("{}", p));
  double low = 0.0;
  double high = start;
  while (cdf(high) < p) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-12 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (cdf(mid) < p ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace

double FisherCdf(double x, double dof1, double dof2) {
  CheckDof(dof1, "dof1");
  CheckDof(dof2, "dof2");
  if (x <= 0.0) return 0.0;
  return RegularisedBeta(0.5 * dof1, 0.5 * dof2, dof1 * x / (dof1 * x + dof2));
}

double FisherQuantile(double p, double dof1, double dof2) {
  CheckDof(dof1, "dof1");
  CheckDof(dof2, "dof2");
  return Quantile(p, 4.0, [&](double x) { return FisherCdf(x, dof1, dof2); });
}

double ChiSquareCdf(double x, double dof) {
  CheckDof(dof, "dof");
  return RegularisedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantileExact(double p, double dof) {
  CheckDof(dof, "dof");
  return Quantile(p, dof + 10.0 * std::sqrt(2.0 * dof) + 50.0,
                  [&](double x) { return ChiSquareCdf(x, dof); });
}

}  // namespace rtcal::deflection
