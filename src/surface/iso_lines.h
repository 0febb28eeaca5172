#pragma once

// Private: iso-lines of a regular grid, clipped to a disc, for the error map.

#include <vector>

#include "rtcal/surface/error_map.h"

namespace rtcal::surface::internal {

// A square grid of n x n nodes; node (i, j) lies at (origin_m + i spacing_m, origin_m +
// j spacing_m) and holds values[j * n + i].
struct SquareGrid {
  const std::vector<double>& values;
  int n;
  double origin_m;
  double spacing_m;
};

// The lines where the bilinear-cell model of `grid` equals `level`, traced by marching squares
// (saddle cells decided by the mean of their corners) in every cell that touches the disc of
// radius `radius_m` around (0, 0), chained into polylines and clipped to that disc.
std::vector<IsoPolyline> TraceIsoLines(const SquareGrid& grid, double level, double radius_m);

}  // namespace rtcal::surface::internal
