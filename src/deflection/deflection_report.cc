#include "rtcal/deflection/deflection_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "core/xml_escape.h"
#include "deflection/svg_plot.h"

namespace rtcal::deflection {
namespace {

constexpr double kMm = 1e3;  // metres → millimetres
constexpr double kUm = 1e6;  // metres → micrometres
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

const char* Colour(std::size_t k) { return kColours[k % (sizeof kColours / sizeof *kColours)]; }

bool IsDynamic(const DeflectionAnalysis& a, const std::string& epoch_id) {
  for (const EpochSummary& e : a.epochs) {
    if (e.id == epoch_id) return e.time_s.has_value();
  }
  return false;
}

const char* YesNo(bool value) { return value ? "yes" : "no"; }

std::string EpochTable(const DeflectionAnalysis& a) {
  std::string md =
      "| epoch | load | images | points | σ0 | redundancy | χ² test | RMS point σ (µm) | time (ms) "
      "| Δt (ms) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const EpochSummary& e : a.epochs) {
    md += fmt::format("| {} | {} | {} | {} | {:.3f} | {} | {} | {:.1f} | {} | {} |\n", e.id,
                      e.load.empty() ? "—" : e.load, e.images, e.points, e.sigma0, e.redundancy,
                      e.chi_square_passed ? "passed" : "rejected", kUm * e.rms_point_sigma_m,
                      e.time_s ? fmt::format("{:.3f}", 1e3 * *e.time_s) : "—",
                      e.simultaneity_s ? fmt::format("{:+.3f}", 1e3 * *e.simultaneity_s) : "—");
  }
  return md;
}

std::string PlugTable(const DeflectionAnalysis& a) {
  if (a.plugs.empty()) return "No check points (plugs) in the epochs.\n";
  std::string md = fmt::format(
      "Measured height (adjusted z of the plug's top, control datum) against the machined height; "
      "σ the adjustment's predicted standard error; within: |w| below the two-sided normal "
      "quantile at α = {}.\n\n"
      "| epoch | plug | known (in) | measured (in) | difference (µm) | σ (µm) | w | within |\n"
      "|---|---|---|---|---|---|---|---|\n",
      a.alpha);
  int within = 0;
  for (const PlugCheck& p : a.plugs) {
    within += p.within ? 1 : 0;
    md += fmt::format("| {} | {} | {:.4f} | {:.4f} | {:+.1f} | {:.1f} | {:+.2f} | {} |\n",
                      p.epoch_id, p.point_id, p.known_height_m / kInch, p.measured_height_m / kInch,
                      kUm * p.difference_m, kUm * p.sigma_m, p.w, YesNo(p.within));
  }
  md += fmt::format("\n{} of {} plug heights within their predicted precision.\n", within,
                    a.plugs.size());
  return md;
}

std::string CongruenceTable(const DeflectionAnalysis& a) {
  std::string md = fmt::format(
      "Global congruence test of the control between the reference epoch ({}) and each epoch: "
      "ΔΩ = Ω_joint − Ω_ref − Ω_k (the control's differences d_cᵀQ⁺d_c), h = 3n − 7, "
      "F = (ΔΩ / h) / s0² with s0² = (Ω_ref + Ω_k) / f, against F(h, f) at α = {}; moved points "
      "localised one by one.\n\n"
      "| epoch | control points | ΔΩ | h | f | s0² | F | critical | congruent | moved (Ω "
      "reduction) | rest: F / critical |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
      a.reference_id, a.alpha);
  for (const EpochComparison& c : a.comparisons) {
    const CongruenceTest& t = c.congruence;
    std::string moved;
    for (std::size_t k = 0; k < t.moved.size(); ++k) {
      moved += fmt::format("{}{} ({:.1f})", k ? ", " : "", t.moved[k], t.moved_reduction[k]);
    }
    md += fmt::format(
        "| {} | {} | {:.1f} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {} | {} | {:.3f} / {:.3f} |\n",
        c.epoch_id, t.control_points, t.statistic, t.degrees_of_freedom, t.redundancy,
        t.variance_factor, t.f_statistic, t.critical, YesNo(t.congruent),
        moved.empty() ? "—" : moved, t.remaining_f_statistic, t.remaining_critical);
  }
  return md;
}

std::string DisplacementTable(const DeflectionAnalysis& a, const EpochComparison& c) {
  std::string md = fmt::format(
      "#### {} − {}\n\nDatum: {}. {} of {} points displaced at α = {} (3-D test).\n\n"
      "| point | dx (mm) | dy (mm) | dz (mm) | σx (mm) | σy (mm) | σz (mm) | T (χ²(3)) | displaced "
      "| w_z | vertical |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
      c.epoch_id, a.reference_id, c.datum, c.significant, c.points.size(), a.alpha);
  for (const PointDisplacement& d : c.points) {
    const Eigen::Vector3d s = d.StandardErrors();
    md += fmt::format(
        "| {} | {:+.4f} | {:+.4f} | {:+.4f} | {:.4f} | {:.4f} | {:.4f} | {:.2f} | {} | {:+.2f} | "
        "{} "
        "|\n",
        d.point_id, kMm * d.displacement_m.x(), kMm * d.displacement_m.y(),
        kMm * d.displacement_m.z(), kMm * s.x(), kMm * s.y(), kMm * s.z(), d.test_statistic,
        YesNo(d.significant), d.w_vertical, YesNo(d.vertical_significant));
  }
  return md + "\n";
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
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{0:.0f}' height='{1:.0f}' viewBox='0 0 "
      "{0:.0f} {1:.0f}' font-family='sans-serif'>\n<rect width='100%' height='100%' "
      "fill='white'/>\n<text x='{2:.0f}' y='24' font-size='14' text-anchor='middle'>"
      "Displacements {3} − {4}, plan view (x right, y up, {5})</text>\n",
      width, height, width / 2, XmlEscaped(c.epoch_id), XmlEscaped(a.reference_id),
      LengthUnitSymbol(a.model.unit));
  if (!a.model.outline_m.empty()) {
    std::string points;
    for (const Eigen::Vector2d& v : a.model.outline_m) {
      points += fmt::format("{:.1f},{:.1f} ", sx(v.x()), sy(v.y()));
    }
    svg += fmt::format("<polygon points='{}' fill='#f3f3f3' stroke='#444'/>\n", points);
  }
  for (const PointDisplacement& d : c.points) {
    const double x = sx(d.reference_m.x()), y = sy(d.reference_m.y());
    const double r = std::max(1.5, circle_px_per_m * std::abs(d.displacement_m.z()));
    const char* colour = d.displacement_m.z() < 0 ? "#1f77b4" : "#d62728";
    svg += fmt::format(
        "<circle cx='{:.1f}' cy='{:.1f}' r='{:.1f}' fill='{}' stroke='{}' "
        "fill-opacity='{}'/>\n",
        x, y, r, d.significant ? colour : "none", colour, d.significant ? "0.6" : "1");
    const Eigen::Vector2d arrow = arrow_scale * px_per_m * d.displacement_m.head<2>();
    svg += fmt::format(
        "<line x1='{:.1f}' y1='{:.1f}' x2='{:.1f}' y2='{:.1f}' stroke='#222' "
        "stroke-width='1.2'/>\n",
        x, y, x + arrow.x(), y - arrow.y());
  }
  const double lx = width - 190;
  svg += fmt::format(
      "<text x='{0:.0f}' y='70' font-size='11'>arrows: horizontal × {1:.0f}</text>\n"
      "<text x='{0:.0f}' y='88' font-size='11'>({2:.3f} mm drawn 40 px)</text>\n"
      "<text x='{0:.0f}' y='112' font-size='11'>circles: radius ∝ |dz|</text>\n"
      "<text x='{0:.0f}' y='130' font-size='11'>({3:.3f} mm drawn 16 px)</text>\n"
      "<text x='{0:.0f}' y='154' font-size='11' fill='#1f77b4'>blue: down</text>\n"
      "<text x='{0:.0f}' y='172' font-size='11' fill='#d62728'>red: up</text>\n"
      "<text x='{0:.0f}' y='196' font-size='11'>filled: displaced at α = {4}</text>\n"
      "<text x='{0:.0f}' y='214' font-size='11'>hollow: not significant</text>\n"
      "<text x='{0:.0f}' y='238' font-size='11'>model 1 {5} = {6:.0f} px</text>\n",
      lx, arrow_scale, kMm * horizontal, kMm * vertical, a.alpha, LengthUnitSymbol(a.model.unit),
      unit * px_per_m);
  return svg + "</svg>\n";
}

