#include "deflection/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/xml_escape.h"

namespace rtcal::deflection {
namespace {

constexpr double kLeft = 80.0, kRight = 150.0, kTop = 40.0, kBottom = 55.0;

}  // namespace

std::vector<double> NiceTicks(double low, double high) {
  if (!(high > low)) high = low + 1.0;
  const double raw = (high - low) / 8.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(low / step - 1e-9) * step; t <= high + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string LinePlotSvg(const PlotFrame& frame, const std::vector<PlotSeries>& series) {
  double x_low = std::numeric_limits<double>::infinity(), x_high = -x_low;
  double y_low = x_low, y_high = -x_low;
  for (const PlotSeries& s : series) {
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double e = s.error.empty() ? 0.0 : s.error[k];
      x_low = std::min(x_low, s.x[k]);
      x_high = std::max(x_high, s.x[k]);
      y_low = std::min(y_low, s.y[k] - e);
      y_high = std::max(y_high, s.y[k] + e);
    }
  }
  if (!std::isfinite(x_low)) x_low = 0.0, x_high = 1.0, y_low = 0.0, y_high = 1.0;
  const double x_pad = 0.05 * std::max(x_high - x_low, 1e-12);
  const double y_pad = 0.08 * std::max(y_high - y_low, 1e-12);
  x_low -= x_pad, x_high += x_pad, y_low -= y_pad, y_high += y_pad;
  const double w = frame.width - kLeft - kRight;
  const double h = frame.height - kTop - kBottom;
  auto sx = [&](double x) { return kLeft + (x - x_low) / (x_high - x_low) * w; };
  auto sy = [&](double y) { return kTop + h - (y - y_low) / (y_high - y_low) * h; };

  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{0:.0f}' height='{1:.0f}' "
      "viewBox='0 0 {0:.0f} {1:.0f}' font-family='sans-serif'>\n"
      "<rect width='100%' height='100%' fill='white'/>\n"
      "<text x='{2:.1f}' y='22' font-size='14' text-anchor='middle'>{3}</text>\n"
      "<rect x='{4:.1f}' y='{5:.1f}' width='{6:.1f}' height='{7:.1f}' fill='none' "
      "stroke='#444'/>\n",
      frame.width, frame.height, kLeft + w / 2, XmlEscaped(frame.title), kLeft, kTop, w, h);
  for (const double t : NiceTicks(x_low, x_high)) {
    svg += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.1f}' x2='{0:.1f}' y2='{2:.1f}' stroke='#e4e4e4'/>"
        "<text x='{0:.1f}' y='{3:.1f}' font-size='11' text-anchor='middle'>{4:g}</text>\n",
        sx(t), kTop, kTop + h, kTop + h + 15, t);
  }
  for (const double t : NiceTicks(y_low, y_high)) {
    svg += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.1f}' x2='{2:.1f}' y2='{1:.1f}' stroke='#e4e4e4'/>"
        "<text x='{3:.1f}' y='{4:.1f}' font-size='11' text-anchor='end'>{5:g}</text>\n",
        kLeft, sy(t), kLeft + w, kLeft - 5, sy(t) + 4, t);
  }
  svg += fmt::format(
      "<text x='{:.1f}' y='{:.1f}' font-size='12' text-anchor='middle'>{}</text>\n"
      "<text x='16' y='{:.1f}' font-size='12' text-anchor='middle' "
      "transform='rotate(-90 16 {:.1f})'>{}</text>\n",
      kLeft + w / 2, frame.height - 12, XmlEscaped(frame.x_label), kTop + h / 2, kTop + h / 2,
      XmlEscaped(frame.y_label));
  int legend = 0;
  for (const PlotSeries& s : series) {
    if (s.joined && s.x.size() > 1) {
      std::string points;
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        points += fmt::format("{}{:.1f},{:.1f}", k ? " " : "", sx(s.x[k]), sy(s.y[k]));
      }
      svg += fmt::format("<polyline points='{}' fill='none' stroke='{}' stroke-width='1.5'/>\n",
                         points, s.colour);
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!s.error.empty()) {
        svg += fmt::format(
            "<line x1='{0:.1f}' y1='{1:.1f}' x2='{0:.1f}' y2='{2:.1f}' stroke='{3}'/>\n",
            sx(s.x[k]), sy(s.y[k] - s.error[k]), sy(s.y[k] + s.error[k]), s.colour);
      }
      svg += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='3' fill='{}'/>\n", sx(s.x[k]),
                         sy(s.y[k]), s.colour);
    }
    if (s.label.empty()) continue;  // an unlabelled series shares its colour's legend entry
    const double ly = kTop + 12 + 18 * static_cast<double>(legend++);
    svg += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.1f}' x2='{2:.1f}' y2='{1:.1f}' stroke='{3}' stroke-width='2'/>"
        "<text x='{4:.1f}' y='{5:.1f}' font-size='11'>{6}</text>\n",
        kLeft + w + 10, ly, kLeft + w + 28, s.colour, kLeft + w + 33, ly + 4, XmlEscaped(s.label));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace rtcal::deflection
