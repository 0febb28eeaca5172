#pragma once

// How many steps a simulated station's sample times take (range_simulation.cc's SampleTimes), for
// the scenario reader's bound and the simulation's own guard alike.

#include <algorithm>

namespace rtcal::range {

// Steps of 1 / `rate_hz` from the first sample's `offset_s` to the end of the target's
// `duration_s` (those before t = 0 included: they are stepped over, not sampled).
inline double SampleSteps(double rate_hz, double offset_s, double duration_s) {
  return std::max(0.0, duration_s - offset_s) * rate_hz;
}

}  // namespace rtcal::range