double SpanDistance(const DeflectionAnalysis& a, const PointDisplacement& d) {
  return (d.reference_m[a.model.span_axis] - a.model.root_m) / MetresPer(a.model.unit);
}

std::string DeflectionCurveSvg(const DeflectionAnalysis& a,
                               const std::map<std::string, bool>& control) {
  std::vector<PlotSeries> series;
  for (const EpochComparison& c : a.comparisons) {
    if (IsDynamic(a, c.epoch_id)) continue;
    PlotSeries s;
    s.label = c.epoch_id;
    s.colour = Colour(series.size() / 2);  // two series per epoch: points and curve
    s.joined = false;
    std::vector<const PointDisplacement*> points;
    for (const PointDisplacement& d : c.points) {
      if (!control.count(d.point_id)) points.push_back(&d);
    }
    std::sort(points.begin(), points.end(),
              [&](auto* p, auto* q) { return SpanDistance(a, *p) < SpanDistance(a, *q); });
    // The curve: the mean d_z of each span station (the points at one span distance), joined.
    const double kStation = 1e-3 / MetresPer(a.model.unit);
    PlotSeries mean;
    mean.colour = s.colour;
    int at_station = 0;
    for (const PointDisplacement* d : points) {
      const double span = SpanDistance(a, *d);
      const double dz = kMm * d->displacement_m.z();
      s.x.push_back(span);
      s.y.push_back(dz);
      s.error.push_back(kMm * d->StandardErrors().z());
      // One station: adjusted span positions within 1 mm of each other.
      if (mean.x.empty() || std::abs(span - mean.x.back()) > kStation) {
        mean.x.push_back(span);
        mean.y.push_back(dz);
        at_station = 1;
      } else {
        mean.y.back() += (dz - mean.y.back()) / ++at_station;
      }
    }
    series.push_back(std::move(s));
    series.push_back(std::move(mean));
  }
  return LinePlotSvg(
      {"Deflection along the span (points ±1σ, line: mean per span station)",
       fmt::format("distance from the root ({})", LengthUnitSymbol(a.model.unit)), "dz (mm)"},
      series);
}

