#pragma once

// The Kalman filter and Rauch–Tung–Striebel smoother of range_session.h.

#include "rtcal/range/track.h"

namespace rtcal::range {

// Throws `InvalidArgumentError` for fewer than two points, times not strictly increasing or
// process noise ≤ 0.
SmoothedTrack SmoothTrack(const Track& track, const SmoothingOptions& options);

}  // namespace rtcal::range
