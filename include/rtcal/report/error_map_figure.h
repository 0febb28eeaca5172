#pragma once

/// \file
/// The pictures of a surface error map (rtcal/surface/error_map.h computes it): a contour map of
/// the deviations over the aperture with iso-error lines, their labels, the rim, the points with
/// their ids, axes in the display unit, the colour scale (report's `Diverging`) and the title,
/// drawn once and written as SVG and as PNG.
///
///     const surface::ErrorMap map = surface::ComputeErrorMap(points, options);
///     report::WriteFiles("out", report::ErrorMapFiles(map, points, LengthUnit::kMillimetres));
///
/// Needs OpenCV (the PNG, and the text metrics both pictures share): not part of the core-only
/// report toolkit. Nothing here prints or aborts.

#include <cstdint>
#include <string>
#include <vector>

#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/report/document.h"
#include "rtcal/surface/error_map.h"

namespace rtcal::report {

/// The map as a complete, standalone SVG document of `image_size_px` square: the coloured
/// aperture (an embedded PNG image), one `<polyline class="iso-line" data-level-mm="10" …>` per
/// iso-line (the attribute names the display unit), their labels, the rim, the points with their
/// ids (flagged ones as red crosses; ids are left out beyond 500 points, where they would only hide
/// each other), axes in the display unit, the colour legend and the title. Throws
/// `InvalidArgumentError` for a map whose grid does not match its options (a hand-edited one).
RTCAL_EXPORT std::string ErrorMapSvg(const surface::ErrorMap& map);

/// The same picture as an 8-bit RGB PNG file's bytes, `image_size_px` square.
RTCAL_EXPORT std::vector<std::uint8_t> ErrorMapPng(const surface::ErrorMap& map);

/// `<stem>.svg` and `<stem>.png`, for `WriteFiles`.
RTCAL_EXPORT std::vector<OutputFile> ErrorMapPictureFiles(const surface::ErrorMap& map,
                                                          const std::string& stem);

/// `deviations.csv` (DeviationsCsv of the map's points in `unit`), `error-map.svg` and
/// `error-map.png`, for `WriteFiles`.
RTCAL_EXPORT std::vector<OutputFile> ErrorMapFiles(const surface::ErrorMap& map, LengthUnit unit);

/// The per-point deviations as CSV (io::TableWriter): a header `id,x_<u>,y_<u>,deviation_<u>,
/// flagged` (u the unit's symbol, e.g. `x_mm`), then one row per point in the given order,
/// lengths in `unit` to 9 significant digits, `flagged` as `true`/`false`; ids quoted where the
/// table's reader needs it. Throws `InvalidArgumentError` for a non-finite value or an id with a
/// line break.
RTCAL_EXPORT std::string DeviationsCsv(const std::vector<surface::ErrorMapPoint>& points,
                                       LengthUnit unit);

}  // namespace rtcal::report
