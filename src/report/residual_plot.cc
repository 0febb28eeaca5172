// residuals.svg. There is no plotting library in rtcal's dependencies, so the plot is hand-written
// SVG: simple enough (lines, circles, rectangles, text) and it stays a self-contained file.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rtcal/core/units.h"

#include "report_internal.h"

namespace rtcal::report::detail {
namespace {

constexpr double kCanvasWidth = 1000;
constexpr double kMargin = 30;
constexpr int kColumns = 3;
constexpr double kPanelGap = 25;
constexpr double kCaptionHeight = 46;
// A residual of the typical size is drawn this long, as a fraction of the format width.
constexpr double kTypicalVectorFraction = 0.06;

/// The largest of 1, 2, 5 × 10^k not above `x` (> 0).
double NiceBelow(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  const double m = x / decade;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * decade;
}

std::string MagnificationText(double m) {
  if (m >= 1) return fmt::format("{:.0f}", m);
  return fmt::format("{:g}", m);
}

struct Panel {
  std::string image_id;
  Eigen::Vector2d size_m;  ///< Format width, height.
  bool format_known = false;
  std::vector<const ImagePointResidual*> residuals;
};

}  // namespace

std::string ResidualPlotSvg(const Context& context) {
  const pipeline::ProjectRun& run = context.Run();
  const std::vector<ImagePointResidual> residuals = ImagePointResiduals(run);

  std::vector<Panel> panels;
  std::map<std::string, size_t> panel_of;
  for (const auto& image : run.network.images) {
    panel_of[image.id] = panels.size();
    panels.push_back({image.id, Eigen::Vector2d::Zero(), false, {}});
  }
  for (const auto& r : residuals) {
    auto it = panel_of.find(r.image_id);
    if (it == panel_of.end()) {
      it = panel_of.emplace(r.image_id, panels.size()).first;
      panels.push_back({r.image_id, Eigen::Vector2d::Zero(), false, {}});
    }
    panels[it->second].residuals.push_back(&r);
  }
  std::vector<double> lengths;
  for (auto& panel : panels) {
    if (const auto size = FormatSize(run, panel.image_id)) {
      panel.size_m = *size;
      panel.format_known = true;
    } else {
      // No format in the project: the measured points' extent, symmetric about the image-frame
      // origin, with a tenth added.
      Eigen::Vector2d half(1e-3, 1e-3);
      for (const auto* r : panel.residuals) half = half.cwiseMax(r->point_in_image_m.cwiseAbs());
      panel.size_m = 2.2 * half;
    }
    for (const auto* r : panel.residuals) lengths.push_back(r->residual_m.norm());
  }
  // One magnification for every image, so that the panels compare; set by the 95th percentile
  // residual (a few blunders should not shrink everything else to dots).
  double typical = 0;
  if (!lengths.empty()) {
    std::sort(lengths.begin(), lengths.end());
    typical = lengths[static_cast<size_t>(0.95 * static_cast<double>(lengths.size() - 1))];
  }
  double reference_width = 0;
  for (const auto& panel : panels) reference_width = std::max(reference_width, panel.size_m.x());
  const double magnification = typical > 0 && reference_width > 0
                                   ? NiceBelow(kTypicalVectorFraction * reference_width / typical)
                                   : 1.0;
  const double bar_m = typical > 0 ? NiceBelow(typical) : 1e-6;

  const double panel_width = (kCanvasWidth - 2 * kMargin - (kColumns - 1) * kPanelGap) / kColumns;
  std::vector<double> row_heights;
  for (size_t i = 0; i < panels.size(); ++i) {
    const double h = panel_width * panels[i].size_m.y() / panels[i].size_m.x();
    if (i % kColumns == 0) row_heights.push_back(0);
    row_heights.back() = std::max(row_heights.back(), h);
  }

  std::string body;
  // The project's name on a line of its own: a long one ran off the canvas with the rest.
  double y = kMargin + 46;
  body += fmt::format(
      "<text x=\"{}\" y=\"{}\" class=\"rp-title\">{}</text>\n<text x=\"{}\" y=\"{}\" "
      "class=\"rp-label\">Image residuals, magnified {} times (vectors from the measured "
      "point)</text>\n",
      kMargin, kMargin + 6, Escape(context.title), kMargin, kMargin + 26,
      MagnificationText(magnification));
  for (size_t row = 0; row < row_heights.size(); ++row) {
    for (size_t col = 0; col < kColumns; ++col) {
      const size_t i = row * kColumns + col;
      if (i >= panels.size()) break;
      const Panel& panel = panels[i];
      const double x0 = kMargin + static_cast<double>(col) * (panel_width + kPanelGap);
      const double scale = panel_width / panel.size_m.x();  // px per metre of format
      const double height = panel.size_m.y() * scale;
      const double cx = x0 + 0.5 * panel_width;
      const double cy = y + 0.5 * height;
      body += fmt::format("<g class=\"rp-panel\" data-image=\"{}\">\n", Escape(panel.image_id));
      body += fmt::format(
          "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
          "class=\"rp-format\"/>\n",
          x0, y, panel_width, height);
      // Image frame: x to the right, y downward, as SVG's.
      for (const auto* r : panel.residuals) {
        const double px = cx + r->point_in_image_m.x() * scale;
        const double py = cy + r->point_in_image_m.y() * scale;
        const double qx = px + r->residual_m.x() * magnification * scale;
        const double qy = py + r->residual_m.y() * magnification * scale;
        const bool large = std::max(std::abs(r->standardised.x()), std::abs(r->standardised.y())) >
                           NormalCriticalValue(run.adjustment_options.data_snooping.alpha);
        body +=
            fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"1.5\" class=\"rp-pt\"/>", px, py);
        body += fmt::format(
            "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" class=\"{}\"><title>{}: "
            "{:.2f}, {:.2f} µm</title></line>\n",
            px, py, qx, qy, large ? "rp-vec rp-large" : "rp-vec", Escape(r->point_id),
            r->residual_m.x() / kMicrometre, r->residual_m.y() / kMicrometre);
      }
      body += "</g>\n";
      const double bar_px = bar_m * magnification * scale;
      const double by = y + height + 16;
      body += fmt::format(
          "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" class=\"rp-bar\"/>"
          "<text x=\"{:.2f}\" y=\"{:.2f}\" class=\"rp-small\">{:g} µm residual (×{})</text>\n",
          x0, by, x0 + bar_px, by, x0 + bar_px + 6, by + 4, bar_m / kMicrometre,
          MagnificationText(magnification));
      body += fmt::format(
          "<text x=\"{:.2f}\" y=\"{:.2f}\" class=\"rp-label\">{} — {} points, format {:.1f} × "
          "{:.1f} "
          "mm{}</text>\n",
          x0, by + 22, Escape(panel.image_id), panel.residuals.size(),
          panel.size_m.x() / kMillimetre, panel.size_m.y() / kMillimetre,
          panel.format_known ? "" : " (extent of the points)");
    }
    y += row_heights[row] + kCaptionHeight + 10;
  }

