#include "rtcal/deflection/deflection_report.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/document.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::deflection {
namespace {

using report::Align;
using report::Table;

constexpr double kMm = 1e3;  // metres → millimetres
constexpr double kUm = 1e6;  // metres → micrometres

bool IsDynamic(const DeflectionAnalysis& a, const std::string& epoch_id) {
  return std::any_of(a.epochs.begin(), a.epochs.end(), [&](const EpochSummary& e) {
    return e.id == epoch_id && e.time_s.has_value();
  });
}

const char* YesNo(bool value) { return value ? "yes" : "no"; }

/// Every column but the first right-aligned (numbers).
Table NumberTable(std::vector<std::string> header) {
  std::vector<Align> align(header.size(), Align::kRight);
  if (!align.empty()) align[0] = Align::kLeft;
  return Table{"", std::move(header), std::move(align)};
}

Table EpochTable(const DeflectionAnalysis& a) {
  Table t = NumberTable({"epoch", "load", "images", "points", "σ0", "redundancy", "χ² test",
                         "removed", "RMS point σ (µm)", "time (ms)", "Δt (ms)"});
  for (const EpochSummary& e : a.epochs) {
    t.rows.push_back({e.id, e.load.empty() ? "—" : e.load, std::to_string(e.images),
                      std::to_string(e.points), fmt::format("{:.3f}", e.sigma0),
                      std::to_string(e.redundancy), e.chi_square_passed ? "passed" : "rejected",
                      std::to_string(e.removed.size()),
                      fmt::format("{:.1f}", kUm * e.rms_point_sigma_m),
                      e.time_s ? fmt::format("{:.3f}", 1e3 * *e.time_s) : "—",
                      e.simultaneity_s ? fmt::format("{:+.3f}", 1e3 * *e.simultaneity_s) : "—"});
  }
  return t;
}

// The observations data snooping removed, per epoch (removed: the epoch table's column).
void RemovedSection(const DeflectionAnalysis& a, report::Section& section) {
  Table t = NumberTable({"epoch", "observation", "|w| when removed"});
  for (const EpochSummary& e : a.epochs) {
    for (const adjust::RemovedObservation& r : e.removed) {
      t.rows.push_back({e.id, r.description,
                        r.standardised > 0.0 ? fmt::format("{:.1f}", r.standardised) : "—"});
    }
  }
  if (t.rows.empty()) return;
  section.Paragraph(
      "Observations removed by data snooping (Baarda's w-test, largest |w| first, one at a time); "
      "the free networks of the displacements leave them out too.");
  section.Add(std::move(t));
}

void PlugSection(const DeflectionAnalysis& a, report::Section& section) {
  if (a.plugs.empty()) {
    section.Paragraph("No check points (plugs) in the epochs.");
    return;
  }
  section.Paragraph(fmt::format(
      "Measured height (adjusted z of the plug's top, control datum) against the machined height; "
      "σ the adjustment's predicted standard error; within: |w| below the two-sided normal "
      "quantile at α = {}.",
      a.alpha));
  Table t = NumberTable(
      {"epoch", "plug", "known (in)", "measured (in)", "difference (µm)", "σ (µm)", "w", "within"});
  int within = 0;
  for (const PlugCheck& p : a.plugs) {
    within += p.within ? 1 : 0;
    t.rows.push_back({p.epoch_id, p.point_id, fmt::format("{:.4f}", p.known_height_m / kInch),
                      fmt::format("{:.4f}", p.measured_height_m / kInch),
                      fmt::format("{:+.1f}", kUm * p.difference_m),
                      fmt::format("{:.1f}", kUm * p.sigma_m), fmt::format("{:+.2f}", p.w),
                      YesNo(p.within)});
  }
  section.Add(t);
  section.Paragraph(fmt::format("{} of {} plug heights within their predicted precision.", within,
                                a.plugs.size()));
}

void CongruenceSection(const DeflectionAnalysis& a, report::Section& section) {
  section.Paragraph(fmt::format(
      "Global congruence test of the control between the reference epoch ({}) and each epoch: "
      "ΔΩ = Ω_joint − Ω_ref − Ω_k (the control's differences d_cᵀQ⁺d_c), h = 3n − 7, "
      "F = (ΔΩ / h) / s0² with s0² = (Ω_ref + Ω_k) / f, against F(h, f) at α = {}; moved points "
      "localised one by one.",
      a.reference_id, a.alpha));
  Table t = NumberTable({"epoch", "control points", "ΔΩ", "h", "f", "s0²", "F", "critical",
                         "congruent", "moved (Ω reduction)", "rest: F / critical"});
  for (const EpochComparison& c : a.comparisons) {
    const CongruenceTest& test = c.congruence;
    std::string moved;
    for (std::size_t k = 0; k < test.moved.size(); ++k) {
      moved += fmt::format("{}{} ({:.1f})", k ? ", " : "", test.moved[k], test.moved_reduction[k]);
    }
    t.rows.push_back(
        {c.epoch_id, std::to_string(test.control_points), fmt::format("{:.1f}", test.statistic),
         std::to_string(test.degrees_of_freedom), std::to_string(test.redundancy),
         fmt::format("{:.3f}", test.variance_factor), fmt::format("{:.3f}", test.f_statistic),
         fmt::format("{:.3f}", test.critical), YesNo(test.congruent), moved.empty() ? "—" : moved,
         fmt::format("{:.3f} / {:.3f}", test.remaining_f_statistic, test.remaining_critical)});
  }
  section.Add(t);
}

void DisplacementSection(const DeflectionAnalysis& a, const EpochComparison& c,
                         report::Section& section) {
  section.Paragraph(fmt::format("Datum: {}. {} of {} points displaced at α = {} (3-D test).",
                                c.datum, c.significant, c.points.size(), a.alpha));
  Table t = NumberTable({"point", "dx (mm)", "dy (mm)", "dz (mm)", "σx (mm)", "σy (mm)", "σz (mm)",
                         "T (χ²(3))", "displaced", "w_z", "vertical"});
  for (const PointDisplacement& d : c.points) {
    const Eigen::Vector3d s = d.StandardErrors();
    t.rows.push_back({d.point_id, fmt::format("{:+.4f}", kMm * d.displacement_m.x()),
                      fmt::format("{:+.4f}", kMm * d.displacement_m.y()),
                      fmt::format("{:+.4f}", kMm * d.displacement_m.z()),
                      fmt::format("{:.4f}", kMm * s.x()), fmt::format("{:.4f}", kMm * s.y()),
                      fmt::format("{:.4f}", kMm * s.z()), fmt::format("{:.2f}", d.test_statistic),
                      YesNo(d.significant), fmt::format("{:+.2f}", d.w_vertical),
                      YesNo(d.vertical_significant)});
  }
  section.Add(t);
}

// Plan view of one comparison: outline, arrows (horizontal × exaggeration), circles (|dz|).
std::string PlanViewSvg(const DeflectionAnalysis& a, const EpochComparison& c) {
  const double unit = MetresPer(a.model.unit);
  double x_low = 1e9, x_high = -1e9, y_low = 1e9, y_high = -1e9, horizontal = 0.0, vertical = 0.0;
  auto extend = [&](const Eigen::Vector2d& p) {
    x_low = std::min(x_low, p.x()), x_high = std::max(x_high, p.x());
    y_low = std::min(y_low, p.y()), y_high = std::max(y_high, p.y());
  };
  for (const Eigen::Vector2d& v : a.model.outline_m) extend(v);
  for (const PointDisplacement& d : c.points) {
    extend(d.reference_m.head<2>());
    horizontal = std::max(horizontal, d.displacement_m.head<2>().norm());
    vertical = std::max(vertical, std::abs(d.displacement_m.z()));
  }
  const double width = 720, height = 560, margin = 60;
  const double extent = std::max({x_high - x_low, y_high - y_low, 1e-6});
  const double px_per_m = std::min(width - 2 * margin - 160, height - 2 * margin) / extent;
  auto sx = [&](double x) { return margin + (x - x_low) * px_per_m; };
  auto sy = [&](double y) { return height - margin - (y - y_low) * px_per_m; };
  // Arrows: the largest horizontal displacement drawn 40 px long; circles: the largest |dz|
  // 16 px in radius. Both scales are printed.
  const double arrow_scale = horizontal > 0 ? 40.0 / (horizontal * px_per_m) : 1.0;
  const double circle_px_per_m = vertical > 0 ? 16.0 / vertical : 0.0;
  const std::string down = report::SeriesColour(0), up = report::SeriesColour(1);
  report::Svg svg(width, height);
  svg.Text(width / 2, 24,
           fmt::format("Displacements {} − {}, plan view (x right, y up, {})", c.epoch_id,
                       a.reference_id, LengthUnitSymbol(a.model.unit)),
           report::Bold(report::Font(14, report::Anchor::kMiddle)));
  if (!a.model.outline_m.empty()) {
    std::vector<std::pair<double, double>> outline;
    for (const Eigen::Vector2d& v : a.model.outline_m) outline.emplace_back(sx(v.x()), sy(v.y()));
    report::Style style = report::Stroke("#444444");
    style.fill = "#f3f3f3";
    svg.Polygon(outline, style);
  }
  for (const PointDisplacement& d : c.points) {
    const double x = sx(d.reference_m.x()), y = sy(d.reference_m.y());
    const double r = std::max(1.5, circle_px_per_m * std::abs(d.displacement_m.z()));
    const std::string& colour = d.displacement_m.z() < 0 ? down : up;
    report::Style circle = report::Stroke(colour);
    if (d.significant) circle.fill = colour, circle.fill_opacity = 0.6;
    svg.Circle(x, y, r, circle);
    const Eigen::Vector2d arrow = arrow_scale * px_per_m * d.displacement_m.head<2>();
    svg.Line(x, y, x + arrow.x(), y - arrow.y(), report::Stroke("#222222", 1.2));
  }
  const double lx = width - 190;
  const std::vector<std::pair<std::string, std::string>> legend{
      {fmt::format("arrows: horizontal × {:.0f}", arrow_scale), "#000000"},
      {fmt::format("({:.3f} mm drawn 40 px)", kMm * horizontal), "#000000"},
      {"circles: radius ∝ |dz|", "#000000"},
      {fmt::format("({:.3f} mm drawn 16 px)", kMm * vertical), "#000000"},
      {"blue: down", down},
      {"red: up", up},
      {fmt::format("filled: displaced at α = {}", a.alpha), "#000000"},
      {"hollow: not significant", "#000000"},
      {fmt::format("model 1 {} = {:.0f} px", LengthUnitSymbol(a.model.unit), unit * px_per_m),
       "#000000"}};
  for (std::size_t k = 0; k < legend.size(); ++k) {
    // Pairs of lines, a gap between the pairs.
    svg.Text(lx, 70 + 18 * static_cast<double>(k) + 6 * static_cast<double>(k / 2), legend[k].first,
             report::Font(11, report::Anchor::kStart, legend[k].second));
  }
  return svg.Finish();
}

double SpanDistance(const DeflectionAnalysis& a, const PointDisplacement& d) {
  return (d.reference_m[a.model.span_axis] - a.model.root_m) / MetresPer(a.model.unit);
}

std::string DeflectionCurveSvg(const DeflectionAnalysis& a,
                               const std::map<std::string, bool>& control) {
  report::Plot plot;
  plot.x.label = fmt::format("distance from the root ({})", LengthUnitSymbol(a.model.unit));
  plot.y.label = "dz (mm)";
  for (const EpochComparison& c : a.comparisons) {
    if (IsDynamic(a, c.epoch_id)) continue;
    report::Series s;
    s.kind = report::Series::Kind::kPoints;
    s.label = c.epoch_id;
    s.colour = report::SeriesColour(plot.series.size() / 2);  // two series per epoch
    std::vector<const PointDisplacement*> points;
    for (const PointDisplacement& d : c.points) {
      if (!control.count(d.point_id)) points.push_back(&d);
    }
    std::sort(points.begin(), points.end(),
              [&](auto* p, auto* q) { return SpanDistance(a, *p) < SpanDistance(a, *q); });
    // The curve: the mean d_z of each span station (the points at one span distance), joined.
    const double kStation = 1e-3 / MetresPer(a.model.unit);
    report::Series mean;
    mean.colour = s.colour;
    int at_station = 0;
    for (const PointDisplacement* d : points) {
      const double span = SpanDistance(a, *d);
      const double dz = kMm * d->displacement_m.z();
      const double sigma = kMm * d->StandardErrors().z();
      s.x.push_back(span);
      s.y.push_back(dz);
      s.y_low.push_back(dz - sigma);
      s.y_high.push_back(dz + sigma);
      // One station: adjusted span positions within 1 mm of each other.
      if (mean.x.empty() || std::abs(span - mean.x.back()) > kStation) {
        mean.x.push_back(span);
        mean.y.push_back(dz);
        at_station = 1;
      } else {
        mean.y.back() += (dz - mean.y.back()) / ++at_station;
      }
    }
    plot.series.push_back(std::move(s));
    plot.series.push_back(std::move(mean));
  }
  return report::ChartSvg(
      {"Deflection along the span", "points ±1σ; line: the mean per span station", {plot}});
}

std::string TimeSeriesSvg(const DeflectionAnalysis& a) {
  report::Plot plot;
  plot.x.label = "time (ms)";
  plot.y.label = "dz (mm)";
  for (std::size_t p = 0; p < a.series_points.size(); ++p) {
    report::Series s;
    s.label = a.series_points[p];
    s.colour = report::SeriesColour(p);
    for (const SeriesSample& sample : a.series) {
      s.x.push_back(1e3 * sample.time_s);
      s.y.push_back(kMm * sample.dz_m[p]);
      s.y_low.push_back(kMm * (sample.dz_m[p] - sample.sigma_m[p]));
      s.y_high.push_back(kMm * (sample.dz_m[p] + sample.sigma_m[p]));
    }
    plot.series.push_back(std::move(s));
  }
  return report::ChartSvg({"Deflection against time", "±1σ", {plot}});
}

void SeriesSection(const DeflectionAnalysis& a, report::Section& section) {
  if (a.series.empty()) {
    section.Paragraph("No dynamic epochs.");
    return;
  }
  std::vector<std::string> header{"epoch", "time (ms)", "Δt (ms)"};
  for (const std::string& id : a.series_points) header.push_back(fmt::format("dz {} (mm)", id));
  Table t = NumberTable(std::move(header));
  for (const SeriesSample& s : a.series) {
    std::vector<std::string> row{s.epoch_id, fmt::format("{:.3f}", 1e3 * s.time_s),
                                 fmt::format("{:+.3f}", 1e3 * s.simultaneity_s)};
    for (std::size_t p = 0; p < s.dz_m.size(); ++p) {
      row.push_back(fmt::format("{:+.4f} ± {:.4f}", kMm * s.dz_m[p], kMm * s.sigma_m[p]));
    }
    t.rows.push_back(std::move(row));
  }
  section.Add(t);
  if (a.simultaneity) {
    const SimultaneityEffect& e = *a.simultaneity;
    section.Paragraph(fmt::format(
        "**Simultaneity.** The two exposures of a pair are {:.3f} ms apart at most (exposure "
        "log, trigger-calibrated instants). The series points move at up to {:.1f} mm/s (finite "
        "differences of the series), so the second camera sees a point up to {:.1f} µm from where "
        "the first saw it: the intersected point errs by up to about that much, against a median "
        "σ(dz) of {:.1f} µm — {}.",
        1e3 * e.max_offset_s, kMm * e.max_speed_m_per_s, kUm * e.error_bound_m,
        kUm * e.median_sigma_m,
        e.error_bound_m < e.median_sigma_m ? "below the measurement's own precision"
                                           : "not negligible: shorten Δt or correct for it"));
  }
}

std::string DisplacementsCsv(const DeflectionAnalysis& a) {
  using Cell = io::TableCell;
  io::TableWriter csv({"epoch", "point", "dx_mm", "dy_mm", "dz_mm", "sx_mm", "sy_mm", "sz_mm", "T",
                       "displaced", "w_z", "vertical_displaced"});
  for (const EpochComparison& c : a.comparisons) {
    for (const PointDisplacement& d : c.points) {
      const Eigen::Vector3d dx = kMm * d.displacement_m;
      const Eigen::Vector3d s = kMm * d.StandardErrors();
      csv.Row({c.epoch_id, d.point_id, Cell::Fixed(dx.x(), 6), Cell::Fixed(dx.y(), 6),
               Cell::Fixed(dx.z(), 6), Cell::Fixed(s.x(), 6), Cell::Fixed(s.y(), 6),
               Cell::Fixed(s.z(), 6), Cell::Fixed(d.test_statistic, 4), d.significant ? "1" : "0",
               Cell::Fixed(d.w_vertical, 4), d.vertical_significant ? "1" : "0"});
    }
  }
  return csv.text();
}

}  // namespace

