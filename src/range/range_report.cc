// The report of `rtcal_ba range`: Markdown, CSV and SVG, written atomically.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/site_frame.h"
#include "rtcal/range/range_file.h"

#include "core/one_in.h"
#include "core/xml_escape.h"

namespace rtcal::range {
namespace {

namespace fs = std::filesystem;

// A component in the unit a reader wants: arc seconds for angles, metres for lengths.
double Display(const ComponentBias& c, double value) {
  return c.unit == "rad" ? value / kArcSecond : value;
}
const char* DisplayUnit(const ComponentBias& c) { return c.unit == "rad" ? "″" : "m"; }

std::string TruthLine(const char* what, const TruthComparison& t) {
  return fmt::format("| {} | {} | {:.4f} | {:.4f} | {:.3f} | {:.3f} |\n", what, t.epochs,
                     t.rms_error_m, t.rms_predicted_m, t.ratio, t.mean_normalised_square);
}

// One panel of the error plot: errors as dots, ±σ (combined) as a band, the bias as a line.
std::string ErrorPanel(const Evaluation& e, int axis, double left, double top, double width,
                       double height) {
  const ComponentBias& c = e.components[axis];
  const double t0 = e.epochs.front().time_s;
  const double t1 = e.epochs.back().time_s;
  double extent = 0.0;
  for (const EvaluationEpoch& p : e.epochs) {
    extent = std::max({extent, std::abs(p.error[axis]), 2.0 * p.sigma[axis]});
  }
  extent *= 1.1;
  auto sx = [&](double t) { return left + (t - t0) / std::max(t1 - t0, 1e-9) * width; };
  auto sy = [&](double v) { return top + height / 2.0 - v / extent * height / 2.0; };
  std::string svg = fmt::format(
      "<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='none' stroke='#444'/>\n",
      left, top, width, height);
  std::string upper, lower;
  for (const EvaluationEpoch& p : e.epochs) {
    upper += fmt::format("{:.1f},{:.1f} ", sx(p.time_s), sy(c.bias + p.sigma[axis]));
  }
  for (auto p = e.epochs.rbegin(); p != e.epochs.rend(); ++p) {
    lower += fmt::format("{:.1f},{:.1f} ", sx(p->time_s), sy(c.bias - p->sigma[axis]));
  }
  svg += fmt::format("<polygon points='{}{}' fill='#1f77b4' fill-opacity='0.18'/>\n", upper, lower);
  svg += fmt::format(
      "<line x1='{0:.1f}' y1='{1:.1f}' x2='{2:.1f}' y2='{1:.1f}' stroke='#888'/>"
      "<line x1='{0:.1f}' y1='{3:.1f}' x2='{2:.1f}' y2='{3:.1f}' stroke='#d62728' "
      "stroke-dasharray='6,3'/>\n",
      left, sy(0.0), left + width, sy(c.bias));
  for (const double t : {t0, 0.5 * (t0 + t1), t1}) {
    svg += fmt::format(
        "<text x='{:.1f}' y='{:.1f}' font-size='10' text-anchor='middle'>{:.1f} s"
        "</text>",
        sx(t), top + height + 12, t);
  }
  for (const EvaluationEpoch& p : e.epochs) {
    svg += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='1.3' fill='#222'/>", sx(p.time_s),
                       sy(p.error[axis]));
  }
  svg += fmt::format(
      "\n<text x='{:.1f}' y='{:.1f}' font-size='12'>{}: bias {:.3g} ± {:.2g} {} (t = {:.1f}{})"
      "</text>\n<text x='{:.1f}' y='{:.1f}' font-size='10' text-anchor='end'>{:+.3g}</text>"
      "<text x='{:.1f}' y='{:.1f}' font-size='10' text-anchor='end'>{:+.3g}</text>\n",
      left + 4, top + 14, XmlEscaped(c.name), Display(c, c.bias), Display(c, c.standard_error),
      DisplayUnit(c), c.t, c.significant ? ", significant" : "", left - 4, top + 10,
      Display(c, extent), left - 4, top + height, Display(c, -extent));
  return svg;
}

std::string ErrorPlotSvg(const Evaluation& e) {
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='900' height='640' "
      "font-family='sans-serif'>\n<rect width='900' height='640' fill='white'/>\n<text x='450' "
      "y='22' font-size='14' text-anchor='middle'>{} − photogrammetric reference: errors against "
      "time ({:.1f} … {:.1f} s)</text>\n<text x='450' y='40' font-size='11' "
      "text-anchor='middle'>dots: errors; band: bias ± combined σ (instrument and reference); "
      "dashed: bias</text>\n",
      XmlEscaped(e.instrument_id), e.epochs.front().time_s, e.epochs.back().time_s);
  for (int axis = 0; axis < 3; ++axis) svg += ErrorPanel(e, axis, 80, 55 + axis * 195, 790, 170);
  return svg + "</svg>\n";
}

