// residuals.svg: the image panels drawn with report's Svg, the histogram of w a report Plot.

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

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
// The picture's size stays readable however large the network (every residual is in
// residuals.csv): at most this many panels — the images with the largest RMS w, since those are
// the ones to look at — and, in a panel with more points than kMaxVectors, the mean residual of
// each cell of a kCellColumns-wide grid, with the residuals beyond the critical value (the
// largest kMaxFlagged) drawn on their own.
constexpr std::size_t kMaxPanels = 12;
constexpr std::size_t kMaxVectors = 500;
constexpr int kCellColumns = 16;
constexpr std::size_t kMaxFlagged = 100;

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

double LargerW(const ImagePointResidual& r) { return r.standardised.cwiseAbs().maxCoeff(); }

double RmsW(const Panel& panel) {
  double sum = 0;
  for (const auto* r : panel.residuals) sum += r->standardised.squaredNorm();
  return panel.residuals.empty() ? 0.0 : std::sqrt(sum / (2.0 * panel.residuals.size()));
}

/// The panels drawn: all of them, or the kMaxPanels with the largest RMS w in their order.
std::vector<Panel> PanelsShown(std::vector<Panel> panels) {
  if (panels.size() <= kMaxPanels) return panels;
  std::vector<double> rms;
  for (const Panel& panel : panels) rms.push_back(RmsW(panel));
  std::vector<std::size_t> order(panels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rms[a] > rms[b]; });
  order.resize(kMaxPanels);
  std::sort(order.begin(), order.end());
  std::vector<Panel> shown;
  for (const std::size_t i : order) shown.push_back(std::move(panels[i]));
  return shown;
}

/// A vector drawn in a panel: from `from_m` (image frame), `residual_m` long before magnifying.
struct Arrow {
  Eigen::Vector2d from_m;
  Eigen::Vector2d residual_m;
  bool large = false;
  std::string title;
};

/// What a panel draws: each residual, or past kMaxVectors the cell means and the flagged ones.
std::vector<Arrow> PanelArrows(const Panel& panel, double critical, std::string* note) {
  std::vector<Arrow> arrows;
  const auto single = [&](const ImagePointResidual& r) {
    return Arrow{r.point_in_image_m, r.residual_m, LargerW(r) > critical,
                 fmt::format("{}: {:.2f}, {:.2f} µm", r.point_id, r.residual_m.x() / kMicrometre,
                             r.residual_m.y() / kMicrometre)};
  };
  if (panel.residuals.size() <= kMaxVectors) {
    for (const auto* r : panel.residuals) arrows.push_back(single(*r));
    return arrows;
  }
  const int columns = kCellColumns;
  // Square cells over the format, at most four times as many rows as columns: a format a
  // million times taller than wide (camera files bound neither side) asked for millions of cells.
  const int rows = static_cast<int>(std::lround(
      std::clamp(kCellColumns * panel.size_m.y() / panel.size_m.x(), 1.0, 4.0 * kCellColumns)));
  struct Cell {
    Eigen::Vector2d point_sum = Eigen::Vector2d::Zero();
    Eigen::Vector2d residual_sum = Eigen::Vector2d::Zero();
    int count = 0;
  };
  std::vector<Cell> cells(static_cast<std::size_t>(columns * rows));
  std::vector<const ImagePointResidual*> flagged;
  for (const auto* r : panel.residuals) {
    const Eigen::Vector2d unit = r->point_in_image_m.cwiseQuotient(panel.size_m).array() + 0.5;
    const int col = std::clamp(static_cast<int>(std::floor(unit.x() * columns)), 0, columns - 1);
    const int row = std::clamp(static_cast<int>(std::floor(unit.y() * rows)), 0, rows - 1);
    Cell& cell = cells[static_cast<std::size_t>(row * columns + col)];
    cell.point_sum += r->point_in_image_m;
    cell.residual_sum += r->residual_m;
    ++cell.count;
    if (LargerW(*r) > critical) flagged.push_back(r);
  }
  for (const Cell& cell : cells) {
    if (cell.count == 0) continue;
    const Eigen::Vector2d mean = cell.residual_sum / cell.count;
    arrows.push_back({cell.point_sum / cell.count, mean, false,
                      fmt::format("mean of {} points: {:.2f}, {:.2f} µm", cell.count,
                                  mean.x() / kMicrometre, mean.y() / kMicrometre)});
  }
  std::stable_sort(flagged.begin(), flagged.end(),
                   [](const auto* a, const auto* b) { return LargerW(*a) > LargerW(*b); });
  const std::size_t drawn = std::min(flagged.size(), kMaxFlagged);
  for (std::size_t k = 0; k < drawn; ++k) arrows.push_back(single(*flagged[k]));
  *note =
      fmt::format("mean residual of {} × {} cells{}", columns, rows,
                  flagged.empty() ? "" : fmt::format(", {} of {} flagged", drawn, flagged.size()));
  return arrows;
}

}  // namespace