  // Histogram of w over every observation with a redundancy (w = 0 where r ≈ 0 means nothing).
  std::vector<double> w;
  for (const auto& r : run.adjustment.residuals) {
    if (r.redundancy > 1e-6 && std::isfinite(r.standardised)) w.push_back(r.standardised);
  }
  double max_abs = 0;
  for (const double v : w) max_abs = std::max(max_abs, std::abs(v));
  const double range = std::clamp(std::ceil(max_abs), 4.0, 10.0);
  constexpr double kBin = 0.25;
  const int bins = static_cast<int>(std::lround(2 * range / kBin));
  std::vector<int> counts(static_cast<size_t>(bins), 0);
  for (const double v : w) {
    const int b = std::clamp(static_cast<int>(std::floor((v + range) / kBin)), 0, bins - 1);
    ++counts[static_cast<size_t>(b)];
  }
  const double n = static_cast<double>(w.size());
  const double peak_normal = n * kBin / std::sqrt(2 * kPi);
  // A tenth of headroom, so that the tallest bar does not look cut off by the plot's top.
  const double top =
      1.1 * std::max({1.0, peak_normal,
                      static_cast<double>(*std::max_element(counts.begin(), counts.end()))});
  const double hx0 = kMargin + 40, hw = kCanvasWidth - 2 * kMargin - 60, hh = 260;
  const double hy0 = y + 30;  // top of the plot area
  auto X = [&](double v) { return hx0 + (v + range) / (2 * range) * hw; };
  auto Y = [&](double c) { return hy0 + hh - c / top * hh; };
  body += fmt::format(
      "<text x=\"{}\" y=\"{:.2f}\" class=\"rp-title\">Standardised residuals w ({} observations) "
      "against N(0, 1)</text>\n",
      kMargin, y + 10, w.size());
  body += "<g class=\"rp-histogram\">\n";
  for (int b = 0; b < bins; ++b) {
    const int c = counts[static_cast<size_t>(b)];
    if (c == 0) continue;
    const double v0 = -range + b * kBin;
    body += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" class=\"rp-bin\"/>\n",
        X(v0), Y(c), X(v0 + kBin) - X(v0), Y(0) - Y(c));
  }
  std::string curve;
  for (int k = 0; k <= 400; ++k) {
    const double v = -range + 2 * range * k / 400.0;
    curve += fmt::format("{:.2f},{:.2f} ", X(v), Y(peak_normal * std::exp(-0.5 * v * v)));
  }
  body += fmt::format("<polyline points=\"{}\" class=\"rp-normal\"/>\n", curve);
  const double critical = NormalCriticalValue(run.adjustment_options.data_snooping.alpha);
  if (critical > 0 && critical < range) {
    for (const double v : {-critical, critical}) {
      body += fmt::format(
          "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" "
          "class=\"rp-critical\"/>\n",
          X(v), hy0, hy0 + hh);
    }
    body += fmt::format(
        "<text x=\"{:.2f}\" y=\"{:.2f}\" class=\"rp-small\" text-anchor=\"end\">critical value "
        "±{:.2f} (α = {:g})</text>\n",
        X(critical) - 4, hy0 + 12, critical, run.adjustment_options.data_snooping.alpha);
  }
  body += fmt::format(
      "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{1:.2f}\" class=\"rp-axis\"/>\n",
      hx0, Y(0), hx0 + hw);
  for (int t = static_cast<int>(-range); t <= static_cast<int>(range); ++t) {
    body += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" class=\"rp-axis\"/>"
        "<text x=\"{0:.2f}\" y=\"{3:.2f}\" class=\"rp-tick\">{4}</text>\n",
        X(t), Y(0), Y(0) + 5, Y(0) + 18, t);
  }
  body += fmt::format(
      "<text x=\"{:.2f}\" y=\"{:.2f}\" class=\"rp-small\">bars: counts per {:g}-wide bin (beyond "
      "±{:g} in the end bins); line: N(0, 1) × n × bin</text>\n",
      hx0, Y(0) + 36, kBin, range);
  body += "</g>\n";
  const double height = hy0 + hh + 50;

  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\">\n"
      "<style>.rp-title{{font-size:15px;font-weight:bold}} .rp-label{{font-size:12px}} "
      ".rp-small,.rp-tick{{font-size:11px}} .rp-tick{{text-anchor:middle}} "
      ".rp-format{{fill:#f8f8f8;stroke:#555;stroke-width:1}} .rp-pt{{fill:#333}} "
      ".rp-vec{{stroke:#1f5fbf;stroke-width:1.2}} "
      ".rp-vec.rp-large{{stroke:#d62728;stroke-width:1.8}} "
      ".rp-bar{{stroke:#000;stroke-width:2}} "
      ".rp-bin{{fill:#9ecae1;stroke:#3182bd;stroke-width:0.5}} "
      ".rp-normal{{fill:none;stroke:#d62728;stroke-width:1.5}} "
      ".rp-axis{{stroke:#000;stroke-width:1}} "
      ".rp-critical{{stroke:#555;stroke-dasharray:4 3}}</style>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n{2}</svg>\n",
      kCanvasWidth, height, body);
}

}  // namespace rtcal::report::detail