std::string PlanSvg(const RangeJob& job, const RangeRun& run) {
  std::vector<Eigen::Vector2d> points;
  for (const StationInfo& s : run.stations) points.push_back(s.position_in_site.head<2>());
  for (const TrackPoint& p : run.track.points) points.push_back(p.position_in_site.head<2>());
  Eigen::Vector2d low = points.front(), high = points.front();
  for (const Eigen::Vector2d& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double span = std::max((high - low).maxCoeff(), 1.0) * 1.1;
  const Eigen::Vector2d centre = 0.5 * (low + high);
  const double size = 600.0;
  auto sx = [&](double e) { return 50.0 + (e - centre.x() + span / 2) / span * size; };
  auto sy = [&](double n) { return 70.0 + (centre.y() + span / 2 - n) / span * size; };
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='700' height='720' "
      "font-family='sans-serif'>\n<rect width='700' height='720' fill='white'/>\n<text x='350' "
      "y='22' font-size='14' text-anchor='middle'>Plan view (site frame, east → right, north ↑; "
      "square {:.0f} m across)</text>\n<text x='350' y='40' font-size='11' "
      "text-anchor='middle'>{}</text>\n",
      span, XmlEscaped(fs::path(job.source).filename().string()));
  std::string line;
  for (const TrackPoint& p : run.track.points) {
    line += fmt::format("{:.1f},{:.1f} ", sx(p.position_in_site.x()), sy(p.position_in_site.y()));
  }
  svg +=
      fmt::format("<polyline points='{}' fill='none' stroke='#1f77b4' stroke-width='2'/>\n", line);
  for (const StationInfo& s : run.stations) {
    const double x = sx(s.position_in_site.x());
    const double y = sy(s.position_in_site.y());
    svg += fmt::format(
        "<polygon points='{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}' fill='{}'/>"
        "<text x='{:.1f}' y='{:.1f}' font-size='12'>{}</text>\n",
        x, y - 7, x - 6, y + 5, x + 6, y + 5, s.camera ? "#2ca02c" : "#d62728", x + 8, y + 4,
        XmlEscaped(s.id));
  }
  svg +=
      "<text x='50' y='700' font-size='11'>red: theodolite stations; green: camera stations; "
      "blue: the triangulated track</text>\n";
  return svg + "</svg>\n";
}

