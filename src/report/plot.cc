#include "rtcal/report/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::report {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kLegendWidth = 140.0;

bool HasLegend(const Plot& plot) {
  return plot.legend && std::any_of(plot.series.begin(), plot.series.end(),
                                    [](const Series& s) { return !s.label.empty(); });
}

/// One axis: its range, the ticks inside it and their labels, decided once; mapped onto the
/// pixels [from, to] given by `Place`.
class Scale {
 public:
  Scale(const Axis& axis, bool vertical, const Plot& plot) : axis_(axis), vertical_(vertical) {
    low_ = axis.low;
    high_ = axis.high;
    if (!(high_ > low_)) DataRange(plot);
    if (Log()) CheckPositive(low_, "range");
    const std::vector<double> nice = NiceTicks(low_, high_);
    decimals_ = DecimalsFor(nice.size() > 1 ? nice[1] - nice[0] : 1.0);
    const double slack = 1e-9 * (high_ - low_);
    for (const double t : !axis.ticks.empty() ? axis.ticks : Log() ? LogTicks(low_, high_) : nice) {
      if (t >= low_ - slack && t <= high_ + slack) ticks_.push_back(t);
    }
  }

  void Place(double from, double to) {
    from_ = from;
    to_ = to;
  }

  /// The pixel of `v`; a logarithmic axis refuses a value that is not > 0 (its logarithm would
  /// write inf or NaN into the SVG).
  double operator()(double v) const {
    if (Log()) CheckPositive(v, "value");
    return from_ + (Value(v) - Value(low_)) / (Value(high_) - Value(low_)) * (to_ - from_);
  }

  /// The ticks inside the range.
  const std::vector<double>& Ticks() const { return ticks_; }

  std::string Label(double v) const {
    if (axis_.format) return axis_.format(v);
    if (Log()) return fmt::format("{:g}", v);
    return FixedLabel(v, decimals_);
  }

  /// About how wide the widest tick label is, pixels (11 px sans-serif: 0.6 em a character).
  double LabelWidth() const {
    std::size_t widest = 0;
    for (const double t : ticks_) {
      const std::string label = Label(t);
      // UTF-8 continuation bytes are not characters.
      widest = std::max<std::size_t>(widest, std::count_if(label.begin(), label.end(), [](char c) {
                                       return (c & 0xC0) != 0x80;
                                     }));
    }
    return 0.6 * 11.0 * static_cast<double>(widest);
  }

 private:
  bool Log() const { return axis_.scale == AxisScale::kLog; }
  double Value(double v) const { return Log() ? std::log10(v) : v; }

  void CheckPositive(double v, const char* what) const {
    if (!(v > 0)) {
      throw InvalidArgumentError(fmt::format("{} of the logarithmic {} axis '{}'", what,
                                             vertical_ ? "y" : "x", axis_.label),
                                 "> 0", fmt::format("{:g}", v));
    }
  }

  void DataRange(const Plot& plot) {
    double low = kInfinity, high = -kInfinity;
    const auto take = [&](double v) {
      if (!std::isfinite(v) || (Log() && !(v > 0))) return;
      low = std::min(low, v);
      high = std::max(high, v);
    };
    for (const Series& s : plot.series) {
      for (const double v : vertical_ ? s.y : s.x) {
        if (!(vertical_ && s.kind == Series::Kind::kBand)) take(v);
      }
      if (vertical_) {
        for (const double v : s.y_low) take(v);
        for (const double v : s.y_high) take(v);
        if (s.kind == Series::Kind::kBars) take(0.0);
      } else if (s.kind == Series::Kind::kBars) {
        for (const double v : s.x) take(v - 0.5 * s.bar_width), take(v + 0.5 * s.bar_width);
      }
    }
    for (const Reference& r : vertical_ ? plot.y_references : plot.x_references) take(r.value);
    if (!std::isfinite(low)) low = Log() ? 1.0 : 0.0, high = Log() ? 10.0 : 1.0;
    if (Log()) {
      const double pad = axis_.padding * std::max(std::log10(high / low), 0.1);
      low_ = low * std::pow(10.0, -pad);
      high_ = high * std::pow(10.0, pad);
    } else {
      const double pad = axis_.padding * std::max(high - low, 1e-12 * std::max(1.0, std::abs(low)));
      low_ = low - pad;
      high_ = high + pad;
    }
  }

  const Axis& axis_;
  bool vertical_;
  double from_ = 0.0, to_ = 1.0;
  double low_ = 0.0, high_ = 1.0;
  int decimals_ = 0;
  std::vector<double> ticks_;
};

