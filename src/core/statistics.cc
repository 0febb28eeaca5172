#include "rtcal/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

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

constexpr double kTiny = 1e-300;  // for the modified Lentz method's guards against zero

// One step of the modified Lentz method through a continued fraction's term an / (b + …): the
// factor its value takes.
double LentzStep(double an, double b, double& c, double& d) {
  d = an * d + b;
  if (std::abs(d) < kTiny) d = kTiny;
  c = b + an / c;
  if (std::abs(c) < kTiny) c = kTiny;
  d = 1.0 / d;
  return d * c;
}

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
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    b += 2.0;
    const double delta = LentzStep(-i * (i - a), b, c, d);
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

// Continued fraction of the regularised incomplete beta function (modified Lentz, Numerical
// Recipes §6.4), converging for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    h *= LentzStep(m * (b - m) * x / ((a + m2 - 1.0) * (a + m2)), 1.0, c, d);
    const double delta =
        LentzStep(-(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0)), 1.0, c, d);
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

// The quantile of a distribution function on [0, ∞) by bisection.
template <typename Cdf>
double Quantile(double p, double start, const Cdf& cdf) {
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

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalCriticalValue(double alpha) { return NormalQuantile(1.0 - alpha / 2.0); }

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  if (values.size() % 2 == 1) return *middle;
  return 0.5 * (*middle + *std::max_element(values.begin(), middle));
}

double RobustSigma(std::vector<double> deviations) {
  for (double& d : deviations) d = std::abs(d);
  return 1.4826 * Median(std::move(deviations));
}

double SidakLevel(double family_alpha, int tests) {
  CheckProbability(family_alpha);
  if (tests < 1) throw InvalidArgumentError("number of tests", "at least 1", std::to_string(tests));
  // expm1/log1p: for n in the thousands 1 − (1 − α)^(1/n) cancels most of its digits.
  return -std::expm1(std::log1p(-family_alpha) / tests);
}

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
  // The lower tail's rational function of q = √(−2 ln p); the upper tail's is its negative.
  const auto tail = [](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  };
  double x;
  if (p < kLow) {
    x = tail(std::sqrt(-2 * std::log(p)));
  } else if (p <= 1 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    x = -tail(std::sqrt(-2 * std::log(1 - p)));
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

double ChiSquareCdf(double x, double dof) {
  CheckDof(dof);
  return RegularisedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantile(double p, double dof) {
  CheckProbability(p);
  CheckDof(dof);
  if (dof <= kExactChiSquareDof) {
    // Newton's method on the distribution function, its derivative the density, kept inside a
    // bracket that each step narrows (bisecting where a step would leave it): a few evaluations
    // where bisection took some fifty. Every start value of a dense network tests its σ0, so this
    // ran 10⁵ times per start.
    const double half = 0.5 * dof;
    const double log_norm = half * std::log(2.0) + std::lgamma(half);
    const auto density = [&](double x) {
      return std::exp((half - 1.0) * std::log(x) - 0.5 * x - log_norm);
    };
    double low = 0.0;
    double high = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
    while (ChiSquareCdf(high, dof) < p) high *= 2.0;
    double x = std::clamp(dof, 0.5 * high * 1e-3, 0.5 * high);
    for (int i = 0; i < 200; ++i) {
      const double f = ChiSquareCdf(x, dof) - p;
      (f < 0.0 ? low : high) = x;
      const double d = density(x);
      double next = d > 0.0 && std::isfinite(d) ? x - f / d : 0.5 * (low + high);
      if (!(next > low && next < high)) next = 0.5 * (low + high);
      if (std::abs(next - x) <= 1e-13 * next || high - low <= 1e-13 * high) return next;
      x = next;
    }
    return x;
  }
  // Wilson–Hilferty: (χ²/ν)^(1/3) is nearly normal with mean 1 − 2/(9ν) and variance 2/(9ν).
  const double z = NormalQuantile(p);
  const double h = 2 / (9 * dof);
  const double cube = 1 - h + z * std::sqrt(h);
  return dof * cube * cube * cube;
}

double FisherCdf(double x, double dof1, double dof2) {
  CheckDof(dof1);
  CheckDof(dof2);
  if (x <= 0.0) return 0.0;
  return RegularisedBeta(0.5 * dof1, 0.5 * dof2, dof1 * x / (dof1 * x + dof2));
}

double FisherQuantile(double p, double dof1, double dof2) {
  CheckProbability(p);
  CheckDof(dof1);
  CheckDof(dof2);
  return Quantile(p, 4.0, [&](double x) { return FisherCdf(x, dof1, dof2); });
}

}  // namespace rtcal
