#pragma once

/// \file
/// Quantiles of the distributions the statistical tests of rtcal use (data snooping, the χ² test of
/// the variance factor, the deflection tests). Written here because none of rtcal's dependencies provides them
/// (Boost.Math would, but is not a dependency); accuracy is stated per function and checked in the
/// tests against tabulated values.

#include <vector>

#include "rtcal/export.h"

namespace rtcal {

/// Inverse of the standard normal distribution function, Φ⁻¹(p) for 0 < p < 1 (Acklam's rational
/// approximation refined by one Halley step on erfc: relative error below 1e-12). Throws
/// `InvalidArgumentError` outside (0, 1).
RTCAL_EXPORT double NormalQuantile(double p);

/// The two-sided critical value of a normal test at significance `alpha`, Φ⁻¹(1 − α/2): the w-test
/// of data snooping, a standardised bias, a vertical displacement. Throws `InvalidArgumentError`
/// unless 0 < α < 2.
RTCAL_EXPORT double NormalCriticalValue(double alpha);

/// The per-test significance level that keeps `tests` independent tests at the family-wise level
/// `family_alpha` (Šidák): 1 − (1 − α)^(1/n), slightly above Bonferroni's α/n. Throws
/// `InvalidArgumentError` unless 0 < α < 1 and n ≥ 1.
RTCAL_EXPORT double SidakLevel(double family_alpha, int tests);

/// The median (the mean of the two middle values for an even count); 0 for none.
RTCAL_EXPORT double Median(std::vector<double> values);

/// 1.4826 × the median of |deviations| (1.4826 = 1 / Φ⁻¹(¾)): the σ of zero-mean normal
/// deviations, unmoved by up to half of them being blunders. 0 for none.
RTCAL_EXPORT double RobustSigma(std::vector<double> deviations);

/// Standard normal distribution function Φ(x).
RTCAL_EXPORT double NormalCdf(double x);

/// Quantile of Student's t distribution with `dof` > 0 degrees of freedom (Hill 1970, CACM
/// algorithm 396; absolute error below 1e-6 for dof ≥ 3, well inside what a test decision needs).
RTCAL_EXPORT double StudentTQuantile(double p, double dof);

/// The χ² distribution function P(χ²(dof) ≤ x): the regularised lower incomplete gamma by its
/// series and continued fraction (Numerical Recipes §6.2), relative error below 1e-12.
RTCAL_EXPORT double ChiSquareCdf(double x, double dof);

/// Up to this many degrees of freedom ChiSquareQuantile inverts ChiSquareCdf.
inline constexpr double kExactChiSquareDof = 100.0;

/// Quantile of the χ² distribution with `dof` > 0 degrees of freedom: by bisection on
/// ChiSquareCdf (relative error below 1e-12) up to kExactChiSquareDof — the per-point tests with
/// 1–3 dof need it, the Wilson–Hilferty approximation being a few per cent off there — and by
/// Wilson–Hilferty's cube-root normal approximation above (relative error below 3e-4 at 100 dof,
/// falling as 1/dof).
RTCAL_EXPORT double ChiSquareQuantile(double p, double dof);

/// Fisher's F distribution function P(F(dof1, dof2) ≤ x) (the regularised incomplete beta by
/// its continued fraction, Numerical Recipes §6.4) and its quantile (by bisection on it).
RTCAL_EXPORT double FisherCdf(double x, double dof1, double dof2);
RTCAL_EXPORT double FisherQuantile(double p, double dof1, double dof2);

}  // namespace rtcal
