#pragma once

// The `analysis: {alpha: A}` mapping that epoch files and wing scenarios share.

#include <fmt/format.h>

#include "rtcal/io/yaml_field.h"

namespace rtcal::deflection {

/// The significance level in `analysis` (a mapping with only `alpha`), `fallback` when absent.
inline double ReadAlpha(const io::Field& analysis, double fallback) {
  analysis.OnlyKeys({"alpha"});
  if (!analysis.Has("alpha")) return fallback;
  const double alpha = analysis["alpha"].Positive();
  if (alpha >= 0.5) analysis["alpha"].Fail(fmt::format("must be < 0.5, got {}", alpha));
  return alpha;
}

}  // namespace rtcal::deflection
