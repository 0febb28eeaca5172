#include "rtcal/report/panel_files.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "rtcal/io/text_table.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {
namespace {

using io::TableCell;
using surface::PanelAnalysis;
using surface::PanelFit;

constexpr double kMm = 1e3;  // millimetres per metre

// Fixed decimals, for people with a spanner: positions to 0.01 mm, corrections and parameters to
// 0.1 µm, turns to 0.0001 (never "-0").
TableCell Decimals(double value, int decimals) { return TableCell(FixedLabel(value, decimals)); }

std::vector<std::string> Comments(const PanelAnalysis& a) {
  std::vector<std::string> out = {
      "rtcal panel settings",
      "frame: dish frame of the layout axes: origin at the vertex, +z along the axis towards the "
      "focus, right-handed, x the data frame's x projected onto the aperture plane; x, y in mm",
      fmt::format("reference surface: {}; layout: {}",
                  surface::PanelReferenceName(a.reference_kind),
                  a.layout_source.empty() ? "(given in memory)" : a.layout_source),
      "correction: in mm along the reference's normal at the panel centre; positive moves the "
      "panel towards the focus; it removes the panel's fitted piston and tilts",
      fmt::format("thread pitch: {} mm; turns = correction / pitch (positive: towards the focus)",
                  FixedLabel(a.thread_pitch_m * kMm, 4)),
      fmt::format("predicted RMS after the adjustment: {:.4f} ± {:.4f} mm (normal), {:.4f} mm "
                  "(half path), from {:.4f} mm before",
                  a.predicted.rms_normal_m * kMm, a.predicted.sigma_rms_normal_m * kMm,
                  a.predicted.rms_half_path_m * kMm, a.before.rms_normal_m * kMm)};
  for (const PanelFit& fit : a.panels) {
    if (!fit.determined) {
      out.push_back(fmt::format("undetermined: {}: {}", fit.panel_id, fit.undetermined_reason));
    }
  }
  return out;
}

}  // namespace

std::string PanelCorrectionsCsv(const PanelAnalysis& a) {
  io::TableWriter table(
      {"panel", "adjuster", "x_mm", "y_mm", "correction_mm", "sigma_mm", "turns", "sigma_turns"},
      ',', Comments(a));
  for (const PanelFit& fit : a.panels) {
    for (const surface::AdjusterSetting& s : fit.adjusters) {
      table.Row({fit.panel_id, s.id, Decimals(s.position_m.x() * kMm, 2),
                 Decimals(s.position_m.y() * kMm, 2), Decimals(s.correction_m * kMm, 4),
                 Decimals(s.sigma_m * kMm, 4), Decimals(s.turns, 4), Decimals(s.sigma_turns, 4)});
    }
  }
  return table.text();
}

std::string PanelFitsCsv(const PanelAnalysis& a) {
  // Parameters in mm, mm/m and mm/m² (the tilts are slopes: mm/m = mrad).
  const char* names[] = {"piston_mm", "tilt_x_mm_per_m", "tilt_y_mm_per_m", "bending_mm_per_m2"};
  const int parameters = a.bending ? 4 : 3;
  std::vector<std::string> columns = {"panel",      "determined",  "points",
                                      "redundancy", "centre_x_mm", "centre_y_mm"};
  for (int j = 0; j < parameters; ++j) {
    columns.push_back(names[j]);
    columns.push_back(std::string("sigma_") + names[j]);
  }
  columns.insert(columns.end(), {"sigma0", "sigma0_source", "rms_residual_mm", "reason"});
  std::vector<std::string> comments = Comments(a);
  comments.push_back(
      "piston in mm, tilts in mm/m (= mrad), bending in mm/m²; sigma0: the panel's own estimate, "
      "the variance factor's root with covariances (1 expected), else in mm; sigma0_source: what "
      "its covariance is scaled by (a_priori, pooled, panel)");
  io::TableWriter table(columns, ',', comments);
  for (const PanelFit& fit : a.panels) {
    std::vector<TableCell> row = {fit.panel_id,
                                  fit.determined ? "true" : "false",
                                  fmt::format("{}", fit.points),
                                  fmt::format("{}", fit.redundancy),
                                  Decimals(fit.centre_m.x() * kMm, 2),
                                  Decimals(fit.centre_m.y() * kMm, 2)};
    for (int j = 0; j < parameters; ++j) {
      row.push_back(fit.determined ? Decimals(fit.parameters(j) * kMm, 4) : TableCell(""));
      row.push_back(fit.determined ? Decimals(fit.standard_errors[j] * kMm, 4) : TableCell(""));
    }
    // The panel's own σ0: the variance factor's root with covariances, else in mm.
    const double sigma0 = a.weighted_by_covariances ? fit.sigma0 : fit.sigma0 * kMm;
    row.push_back(fit.determined ? Decimals(sigma0, 4) : TableCell(""));
    row.push_back(fit.determined ? surface::Sigma0SourceName(fit.sigma0_source) : "");
    row.push_back(fit.determined ? Decimals(fit.rms_residual_m * kMm, 4) : TableCell(""));
    row.push_back(fit.undetermined_reason);
    table.Row(row);
  }
  return table.text();
}

