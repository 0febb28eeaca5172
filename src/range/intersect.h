#pragma once

// The per-epoch least-squares intersection of range_session.h.

#include <vector>

#include "rtcal/range/track.h"

#include "range/station_model.h"

namespace rtcal::range {

// Intersects `rays` (≥ 2) of `stations` at `time_s`. Throws `GeometryError` for fewer than two
// rays, a largest ray angle below the limit, a point behind or at the zenith of a station, or
// singular normal equations; `SolveError` when the iteration yields non-finite values.
TrackPoint IntersectRays(const std::vector<StationModel>& stations, const std::vector<Ray>& rays,
                         double time_s, const TrackOptions& options);

}  // namespace rtcal::range