/// DrawPlot with the plot's scales already made (ChartSvg needs the y scale's label width first).
void DrawScaledPlot(Svg& svg, const Plot& plot, Scale& sx, Scale& sy, double left, double top,
                    double width, double height) {
  sx.Place(left, left + width);
  sy.Place(top + height, top);
  const double bottom = top + height, right = left + width;
  const Style grid = Stroke("#e4e4e4");
  for (const double t : sx.Ticks()) {
    if (plot.x.grid) svg.Line(sx(t), top, sx(t), bottom, grid);
    svg.Line(sx(t), bottom, sx(t), bottom + 4, Stroke("#444444"));
    svg.Text(sx(t), bottom + 16, sx.Label(t), Font(11, Anchor::kMiddle));
  }
  for (const double t : sy.Ticks()) {
    if (plot.y.grid) svg.Line(left, sy(t), right, sy(t), grid);
    svg.Line(left - 4, sy(t), left, sy(t), Stroke("#444444"));
    svg.Text(left - 7, sy(t) + 4, sy.Label(t), Font(11, Anchor::kEnd));
  }
  for (const Reference& r : plot.y_references) {
    svg.Line(left, sy(r.value), right, sy(r.value), Stroke(r.colour, 1.0, r.dash));
    if (!r.label.empty())
      svg.Text(right - 3, sy(r.value) - 3, r.label, Font(10, Anchor::kEnd, "#555555"));
  }
  for (const Reference& r : plot.x_references) {
    svg.Line(sx(r.value), top, sx(r.value), bottom, Stroke(r.colour, 1.0, r.dash));
    if (!r.label.empty())
      svg.Text(sx(r.value) - 4, top + 12, r.label, Font(10, Anchor::kEnd, "#555555"));
  }

  int entries = 0;
  for (const Series& s : plot.series) {
    Style line = Stroke(s.colour, s.line_width, s.dash);
    line.stroke_opacity = s.opacity;
    line.attributes = s.attributes;
    Style fill = Fill(s.colour, s.opacity);
    fill.attributes = s.attributes;
    switch (s.kind) {
      case Series::Kind::kBand: {
        std::vector<std::pair<double, double>> outline;
        for (std::size_t k = 0; k < s.x.size() && k < s.y_high.size(); ++k) {
          outline.emplace_back(sx(s.x[k]), sy(s.y_high[k]));
        }
        for (std::size_t k = std::min(s.x.size(), s.y_low.size()); k-- > 0;) {
          outline.emplace_back(sx(s.x[k]), sy(s.y_low[k]));
        }
        svg.Polygon(outline, fill);
        break;
      }
      case Series::Kind::kBars:
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
          if (s.y[k] == 0.0) continue;
          const double x0 = sx(s.x[k] - 0.5 * s.bar_width), x1 = sx(s.x[k] + 0.5 * s.bar_width);
          const double y0 = sy(std::max(s.y[k], 0.0)), y1 = sy(std::min(s.y[k], 0.0));
          Style bar = fill;
          if (!s.outline.empty()) bar.stroke = s.outline, bar.stroke_width = 0.5;
          svg.Rect(x0, y0, x1 - x0, y1 - y0, bar);
        }
        break;
      case Series::Kind::kLines:
      case Series::Kind::kPoints: {
        if (s.kind == Series::Kind::kLines && s.x.size() > 1) {
          std::vector<std::pair<double, double>> points;
          for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
            points.emplace_back(sx(s.x[k]), sy(s.y[k]));
          }
          svg.Polyline(points, line);
        }
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
          if (k < s.y_low.size() && k < s.y_high.size()) {
            Style bar = Stroke(s.colour, 1.0);
            bar.attributes = s.attributes;
            svg.Line(sx(s.x[k]), sy(s.y_low[k]), sx(s.x[k]), sy(s.y_high[k]), bar);
          }
          if (s.marker_radius > 0) svg.Circle(sx(s.x[k]), sy(s.y[k]), s.marker_radius, fill);
        }
        break;
      }
    }
    if (s.label.empty() || !plot.legend) continue;
    const double ly = top + 12 + 18 * static_cast<double>(entries++);
    if (s.kind == Series::Kind::kBand || s.kind == Series::Kind::kBars) {
      svg.Rect(right + 10, ly - 5, 18, 10, fill);
    } else {
      if (s.kind == Series::Kind::kLines) svg.Line(right + 10, ly, right + 28, ly, line);
      if (s.marker_radius > 0) svg.Circle(right + 19, ly, s.marker_radius, fill);
    }
    svg.Text(right + 33, ly + 4, s.label, Font(11));
  }
  svg.Rect(left, top, width, height, Stroke("#444444"));
  if (!plot.title.empty()) svg.Text(left, top - 7, plot.title, Font(12));
  if (!plot.x.label.empty()) {
    svg.Text(left + width / 2, bottom + 34, plot.x.label, Font(12, Anchor::kMiddle));
  }
  if (!plot.y.label.empty()) {
    TextStyle t = Font(12, Anchor::kMiddle);
    t.rotate = -90;
    svg.Text(left - std::max(50.0, sy.LabelWidth() + 22), top + height / 2, plot.y.label, t);
  }
}

}  // namespace