std::string TrackCsv(const RangeSession& session, const RangeRun& run) {
  std::string csv =
      "time_s,east_m,north_m,up_m,latitude_deg,longitude_deg,height_m,sigma_east_m,"
      "sigma_north_m,sigma_up_m,cov_en_m2,cov_eu_m2,cov_nu_m2,stations,interpolated,sigma0,"
      "smoothed_east_m,smoothed_north_m,smoothed_up_m,smoothed_sigma_east_m,"
      "smoothed_sigma_north_m,smoothed_sigma_up_m,velocity_east_m_s,velocity_north_m_s,"
      "velocity_up_m_s\n";
  for (std::size_t k = 0; k < run.track.points.size(); ++k) {
    const TrackPoint& p = run.track.points[k];
    const geo::Geodetic g = session.GeodeticFromSite(p.position_in_site);
    const Eigen::Matrix3d& c = p.covariance_m2;
    csv += fmt::format(
        "{:.6f},{:.4f},{:.4f},{:.4f},{:.10f},{:.10f},{:.4f},{:.5f},{:.5f},{:.5f},{:.6e},{:.6e},"
        "{:.6e},{},{},{:.3f}",
        p.time_s, p.position_in_site.x(), p.position_in_site.y(), p.position_in_site.z(),
        g.latitude_rad / kDegree, g.longitude_rad / kDegree, g.height_m, std::sqrt(c(0, 0)),
        std::sqrt(c(1, 1)), std::sqrt(c(2, 2)), c(0, 1), c(0, 2), c(1, 2), p.stations,
        p.interpolated, p.sigma0);
    if (run.smoothed) {
      const SmoothedPoint& s = run.smoothed->points[k];
      csv += fmt::format(",{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f}\n",
                         s.position_in_site.x(), s.position_in_site.y(), s.position_in_site.z(),
                         std::sqrt(s.covariance_m2(0, 0)), std::sqrt(s.covariance_m2(1, 1)),
                         std::sqrt(s.covariance_m2(2, 2)), s.velocity_in_site.x(),
                         s.velocity_in_site.y(), s.velocity_in_site.z());
    } else {
      csv += ",,,,,,,,,\n";
    }
  }
  return csv;
}

std::string EvaluationCsv(const Evaluation& e) {
  std::string csv = "time_s";
  for (const ComponentBias& c : e.components) {
    csv += fmt::format(",{0}_error_{1},{0}_sigma_{1}", c.name, c.unit);
  }
  csv += "\n";
  for (const EvaluationEpoch& p : e.epochs) {
    csv += fmt::format("{:.6f}", p.time_s);
    for (int axis = 0; axis < 3; ++axis) {
      csv += fmt::format(",{:.6e},{:.6e}", p.error[axis], p.sigma[axis]);
    }
    csv += "\n";
  }
  return csv;
}