std::string TimeSeriesSvg(const DeflectionAnalysis& a) {
  std::vector<PlotSeries> series;
  for (std::size_t p = 0; p < a.series_points.size(); ++p) {
    PlotSeries s;
    s.label = a.series_points[p];
    s.colour = Colour(p);
    for (const SeriesSample& sample : a.series) {
      s.x.push_back(1e3 * sample.time_s);
      s.y.push_back(kMm * sample.dz_m[p]);
      s.error.push_back(kMm * sample.sigma_m[p]);
    }
    series.push_back(std::move(s));
  }
  return LinePlotSvg({"Deflection against time (±1σ)", "time (ms)", "dz (mm)"}, series);
}

std::string SeriesSection(const DeflectionAnalysis& a) {
  if (a.series.empty()) return "No dynamic epochs.\n";
  std::string md = "| epoch | time (ms) | Δt (ms) |";
  std::string rule = "|---|---|---|";
  for (const std::string& id : a.series_points) {
    md += fmt::format(" dz {} (mm) |", id);
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (const SeriesSample& s : a.series) {
    md += fmt::format("| {} | {:.3f} | {:+.3f} |", s.epoch_id, 1e3 * s.time_s,
                      1e3 * s.simultaneity_s);
    for (std::size_t p = 0; p < s.dz_m.size(); ++p) {
      md += fmt::format(" {:+.4f} ± {:.4f} |", kMm * s.dz_m[p], kMm * s.sigma_m[p]);
    }
    md += "\n";
  }
  if (a.simultaneity) {
    const SimultaneityEffect& e = *a.simultaneity;
    md += fmt::format(
        "\n**Simultaneity.** The two exposures of a pair are {:.3f} ms apart at most (exposure "
        "log, trigger-calibrated instants). The series points move at up to {:.1f} mm/s (finite "
        "differences of the series), so the second camera sees a point up to {:.1f} µm from where "
        "the first saw it: the intersected point errs by up to about that much, against a median "
        "σ(dz) of {:.1f} µm — {}.\n",
        1e3 * e.max_offset_s, kMm * e.max_speed_m_per_s, kUm * e.error_bound_m,
        kUm * e.median_sigma_m,
        e.error_bound_m < e.median_sigma_m ? "below the measurement's own precision"
                                           : "not negligible: shorten Δt or correct for it");
  }
  return md;
}

}  // namespace

