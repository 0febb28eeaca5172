#pragma once

/// \file
/// Quantiles of the distributions the statistical tests of rtcal use (data snooping, the χ² test of
/// the variance factor). Written here because none of rtcal's dependencies provides them
/// (Boost.Math would, but is not a dependency); accuracy is stated per function and checked in the
/// tests against tabulated values.

#include "rtcal/export.h"

namespace rtcal {

/// Inverse of the standard normal distribution function, Φ⁻¹(p) for 0 < p < 1 (Acklam's rational
/// approximation refined by one Halley step on erfc: relative error below 1e-12). Throws
/// `InvalidArgumentError` outside (0, 1).
RTCAL_EXPORT double NormalQuantile(double p);

/// Standard normal distribution function Φ(x).
RTCAL_EXPORT double NormalCdf(double x);

/// Quantile of Student's t distribution with `dof` > 0 degrees of freedom (Hill 1970, CACM
/// algorithm 396; absolute error below 1e-6 for dof ≥ 3, well inside what a test decision needs).
RTCAL_EXPORT double StudentTQuantile(double p, double dof);

/// Quantile of the χ² distribution with `dof` > 0 degrees of freedom (Wilson–Hilferty cube-root
/// normal approximation: relative error below 3e-3 for dof ≥ 10 and falling as 1/dof, ample for
/// the variance-factor test of adjustments with tens of degrees of freedom or more).
RTCAL_EXPORT double ChiSquareQuantile(double p, double dof);

}  // namespace rtcal
