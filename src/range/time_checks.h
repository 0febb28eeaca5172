#pragma once

// The check every time series of the range module passes: finite and strictly increasing.

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::range {

// Throws `InvalidArgumentError` naming `what`, the index and both times when `times_s` is empty,
// holds a non-finite value, or is not strictly increasing.
inline void CheckStrictlyIncreasing(const std::vector<double>& times_s, const std::string& what) {
  if (times_s.empty()) throw InvalidArgumentError(what, "at least one time", "none");
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    if (!std::isfinite(times_s[k])) {
      throw InvalidArgumentError(fmt::format("{} [{}]", what, k), "a finite time in s",
                                 fmt::format("{}", times_s[k]));
    }
    if (k > 0 && !(times_s[k] > times_s[k - 1])) {
      throw InvalidArgumentError(fmt::format("{} [{}]", what, k), "strictly increasing times",
                                 fmt::format("{} s after {} s", times_s[k], times_s[k - 1]));
    }
  }
}

}  // namespace rtcal::range
