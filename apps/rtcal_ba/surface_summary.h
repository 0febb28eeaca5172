#pragma once

#include <string>

#include "rtcal/core/units.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::app {

/// A length in `unit` with its symbol, for the terminal.
std::string ShowLength(double metres, LengthUnit unit, int decimals = 1);

/// Prints the surface figures both front ends show: RMS axial/normal/half-path and D/RMS on each
/// axes choice, and the Ruze gain loss per frequency.
void PrintSurfaceFigures(const surface::SurfaceAnalysis& analysis, LengthUnit unit);

}  // namespace rtcal::app
