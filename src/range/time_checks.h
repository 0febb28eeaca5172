#pragma once

// The check every time series of the range module passes (finite and strictly increasing), and
// the interpolation of a sampled track.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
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

// position_in_site of `samples` (sorted by time_s) at `time_s` inside [next − 1, next], by the
// cubic through the four samples nearest that interval (through all of them when fewer).
template <typename Sample>
Eigen::Vector3d CubicPositionAt(const std::vector<Sample>& samples, std::ptrdiff_t next,
                                double time_s) {
  const auto count = static_cast<std::ptrdiff_t>(samples.size());
  const std::ptrdiff_t nodes = std::min<std::ptrdiff_t>(4, count);
  const std::ptrdiff_t first = std::clamp<std::ptrdiff_t>(next - 2, 0, count - nodes);
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  for (std::ptrdiff_t k = first; k < first + nodes; ++k) {
    double weight = 1.0;
    for (std::ptrdiff_t m = first; m < first + nodes; ++m) {
      if (m != k) weight *= (time_s - samples[m].time_s) / (samples[k].time_s - samples[m].time_s);
    }
    position += weight * samples[k].position_in_site;
  }
  return position;
}

}  // namespace rtcal::range
