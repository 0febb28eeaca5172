// The report of `rtcal_ba range`: Markdown, CSV and SVG, built with report's toolkit and written
// by it (atomically).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/site_frame.h"
#include "rtcal/range/range_file.h"
#include "rtcal/report/document.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::range {
namespace {

namespace fs = std::filesystem;
using report::OneIn;

// A component in the unit a reader wants: arc seconds for angles, metres for lengths.
double Display(const ComponentBias& c, double value) {
  return c.unit == "rad" ? value / kArcSecond : value;
}
const char* DisplayUnit(const ComponentBias& c) { return c.unit == "rad" ? "″" : "m"; }

std::vector<std::string> TruthRow(const char* what, const TruthComparison& t) {
  return {what,
          std::to_string(t.epochs),
          fmt::format("{:.4f}", t.rms_error_m),
          fmt::format("{:.4f}", t.rms_predicted_m),
          fmt::format("{:.3f}", t.ratio),
          fmt::format("{:.3f}", t.mean_normalised_square)};
}

// One panel of the error plot: errors as dots, ±σ (combined) as a band, the bias as a line.
report::Plot ErrorPanel(const Evaluation& e, int axis) {
  const ComponentBias& c = e.components[axis];
  report::Plot plot;
  plot.title = fmt::format("{}: bias {:.3g} ± {:.2g} {} (t = {:.1f}{})", c.name, Display(c, c.bias),
                           Display(c, c.standard_error), DisplayUnit(c), c.t,
                           c.significant ? ", significant" : "");
  plot.x.label = axis == 2 ? "time (s)" : "";
  plot.x.padding = 0.0;
  plot.y.label = fmt::format("error ({})", DisplayUnit(c));
  report::Series band;
  band.kind = report::Series::Kind::kBand;
  band.opacity = 0.18;
  report::Series errors;
  errors.kind = report::Series::Kind::kPoints;
  errors.colour = "#222222";
  errors.marker_radius = 1.3;
  for (const EvaluationEpoch& p : e.epochs) {
    band.x.push_back(p.time_s);
    band.y_low.push_back(Display(c, c.bias - p.sigma[axis]));
    band.y_high.push_back(Display(c, c.bias + p.sigma[axis]));
    errors.x.push_back(p.time_s);
    errors.y.push_back(Display(c, p.error[axis]));
  }
  plot.series = {band, errors};
  plot.y_references = {{0.0, "", "#888888", ""}, {Display(c, c.bias), "", "#d62728", "6 3"}};
  return plot;
}

std::string ErrorPlotSvg(const Evaluation& e) {
  report::Chart chart;
  chart.title =
      fmt::format("{} − photogrammetric reference: errors against time ({:.1f} … {:.1f} s)",
                  e.instrument_id, e.epochs.front().time_s, e.epochs.back().time_s);
  chart.subtitle = "dots: errors; band: bias ± combined σ (instrument and reference); dashed: bias";
  chart.width = 900;
  chart.panel_height = 200;
  for (int axis = 0; axis < 3; ++axis) chart.panels.push_back(ErrorPanel(e, axis));
  return report::ChartSvg(chart);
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
  report::Svg svg(700, 720);
  svg.Text(
      350, 22,
      fmt::format("Plan view (site frame, east → right, north ↑; square {:.0f} m across)", span),
      report::Bold(report::Font(14, report::Anchor::kMiddle)));
  svg.Text(350, 40, fs::path(job.source).filename().string(),
           report::Font(11, report::Anchor::kMiddle));
  std::vector<std::pair<double, double>> line;
  for (const TrackPoint& p : run.track.points) {
    line.emplace_back(sx(p.position_in_site.x()), sy(p.position_in_site.y()));
  }
  svg.Polyline(line, report::Stroke(report::SeriesColour(0), 2));
  for (const StationInfo& s : run.stations) {
    const double x = sx(s.position_in_site.x());
    const double y = sy(s.position_in_site.y());
    svg.Polygon({{x, y - 7}, {x - 6, y + 5}, {x + 6, y + 5}},
                report::Fill(s.camera ? report::SeriesColour(2) : report::SeriesColour(1)));
    svg.Text(x + 8, y + 4, s.id, report::Font(12));
  }
  svg.Text(50, 700,
           "red: theodolite stations; green: camera stations; blue: the triangulated track",
           report::Font(11));
  return svg.Finish();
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
  using report::Align;
  report::Document doc{"Range triangulation: " + job.source, {}};
  doc.Add("", 0).Paragraph(fmt::format(
      "Site frame: east-north-up at {:.6f}° N, {:.6f}° E, {:.1f} m (WGS84 ellipsoidal height); "
      "metres, seconds; covariances a priori (σ0 = 1). Model and formulas: docs/range.md.",
      job.site_origin.latitude_rad / kDegree, job.site_origin.longitude_rad / kDegree,
      job.site_origin.height_m));
  report::Table stations{
      "",
      {"station", "kind", "east (m)", "north (m)", "up (m)", "samples", "orientation"},
      {Align::kLeft, Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight,
       Align::kLeft},
      {}};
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
    stations.rows.push_back(
        {s.id, s.camera ? "camera" : "theodolite", fmt::format("{:.3f}", s.position_in_site.x()),
         fmt::format("{:.3f}", s.position_in_site.y()),
         fmt::format("{:.3f}", s.position_in_site.z()), std::to_string(s.samples), orientation});
  }
  doc.Add("Stations").Add(stations);
  int interpolated = 0, rays = 0;
  double variance = 0.0, sigma0 = 0.0;
  for (const TrackPoint& p : run.track.points) {
    interpolated += p.interpolated;
    rays += p.stations;
    variance += p.covariance_m2.trace() / 3.0;
    sigma0 += p.sigma0 * p.sigma0;
  }
  const double n = static_cast<double>(run.track.points.size());
  report::Section& track = doc.Add("Track");
  track.Paragraph(fmt::format(
      "{} epochs ({:.3f} … {:.3f} s), {} rays of which {} interpolated in time, {} epochs skipped "
      "(fewer than two stations). RMS a-priori σ per coordinate {:.4f} m; RMS a-posteriori σ0 "
      "{:.2f}.",
      run.track.points.size(), run.track.points.front().time_s, run.track.points.back().time_s,
      rays, interpolated, run.track.skipped_epochs_s.size(), std::sqrt(variance / n),
      std::sqrt(sigma0 / n)));
  track.Paragraph(fmt::format(
      "Relative precision (range / σ per coordinate): **{}** (median over the epochs; worst {}, "
      "best {}).",
      OneIn(run.precision.median), OneIn(run.precision.worst), OneIn(run.precision.best)));
  if (run.smoothed) {
    track.Paragraph(fmt::format(
        "Smoothed ({}, process noise {:g} {}): relative precision **{}** (median; the stations' "
        "constant errors included).",
        run.smoothed->model == MotionModel::kConstantVelocity ? "constant velocity"
                                                              : "constant acceleration",
        run.smoothed->process_noise,
        run.smoothed->model == MotionModel::kConstantVelocity ? "m²/s³" : "m²/s⁵",
        OneIn(run.smoothed_precision->median)));
  }
  track.Add(report::Figure{"plan.svg", "plan view", "", ""});
  if (run.truth) {
    report::Table truth{
        "",
        {"track", "epochs", "RMS error (m)", "RMS predicted σ (m)", "ratio", "mean eᵀC⁻¹e / 3"},
        {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight, Align::kRight},
        {TruthRow("per epoch", *run.truth)}};
    if (run.smoothed_truth) truth.rows.push_back(TruthRow("smoothed", *run.smoothed_truth));
    doc.Add("Against the truth", 3).Add(truth);
  }
  for (const Evaluation& e : run.evaluations) {
    report::Section& section = doc.Add("Evaluation of " + e.instrument_id);
    section.Paragraph(fmt::format(
        "{} epochs compared ({} outside the reference left out); errors = instrument − "
        "reference, σ combined; bias standard error √(s²/n + σ_sys²); significant when |t| > "
        "{:.2f}.",
        e.epochs.size(), e.outside_reference, e.critical_value));
    report::Table t{"",
                    {"component", "bias", "standard error", "t", "significant", "RMS", "scatter",
                     "scatter / σ"},
                    {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kLeft,
                     Align::kRight, Align::kRight, Align::kRight},
                    {}};
    for (const ComponentBias& c : e.components) {
      const char* u = DisplayUnit(c);
      t.rows.push_back({c.name, fmt::format("{:.4g} {}", Display(c, c.bias), u),
                        fmt::format("{:.3g} {}", Display(c, c.standard_error), u),
                        fmt::format("{:.2f}", c.t), c.significant ? "yes" : "no",
                        fmt::format("{:.4g} {}", Display(c, c.rms), u),
                        fmt::format("{:.4g} {}", Display(c, c.scatter), u),
                        fmt::format("{:.3f}", c.noise_ratio)});
    }
    section.Add(t);
    section.Add(report::Figure{"errors-" + e.instrument_id + ".svg", "errors of " + e.instrument_id,
                               "", ""});
  }
  doc.Add("", 0).Paragraph(
      "Files: track.csv (per epoch), evaluation-<instrument>.csv, plan.svg, "
      "errors-<instrument>.svg.");
  return doc.Markdown();
}

}  // namespace

std::vector<fs::path> WriteRangeReport(const RangeJob& job, const RangeRun& run,
                                       const fs::path& directory) {
  if (run.track.points.empty()) {
    throw InvalidArgumentError("run.track", "at least one epoch", "an empty track");
  }
  const RangeSession session(job.site_origin);
  std::vector<report::OutputFile> files{{"track.csv", TrackCsv(session, run)},
                                        {"plan.svg", PlanSvg(job, run)}};
  for (const Evaluation& e : run.evaluations) {
    files.push_back({"evaluation-" + e.instrument_id + ".csv", EvaluationCsv(e)});
    files.push_back({"errors-" + e.instrument_id + ".svg", ErrorPlotSvg(e)});
  }
  files.push_back({"report.md", ReportMarkdown(job, run)});
  return report::WriteFiles(directory, files);
}

}  // namespace rtcal::range
