#pragma once

// The `panels` object of surface.json and results.json (docs/panels.md), private to io.

#include <nlohmann/json.hpp>

#include "rtcal/surface/panels.h"

namespace rtcal::io::detail {

/// SI units: metres, m/m for the tilts, 1/m for the bending, turns, Hz.
nlohmann::json PanelAnalysisJson(const surface::PanelAnalysis& panels);

}  // namespace rtcal::io::detail
