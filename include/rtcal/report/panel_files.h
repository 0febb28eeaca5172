#pragma once

/// \file
/// The files of a panel analysis (rtcal/surface/panels.h), written beside a surface job's or a
/// project's results:
///
/// - `panel-corrections.csv` — one row per adjuster of a determined panel: panel, adjuster,
///   x_mm, y_mm (dish frame of the layout axes), correction_mm, sigma_mm (positive: the panel
///   towards the focus), turns, sigma_turns; `#` lines first state the frame, unit, sign
///   convention, thread pitch, reference and the undetermined panels;
/// - `panel-fits.csv` — one row per panel: points, redundancy, piston, tilts (mm/m), bending
///   (mm/m², when fitted) with their σ, σ0 and where it comes from, RMS residual, and why a panel
///   is undetermined;
/// - `panel-map.svg` — the panel outlines in the aperture plane (seen from the focus, x to the
///   right, y up), each filled by its fitted piston on the diverging colour scale with its bar in
///   mm, undetermined panels grey, the adjusters marked with their corrections in mm.
///
/// Read back with io's `ParseTextTable` (the `#` lines are comments). Nothing here prints.

#include <string>
#include <vector>

#include "rtcal/export.h"
#include "rtcal/report/document.h"
#include "rtcal/surface/panels.h"

namespace rtcal::report {

RTCAL_EXPORT std::string PanelCorrectionsCsv(const surface::PanelAnalysis& panels);
RTCAL_EXPORT std::string PanelFitsCsv(const surface::PanelAnalysis& panels);
/// A standalone SVG document; `title` above the map. Each panel is a
/// `<polygon class="panel" data-panel="ID" data-piston-mm="…">` (no data-piston-mm when
/// undetermined), each adjuster a `<circle class="adjuster" data-panel="ID" data-adjuster="ID"
/// data-correction-mm="…">`.
RTCAL_EXPORT std::string PanelMapSvg(const surface::PanelAnalysis& panels,
                                     const std::string& title);

/// The three files above, for `WriteFiles`.
RTCAL_EXPORT std::vector<OutputFile> PanelFiles(const surface::PanelAnalysis& panels,
                                                const std::string& title);

}  // namespace rtcal::report
