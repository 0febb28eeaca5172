#pragma once

// The board's control grid as the wing simulation lays it out (wing_simulation.cc), shared with
// the scenario's reader, which bounds it: one count for both, so the bound is the layout's.

#include <cmath>

#include "rtcal/deflection/wing_simulation.h"

namespace rtcal::deflection::internal {

// Grid lines every `grid × control_every`, counted outwards from the centre lines: `across`
// on each side of x = 0, `along` on each side of y = 0. In doubles, since a file's tiny grid
// gives more than an int holds.
struct ControlGridLines {
  double across = 0;
  double along = 0;
  // The intersections, the wing's among them.
  double Intersections() const { return (2 * across + 1) * (2 * along + 1); }
};

inline ControlGridLines ControlGridOf(const WingScenario& s) {
  const double step = s.grid_m * s.control_every;
  return {std::floor(s.board_half_width_m / step + 1e-9),
          std::floor(s.board_half_length_m / step + 1e-9)};
}

}  // namespace rtcal::deflection::internal