std::string ReportMarkdown(const RangeJob& job, const RangeRun& run) {
  std::string md = fmt::format(
      "# Range triangulation: {}\n\nSite frame: east-north-up at {:.6f}° N, {:.6f}° E, {:.1f} m "
      "(WGS84 ellipsoidal height); metres, seconds; covariances a priori (σ0 = 1). Model and "
      "formulas: docs/range.md.\n\n## Stations\n\n| station | kind | east (m) | north (m) | up "
      "(m) | samples | orientation |\n|---|---|---|---|---|---|---|\n",
      job.source, job.site_origin.latitude_rad / kDegree, job.site_origin.longitude_rad / kDegree,
      job.site_origin.height_m);
  std::size_t camera = 0;
  for (const StationInfo& s : run.stations) {
    std::string orientation = "surveyed; azimuth zero and level as stated";
    if (s.camera && camera < run.resections.size()) {
      const orient::ResectionResult& r = run.resections[camera++];
      orientation = fmt::format(
          "resection, σ0 {:.2f}, centre σ {:.3f}/{:.3f}/{:.3f} m, rotation σ {:.1f}/{:.1f}/{:.1f}″",
          r.summary.sigma0, r.centre_sigma_m.x(), r.centre_sigma_m.y(), r.centre_sigma_m.z(),
          r.rotation_sigma_rad.x() / kArcSecond, r.rotation_sigma_rad.y() / kArcSecond,
          r.rotation_sigma_rad.z() / kArcSecond);
    }
    md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {} | {} |\n", s.id,
                      s.camera ? "camera" : "theodolite", s.position_in_site.x(),
                      s.position_in_site.y(), s.position_in_site.z(), s.samples, orientation);
  }
  int interpolated = 0, rays = 0;
  double variance = 0.0, sigma0 = 0.0;
  for (const TrackPoint& p : run.track.points) {
    interpolated += p.interpolated;
    rays += p.stations;
    variance += p.covariance_m2.trace() / 3.0;
    sigma0 += p.sigma0 * p.sigma0;
  }
  const double n = static_cast<double>(run.track.points.size());
  md += fmt::format(
      "\n## Track\n\n{} epochs ({:.3f} … {:.3f} s), {} rays of which {} interpolated in time, {} "
      "epochs skipped (fewer than two stations). RMS a-priori σ per coordinate {:.4f} m; RMS "
      "a-posteriori σ0 {:.2f}.\n\nRelative precision (range / σ per coordinate): **{}** (median "
      "over the epochs; worst {}, best {}).\n",
      run.track.points.size(), run.track.points.front().time_s, run.track.points.back().time_s,
      rays, interpolated, run.track.skipped_epochs_s.size(), std::sqrt(variance / n),
      std::sqrt(sigma0 / n), OneIn(run.precision.median), OneIn(run.precision.worst),
      OneIn(run.precision.best));
  if (run.smoothed) {
    md += fmt::format(
        "\nSmoothed ({}, process noise {:g} {}): relative precision **{}** (median; the "
        "stations' constant errors included).\n",
        run.smoothed->model == MotionModel::kConstantVelocity ? "constant velocity"
                                                              : "constant acceleration",
        run.smoothed->process_noise,
        run.smoothed->model == MotionModel::kConstantVelocity ? "m²/s³" : "m²/s⁵",
        OneIn(run.smoothed_precision->median));
  }
  if (run.truth) {
    md +=
        "\n### Against the truth\n\n| track | epochs | RMS error (m) | RMS predicted σ (m) | "
        "ratio | mean eᵀC⁻¹e / 3 |\n|---|---|---|---|---|---|\n";
    md += TruthLine("per epoch", *run.truth);
    if (run.smoothed_truth) md += TruthLine("smoothed", *run.smoothed_truth);
  }
  md += "\n![plan view](plan.svg)\n";
  for (const Evaluation& e : run.evaluations) {
    md += fmt::format(
        "\n## Evaluation of {}\n\n{} epochs compared ({} outside the reference left out); "
        "errors = instrument − reference, σ combined; bias standard error √(s²/n + σ_sys²); "
        "significant when |t| > {:.2f}.\n\n| component | bias | standard error | t | "
        "significant | RMS | scatter | scatter / σ |\n|---|---|---|---|---|---|---|---|\n",
        e.instrument_id, e.epochs.size(), e.outside_reference, e.critical_value);
    for (const ComponentBias& c : e.components) {
      md += fmt::format(
          "| {} | {:.4g} {} | {:.3g} {} | {:.2f} | {} | {:.4g} {} | {:.4g} {} | "
          "{:.3f} |\n",
          c.name, Display(c, c.bias), DisplayUnit(c), Display(c, c.standard_error), DisplayUnit(c),
          c.t, c.significant ? "yes" : "no", Display(c, c.rms), DisplayUnit(c),
          Display(c, c.scatter), DisplayUnit(c), c.noise_ratio);
    }
    md += fmt::format("\n![errors of {0}](errors-{0}.svg)\n", e.instrument_id);
  }
  md +=
      "\nFiles: track.csv (per epoch), evaluation-<instrument>.csv, plan.svg, "
      "errors-<instrument>.svg.\n";
  return md;
}

}  // namespace

std::vector<fs::path> WriteRangeReport(const RangeJob& job, const RangeRun& run,
                                       const fs::path& directory) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    throw InputError(fmt::format("cannot create the report directory: {}", error.message()),
                     {directory.string(), 0, 0, ""});
  }
  if (run.track.points.empty()) {
    throw InvalidArgumentError("run.track", "at least one epoch", "an empty track");
  }
  const RangeSession session(job.site_origin);
  std::vector<fs::path> written;
  auto write = [&](const std::string& name, const std::string& content) {
    WriteFileAtomically(directory / name, content);
    written.push_back(directory / name);
  };
  write("track.csv", TrackCsv(session, run));
  write("plan.svg", PlanSvg(job, run));
  for (const Evaluation& e : run.evaluations) {
    write("evaluation-" + e.instrument_id + ".csv", EvaluationCsv(e));
    write("errors-" + e.instrument_id + ".svg", ErrorPlotSvg(e));
  }
  write("report.md", ReportMarkdown(job, run));
  return written;
}

}  // namespace rtcal::range