std::vector<report::OutputFile> DeflectionReportFiles(const DeflectionAnalysis& a) {
  std::vector<report::OutputFile> files;
  std::map<std::string, bool> control;
  for (const EpochComparison& c : a.comparisons) {
    for (const std::string& id : c.congruence.stable) control[id] = true;
    for (const std::string& id : c.congruence.moved) control[id] = true;
  }
  for (const PlugCheck& p : a.plugs) control[p.point_id] = true;  // off the model: not on curves

  report::Document doc{"Deflection measurement: " + a.name, {}};
  report::Section& intro = doc.Add("", 0);
  intro.Paragraph(fmt::format(
      "Reference epoch: {}. Significance level α = {}. Displacements in mm, heights in inches.",
      a.reference_id, a.alpha));
  for (const std::string& warning : a.warnings) intro.Warning(warning);
  report::Section& epochs = doc.Add("Epochs");
  epochs.Paragraph(
      "Each epoch adjusted on the control grid (weighted control with its sigmas; the plugs as "
      "check points).");
  epochs.Add(EpochTable(a));
  RemovedSection(a, epochs);
  PlugSection(a, doc.Add("Plug heights"));
  CongruenceSection(a, doc.Add("Congruence of the control"));
  doc.Add("Displacements")
      .Paragraph(
          "Each epoch against the reference as free networks of their image measurements in the "
          "S-system of the congruent control (their known grid coordinates): the epochs share no "
          "observation, so Q_d = Q_k + Q_ref. T = dᵀQ_d⁻¹d against χ²(3); w_z = dz/σ(dz) against "
          "the two-sided normal quantile.");
  for (const EpochComparison& c : a.comparisons) {
    report::Section& section = doc.Add(c.epoch_id + " − " + a.reference_id, 3);
    if (!IsDynamic(a, c.epoch_id)) {
      const std::string name = "displacements-" + c.epoch_id + ".svg";
      files.push_back({name, PlanViewSvg(a, c)});
      section.Add(report::Figure{name, "displacements of " + c.epoch_id, "", ""});
    }
    DisplacementSection(a, c, section);
  }
  files.push_back({"deflection-curve.svg", DeflectionCurveSvg(a, control)});
  doc.Add("Deflection along the span")
      .Add(report::Figure{"deflection-curve.svg", "deflection curve", "", ""});
  report::Section& series = doc.Add("Dynamic series");
  if (!a.series.empty()) {
    files.push_back({"time-series.svg", TimeSeriesSvg(a)});
    series.Add(report::Figure{"time-series.svg", "time series", "", ""});
  }
  SeriesSection(a, series);
  files.push_back({"report.md", doc.Markdown()});
  files.push_back({"displacements.csv", DisplacementsCsv(a)});
  return files;
}

std::vector<std::string> WriteDeflectionReport(const DeflectionAnalysis& a,
                                               const std::filesystem::path& directory) {
  std::vector<std::string> names;
  for (const auto& path : report::WriteFiles(directory, DeflectionReportFiles(a))) {
    names.push_back(path.filename().string());
  }
  return names;
}

}  // namespace rtcal::deflection