std::string PanelMapSvg(const PanelAnalysis& a, const std::string& title) {
  constexpr double kSide = 620, kLeft = 30, kTop = 70, kBarWidth = 22, kWidth = kSide + 150;
  constexpr double kHeight = kSide + kTop + 40;
  Svg svg(kWidth, kHeight);
  svg.Text(kWidth / 2, 26, title, Bold(Font(16, Anchor::kMiddle)));
  svg.Text(kWidth / 2, 48,
           fmt::format("fitted piston per panel, adjuster corrections in mm (+ towards the focus); "
                       "predicted RMS {:.3f} mm, from {:.3f} mm",
                       a.predicted.rms_normal_m * kMm, a.before.rms_normal_m * kMm),
           Font(11, Anchor::kMiddle, "#444444"));

  // The aperture seen from the focus: dish x to the right, y up, scaled to the largest outline.
  double radius_m = 0;
  for (const surface::Panel& panel : a.layout.panels) {
    for (const Eigen::Vector2d& v : panel.Outline()) radius_m = std::max(radius_m, v.norm());
  }
  const double scale = radius_m > 0 ? (kSide / 2 - 10) / radius_m : 1.0;
  const double cx = kLeft + kSide / 2, cy = kTop + kSide / 2;
  const auto px = [&](const Eigen::Vector2d& p) {
    return std::make_pair(cx + p.x() * scale, cy - p.y() * scale);
  };
  double limit_mm = 0;
  for (const PanelFit& fit : a.panels) {
    if (fit.determined) limit_mm = std::max(limit_mm, std::abs(fit.parameters(0)) * kMm);
  }
  limit_mm = limit_mm > 0 ? NiceStep(limit_mm, 1) : 1.0;

  for (std::size_t k = 0; k < a.layout.panels.size() && k < a.panels.size(); ++k) {
    const surface::Panel& panel = a.layout.panels[k];
    const PanelFit& fit = a.panels[k];
    std::vector<std::pair<double, double>> outline;
    for (const Eigen::Vector2d& v : panel.Outline()) outline.push_back(px(v));
    Style style = Fill(fit.determined ? Diverging(fit.parameters(0) * kMm / limit_mm).Hex()
                                      : std::string("#d0d0d0"));
    style.stroke = "#444444";
    style.stroke_width = 0.8;
    style.attributes = fmt::format("class=\"panel\" data-panel=\"{}\"", XmlEscaped(panel.id));
    if (fit.determined) {
      style.attributes += fmt::format(" data-piston-mm=\"{:.6g}\"", fit.parameters(0) * kMm);
    }
    svg.Polygon(outline, style);
  }
  for (std::size_t k = 0; k < a.layout.panels.size() && k < a.panels.size(); ++k) {
    const PanelFit& fit = a.panels[k];
    const auto [centre_x, centre_y] = px(a.layout.panels[k].Centre());
    TextStyle id_style = Font(8, Anchor::kMiddle, "#222222");
    id_style.halo = true;
    svg.Text(centre_x, centre_y + 3, fit.panel_id, id_style);
    for (const surface::AdjusterSetting& s : fit.adjusters) {
      const auto [x, y] = px(s.position_m);
      Style dot = Fill("#000000");
      dot.attributes = fmt::format(
          "class=\"adjuster\" data-panel=\"{}\" data-adjuster=\"{}\" data-correction-mm=\"{:.6g}\"",
          XmlEscaped(fit.panel_id), XmlEscaped(s.id), s.correction_m * kMm);
      svg.Circle(x, y, 1.8, dot);
      // The label drawn a little towards the panel centre, inside its own panel.
      const double lx = x + 0.22 * (centre_x - x), ly = y + 0.22 * (centre_y - y);
      TextStyle label = Font(7, Anchor::kMiddle, "#000000");
      label.halo = true;
      svg.Text(lx, ly + 2.5, fmt::format("{:+.2f}", s.correction_m * kMm), label);
    }
  }

  // The colour bar: piston in mm, + towards the focus.
  const double bar_x = kLeft + kSide + 40, bar_top = kTop + 60, bar_height = kSide - 160;
  constexpr int kSteps = 64;
  for (int r = 0; r < kSteps; ++r) {
    svg.Rect(bar_x, bar_top + bar_height * r / kSteps, kBarWidth, bar_height / kSteps + 0.3,
             Fill(Diverging(1.0 - 2.0 * (r + 0.5) / kSteps).Hex()));
  }
  svg.Rect(bar_x, bar_top, kBarWidth, bar_height, Stroke("#3c3c3c"));
  const std::vector<double> ticks = NiceTicks(-limit_mm, limit_mm, 8);
  const int decimals = ticks.size() > 1 ? DecimalsFor(ticks[1] - ticks[0]) : 1;
  for (double t : ticks) {
    const double y = bar_top + (limit_mm - t) / (2 * limit_mm) * bar_height;
    svg.Line(bar_x, y, bar_x + kBarWidth + 5, y, Stroke("#3c3c3c"));
    svg.Text(bar_x + kBarWidth + 8, y + 4, FixedLabel(t, decimals), Font(11));
  }
  svg.Text(bar_x - 6, bar_top - 30, "piston", Font(13));
  svg.Text(bar_x - 6, bar_top - 13, "[mm]", Font(13));
  // Axes' directions.
  svg.Line(kLeft + 10, kTop + kSide - 10, kLeft + 50, kTop + kSide - 10, Stroke("#3c3c3c", 1.2));
  svg.Line(kLeft + 10, kTop + kSide - 10, kLeft + 10, kTop + kSide - 50, Stroke("#3c3c3c", 1.2));
  svg.Text(kLeft + 54, kTop + kSide - 6, "x", Font(11));
  svg.Text(kLeft + 6, kTop + kSide - 54, "y", Font(11));
  svg.Text(kLeft, kHeight - 12,
           "dish frame of the layout axes, seen from the focus; grey: undetermined panels",
           Font(10, Anchor::kStart, "#444444"));
  return svg.Finish();
}

std::vector<OutputFile> PanelFiles(const PanelAnalysis& panels, const std::string& title) {
  return {{"panel-corrections.csv", PanelCorrectionsCsv(panels)},
          {"panel-fits.csv", PanelFitsCsv(panels)},
          {"panel-map.svg", PanelMapSvg(panels, title)}};
}

}  // namespace rtcal::report