std::vector<std::string> WriteDeflectionReport(const DeflectionAnalysis& a,
                                               const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError("cannot create the report directory: " + error.message(),
                     {directory.string(), 0, 0, ""});
  }
  std::vector<std::pair<std::string, std::string>> files;
  std::map<std::string, bool> control;
  for (const EpochComparison& c : a.comparisons) {
    for (const std::string& id : c.congruence.stable) control[id] = true;
    for (const std::string& id : c.congruence.moved) control[id] = true;
  }
  for (const PlugCheck& p : a.plugs) control[p.point_id] = true;  // off the model: not on curves

  std::string md = fmt::format(
      "# Deflection measurement: {}\n\nReference epoch: {}. Significance level α = {}. "
      "Displacements in mm, heights in inches.\n\n## Epochs\n\nEach epoch adjusted on the control "
      "grid (weighted control with its sigmas; the plugs as check points).\n\n{}\n",
      a.name, a.reference_id, a.alpha, EpochTable(a));
  md += "## Plug heights\n\n" + PlugTable(a) + "\n";
  md += "## Congruence of the control\n\n" + CongruenceTable(a) + "\n";
  md +=
      "## Displacements\n\nEach epoch against the reference as free networks of their image "
      "measurements in the S-system of the congruent control (their known grid coordinates): "
      "the epochs share no observation, so Q_d = Q_k + Q_ref. T = dᵀQ_d⁻¹d against χ²(3); "
      "w_z = dz/σ(dz) against the two-sided normal quantile.\n\n";
  std::string csv =
      "epoch,point,dx_mm,dy_mm,dz_mm,sx_mm,sy_mm,sz_mm,T,displaced,w_z,vertical_displaced\n";
  for (const EpochComparison& c : a.comparisons) {
    if (!IsDynamic(a, c.epoch_id)) {
      const std::string name = "displacements-" + c.epoch_id + ".svg";
      md += fmt::format("![displacements of {}]({})\n\n", c.epoch_id, name);
      files.emplace_back(name, PlanViewSvg(a, c));
    }
    md += DisplacementTable(a, c);
    for (const PointDisplacement& d : c.points) {
      const Eigen::Vector3d s = d.StandardErrors();
      csv += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.4f},{},{:.4f},{}\n",
                         c.epoch_id, d.point_id, kMm * d.displacement_m.x(),
                         kMm * d.displacement_m.y(), kMm * d.displacement_m.z(), kMm * s.x(),
                         kMm * s.y(), kMm * s.z(), d.test_statistic, d.significant ? 1 : 0,
                         d.w_vertical, d.vertical_significant ? 1 : 0);
    }
  }
  md += "## Deflection along the span\n\n![deflection curve](deflection-curve.svg)\n\n";
  files.emplace_back("deflection-curve.svg", DeflectionCurveSvg(a, control));
  md += "## Dynamic series\n\n";
  if (!a.series.empty()) {
    md += "![time series](time-series.svg)\n\n";
    files.emplace_back("time-series.svg", TimeSeriesSvg(a));
  }
  md += SeriesSection(a);
  files.emplace_back("report.md", md);
  files.emplace_back("displacements.csv", csv);

  std::vector<std::string> names;
  for (const auto& [name, content] : files) {
    WriteFileAtomically(directory / name, content);
    names.push_back(name);
  }
  return names;
}

}  // namespace rtcal::deflection
