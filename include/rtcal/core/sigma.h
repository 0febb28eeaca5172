#pragma once

/// \file
/// The one rule for a stated standard error, wherever an observation's sigma enters rtcal: the
/// bundle adjustment, the orientations, the file readers.

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {

/// The smallest standard error an observation may state, in metres or radians (a picometre,
/// 0.2 µas): the weights 1/σ² of smaller ones overflow the normal equations (σ = 1e-300 gave a
/// NaN gradient and a least-squares refinement "converged" at a cost of NaN), and no
/// measurement is that good.
inline constexpr double kSmallestSigma = 1e-12;

/// Throws `InvalidArgumentError` naming `field` unless kSmallestSigma ≤ `sigma` < ∞ (metres or
/// radians).
inline void RequireSigma(double sigma, const std::string& field) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw InvalidArgumentError(field, "> 0 and finite", fmt::format("{}", sigma));
  }
  if (sigma < kSmallestSigma) {
    throw InvalidArgumentError(field, fmt::format("at least {:g} (m or rad)", kSmallestSigma),
                               fmt::format("{:g}", sigma));
  }
}

}  // namespace rtcal