std::string ResidualPlotSvg(const Context& context) {
  const pipeline::ProjectRun& run = context.Run();
  const std::vector<ImagePointResidual> residuals = ImagePointResiduals(run);

  // One panel per image of the network, in its order, then any other image with residuals.
  std::vector<Panel> panels;
  std::map<std::string, size_t> index;
  const auto panel_of = [&](const std::string& image_id) -> Panel& {
    const auto [it, added] = index.emplace(image_id, panels.size());
    if (added) panels.push_back({image_id, Eigen::Vector2d::Zero(), false, {}});
    return panels[it->second];
  };
  for (const auto& image : run.network.images) panel_of(image.id);
  for (const auto& r : residuals) panel_of(r.image_id).residuals.push_back(&r);
  std::vector<double> lengths;
  for (auto& panel : panels) {
    if (const auto size = FormatSize(context, panel.image_id)) {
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

  const std::size_t image_count = panels.size();
  panels = PanelsShown(std::move(panels));

  const double panel_width = (kCanvasWidth - 2 * kMargin - (kColumns - 1) * kPanelGap) / kColumns;
  std::vector<double> row_heights;
  for (size_t i = 0; i < panels.size(); ++i) {
    const double h = panel_width * panels[i].size_m.y() / panels[i].size_m.x();
    if (i % kColumns == 0) row_heights.push_back(0);
    row_heights.back() = std::max(row_heights.back(), h);
  }

  // Every panel's height, with its caption, and the histogram's.
  const bool some_shown = panels.size() < image_count;
  const bool aggregated = std::any_of(panels.begin(), panels.end(), [](const Panel& panel) {
    return panel.residuals.size() > kMaxVectors;
  });
  const double caption_height = kCaptionHeight + (aggregated ? 16 : 0);
  const double panels_top = kMargin + 46 + (some_shown ? 20 : 0);  // below the title lines
  double height = panels_top;
  for (const double h : row_heights) height += h + caption_height + 10;
  constexpr double kHistogramHeight = 260;
  height += 30 + kHistogramHeight + 60;
  Svg svg(kCanvasWidth, std::round(height));
  // The project's name on a line of its own: a long one ran off the canvas with the rest.
  svg.Text(kMargin, kMargin + 6, context.title, Bold(Font(15)));
  svg.Text(kMargin, kMargin + 26,
           fmt::format("Image residuals, magnified {} times (vectors from the measured point)",
                       MagnificationText(magnification)),
           Font(12));
  if (some_shown) {
    svg.Text(kMargin, kMargin + 46,
             fmt::format("{} of {} images: those with the largest RMS w (every residual is in "
                         "residuals.csv)",
                         panels.size(), image_count),
             Font(12));
  }
  const double critical = run.adjustment.statistics.w_critical;
  double y = panels_top;
  for (size_t row = 0; row < row_heights.size(); ++row) {
    for (size_t col = 0; col < kColumns; ++col) {
      const size_t i = row * kColumns + col;
      if (i >= panels.size()) break;
      const Panel& panel = panels[i];
      const double x0 = kMargin + static_cast<double>(col) * (panel_width + kPanelGap);
      const double scale = panel_width / panel.size_m.x();  // px per metre of format
      const double panel_height = panel.size_m.y() * scale;
      const double cx = x0 + 0.5 * panel_width;
      const double cy = y + 0.5 * panel_height;
      svg.BeginGroup(
          fmt::format("class=\"rp-panel\" data-image=\"{}\"", XmlEscaped(panel.image_id)));
      Style format = Stroke("#555555");
      format.fill = "#f8f8f8";
      svg.Rect(x0, y, panel_width, panel_height, format);
      // Image frame: x to the right, y downward, as SVG's.
      std::string note;
      for (const Arrow& arrow : PanelArrows(panel, critical, &note)) {
        const double px = cx + arrow.from_m.x() * scale;
        const double py = cy + arrow.from_m.y() * scale;
        const double qx = px + arrow.residual_m.x() * magnification * scale;
        const double qy = py + arrow.residual_m.y() * magnification * scale;
        svg.Circle(px, py, 1.5, Fill("#333333"));
        Style vector = arrow.large ? Stroke("#d62728", 1.8) : Stroke("#1f5fbf", 1.2);
        vector.attributes = arrow.large ? "class=\"rp-vec rp-large\"" : "class=\"rp-vec\"";
        svg.LineWithTitle(px, py, qx, qy, vector, arrow.title);
      }
      svg.EndGroup();
      const double bar_px = bar_m * magnification * scale;
      const double by = y + panel_height + 16;
      svg.Line(x0, by, x0 + bar_px, by, Stroke("#000000", 2));
      svg.Text(x0 + bar_px + 6, by + 4,
               fmt::format("{:g} µm residual (×{})", bar_m / kMicrometre,
                           MagnificationText(magnification)),
               Font(11));
      svg.Text(x0, by + 22,
               fmt::format("{} — {} points, format {:.1f} × {:.1f} mm{}", panel.image_id,
                           panel.residuals.size(), panel.size_m.x() / kMillimetre,
                           panel.size_m.y() / kMillimetre,
                           panel.format_known ? "" : " (extent of the points)"),
               Font(12));
      if (!note.empty()) svg.Text(x0, by + 38, note, Font(11));
    }
    y += row_heights[row] + caption_height + 10;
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
  Plot histogram;
  histogram.title =
      fmt::format("Standardised residuals w ({} observations) against N(0, 1)", w.size());
  histogram.x.label =
      fmt::format("w (counts per {:g}-wide bin; beyond ±{:g} in the end bins)", kBin, range);
  histogram.y.label = "count";
  histogram.x.low = -range;
  histogram.x.high = range;
  for (int t = static_cast<int>(-range); t <= static_cast<int>(range); ++t)
    histogram.x.ticks.push_back(t);
  histogram.x.format = [](double v) { return fmt::format("{:.0f}", v); };
  histogram.x.grid = false;
  // A tenth of headroom, so that the tallest bar does not look cut off by the plot's top.
  histogram.y.low = 0;
  histogram.y.high =
      1.1 * std::max({1.0, peak_normal,
                      static_cast<double>(*std::max_element(counts.begin(), counts.end()))});
  Series bars;
  bars.kind = Series::Kind::kBars;
  bars.label = "observations";
  bars.colour = "#9ecae1";
  bars.outline = "#3182bd";
  bars.bar_width = kBin;
  bars.attributes = "class=\"rp-bin\"";
  for (int b = 0; b < bins; ++b) {
    bars.x.push_back(-range + (b + 0.5) * kBin);
    bars.y.push_back(counts[static_cast<size_t>(b)]);
  }
  Series normal;
  normal.label = "N(0, 1) × n × bin";
  normal.colour = "#d62728";
  normal.marker_radius = 0;
  normal.attributes = "class=\"rp-normal\"";
  for (int k = 0; k <= 400; ++k) {
    const double v = -range + 2 * range * k / 400.0;
    normal.x.push_back(v);
    normal.y.push_back(peak_normal * std::exp(-0.5 * v * v));
  }
  histogram.series = {bars, normal};
  if (critical > 0 && critical < range) {
    for (const double v : {-critical, critical})
      histogram.x_references.push_back({v, "", "#555555", "4 3"});
    histogram.x_references.back().label = fmt::format("critical value ±{:.2f} (α = {:g})", critical,
                                                      run.adjustment.statistics.w_alpha);
  }
  DrawPlot(svg, histogram, kMargin + 60, y + 30, kCanvasWidth - 2 * kMargin - 60 - 140,
           kHistogramHeight);
  return svg.Finish();
}

}  // namespace rtcal::report::detail
