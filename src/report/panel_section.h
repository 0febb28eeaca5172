#pragma once

// The "Panels and adjusters" section of the surface reports (private to the report modules).

#include <string>

#include "rtcal/report/document.h"
#include "rtcal/surface/panels.h"

namespace rtcal::report::detail {

/// The panel fits, settings, predicted RMS and Ruze, and the panel map (titled `title`).
Section PanelSection(const surface::PanelAnalysis& analysis, const std::string& title);

}  // namespace rtcal::report::detail