double NiceStep(double range, int target) {
  if (!(range > 0) || !std::isfinite(range) || target < 1) return 1.0;
  const double raw = range / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw * (1 - 1e-12)) return m * power;
  }
  return 10.0 * power;
}

std::vector<double> NiceTicks(double low, double high, int target) {
  if (!std::isfinite(low) || !std::isfinite(high)) return {};
  if (!(high > low)) high = low + 1.0;
  const double step = NiceStep(high - low, target);
  // Beyond 2^53 steps from zero, k += 1 no longer changes k: such a range has no ticks to give.
  if (!(std::max(std::abs(low), std::abs(high)) / step < 9e15)) return {};
  std::vector<double> ticks;
  for (double k = std::ceil(low / step - 1e-9); k * step <= high + 1e-9 * step; k += 1.0) {
    const double t = k * step;
    ticks.push_back(std::abs(t) < 1e-9 * step ? 0.0 : t);
  }
  return ticks;
}

int DecimalsFor(double step) {
  for (int d = 0; d < 6; ++d) {
    const double scaled = std::abs(step) * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

std::string FixedLabel(double value, int decimals) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0"
  return fmt::format("{:.{}f}", value, decimals);
}

std::vector<double> LogTicks(double low, double high) {
  std::vector<double> ticks;
  if (!(low > 0) || !(high > low)) return ticks;
  for (int decade = static_cast<int>(std::floor(std::log10(low)));
       decade <= static_cast<int>(std::ceil(std::log10(high))); ++decade) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double t = mantissa * std::pow(10.0, decade);
      if (t >= low * (1 - 1e-12) && t <= high * (1 + 1e-12)) ticks.push_back(t);
    }
  }
  return ticks;
}

void DrawPlot(Svg& svg, const Plot& plot, double left, double top, double width, double height) {
  Scale sx(plot.x, false, plot), sy(plot.y, true, plot);
  DrawScaledPlot(svg, plot, sx, sy, left, top, width, height);
}

std::string ChartSvg(const Chart& chart) {
  const int columns = std::max(1, chart.columns);
  const int rows =
      std::max<int>(1, (static_cast<int>(chart.panels.size()) + columns - 1) / columns);
  double header = 10;
  if (!chart.title.empty()) header += 22;
  if (!chart.subtitle.empty()) header += 18;
  const double height = header + rows * chart.panel_height;
  Svg svg(chart.width, height, chart.xml_declaration);
  if (!chart.title.empty()) {
    svg.Text(chart.width / 2, 22, chart.title, Bold(Font(14, Anchor::kMiddle)));
  }
  if (!chart.subtitle.empty()) {
    svg.Text(chart.width / 2, chart.title.empty() ? 22 : 40, chart.subtitle,
             Font(11, Anchor::kMiddle, "#333333"));
  }
  const double cell = chart.width / columns;
  for (std::size_t k = 0; k < chart.panels.size(); ++k) {
    const Plot& plot = chart.panels[k];
    Scale sx(plot.x, false, plot), sy(plot.y, true, plot);
    const double x0 = cell * static_cast<double>(k % columns);
    const double y0 = header + chart.panel_height * static_cast<double>(k / columns);
    const double left = x0 + std::max(72.0, sy.LabelWidth() + (plot.y.label.empty() ? 14 : 36));
    const double top = y0 + (plot.title.empty() ? 10 : 26);
    const double right = x0 + cell - (HasLegend(plot) ? kLegendWidth : 16);
    const double bottom = y0 + chart.panel_height - 46;
    DrawScaledPlot(svg, plot, sx, sy, left, top, right - left, bottom - top);
  }
  return svg.Finish();
}

}  // namespace rtcal::report
