#pragma once

/// \file
/// Charts: axes with "nice" ticks, series (lines, points, error bars, bands, bars), reference
/// lines, a legend and a title on two lines, drawn into an `Svg`. One chart or several panels
/// side by side share the layout, so every report's plots look alike.
///
///     report::Plot plot;
///     plot.x.label = "time (ms)";
///     plot.y.label = "dz (mm)";
///     report::Series s;
///     s.label = "P1";
///     s.x = {0, 1, 2};
///     s.y = {0.0, 0.4, 0.7};
///     plot.series.push_back(s);
///     const std::string svg = report::ChartSvg({"Deflection against time", "", {plot}});
///
/// Ticks. Linear axes get 1, 2 or 5 × 10^k steps, about eight over the range, every tick inside
/// it, labelled with the decimals the step needs (no "-0"). Logarithmic axes get 1, 2 and 5 per
/// decade. Part of the report toolkit: needs only core and fmt.

#include <functional>
#include <string>
#include <vector>

#include "rtcal/export.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {

/// The smallest of 1, 2, 5 × 10^k (k any integer) that is at least `range / target`; `range`
/// and `target` > 0 (1 otherwise).
RTCAL_EXPORT double NiceStep(double range, int target);

/// The multiples of `NiceStep(high − low, target)` in [low, high], ascending; [low, low + 1] when
/// `high <= low`. A tick within rounding of zero is exactly 0. Empty when `low` or `high` is not
/// finite, or the range is too far from zero for its step to be resolved.
RTCAL_EXPORT std::vector<double> NiceTicks(double low, double high, int target = 8);

/// The decimals that print every multiple of `step` exactly (0 … 6).
RTCAL_EXPORT int DecimalsFor(double step);

/// `value` with `decimals` decimals, never "-0".
RTCAL_EXPORT std::string FixedLabel(double value, int decimals);

/// 1, 2 and 5 × 10^k inside [low, high] (both > 0), ascending.
RTCAL_EXPORT std::vector<double> LogTicks(double low, double high);

enum class AxisScale { kLinear, kLog };

struct Axis {
  std::string label;
  AxisScale scale = AxisScale::kLinear;
  /// The range drawn; when `high <= low` it is the data's (error bars included) widened by
  /// `padding` of its span on either side (log axes: of its span in decades).
  double low = 0.0, high = 0.0;
  double padding = 0.05;
  /// Tick positions; empty: `NiceTicks` (linear) or `LogTicks` (log).
  std::vector<double> ticks;
  /// The label of a tick; empty: `FixedLabel` with the step's decimals (linear), "{:g}" (log).
  std::function<std::string(double)> format;
  /// Light grid lines across the plot at the ticks.
  bool grid = true;
};

/// One data series. `y_low`/`y_high`, when given, are one value per point (absolute y values).
struct Series {
  enum class Kind {
    kLines,   ///< Points joined in order; markers where `marker_radius` > 0.
    kPoints,  ///< Markers only.
    kBand,    ///< The area between `y_low` and `y_high` filled (`y` unused).
    kBars,    ///< Rectangles from 0 to y, `bar_width` wide (x units) centred on x.
  };
  Kind kind = Kind::kLines;
  /// Legend entry; empty: none.
  std::string label;
  std::string colour = "#1f77b4";
  std::vector<double> x, y;
  /// Error bars (kLines, kPoints) or the band's edges (kBand).
  std::vector<double> y_low, y_high;
  double marker_radius = 3.0;
  double line_width = 1.5;
  std::string dash;
  double bar_width = 1.0;
  /// kBars: the bars' outline colour; empty: none.
  std::string outline;
  double opacity = 1.0;
  /// Attributes on every element of the series (already escaped), e.g. `class="rp-bin"`.
  std::string attributes;
};

/// A straight line across the plot at one value, with an optional label at its end.
struct Reference {
  double value = 0.0;
  std::string label;
  std::string colour = "#888888";
  std::string dash = "5 3";
};

/// One set of axes with its series.
struct Plot {
  /// Above the plot area (a panel's own title).
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  /// Horizontal (at y values) and vertical (at x values) reference lines.
  std::vector<Reference> y_references, x_references;
  /// The labelled series listed at the right of the plot area.
  bool legend = true;
};

/// A picture of one or more plots: the title and its second line on top, then the panels in
/// `columns` columns, each `panel_height` pixels high (the plot area and its labels).
struct Chart {
  std::string title;
  std::string subtitle;
  std::vector<Plot> panels;
  int columns = 1;
  double width = 720.0;
  double panel_height = 340.0;
  /// Start the file with an XML declaration (see `Svg`).
  bool xml_declaration = true;
};

/// The chart as a complete SVG document. Throws `InvalidArgumentError` naming the axis when a
/// logarithmic axis is given a value or range that is not > 0 (its logarithm is not finite).
RTCAL_EXPORT std::string ChartSvg(const Chart& chart);

/// Draws `plot` with its plot area (axes box) at (left, top, width, height) into `svg`: ticks and
/// their labels below and left of the box, the axis labels outside them, the panel title above
/// it, the legend at its right (room for it is the caller's). Throws as `ChartSvg` does.
RTCAL_EXPORT void DrawPlot(Svg& svg, const Plot& plot, double left, double top, double width,
                           double height);

}  // namespace rtcal::report
