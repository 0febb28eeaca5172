#include "rtcal/study/study_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/report/document.h"
#include "rtcal/report/plot.h"

namespace rtcal::study {
namespace {

using report::OneIn;
using report::Table;

std::string Millimetres(double metres, double standard_error_m = -1.0, int digits = 2) {
  if (standard_error_m < 0.0) return fmt::format("{:.{}f}", metres * 1e3, digits);
  return fmt::format("{:.{}f} ± {:.{}f}", metres * 1e3, digits, standard_error_m * 1e3, digits);
}

std::string Ratio(double ratio, double standard_error) {
  return fmt::format("{:.3f} ± {:.3f}", ratio, standard_error);
}

// `study`: the name of the study on the command line.
std::string TrialsLine(int trials, const char* study) {
  return fmt::format(
      "Regenerate with `rtcal_ba study {0} --trials {1}` ({1} seeded trials per configuration, "
      "seeds 1 … {1}). Lengths in mm; every Monte Carlo figure carries its standard error (±). "
      "\"Per coordinate\" is the RMS over the targets of √((e_x² + e_y² + e_z²) / 3); predicted "
      "figures come from the adjustment's a-priori covariances, empirical ones from the adjusted "
      "points against the truth.",
      study, trials);
}

std::string PrecisionCsvColumns() {
  return "trials,points,predicted_rms_m,empirical_rms_m,empirical_rms_se_m,predicted_rms_z_m,"
         "empirical_rms_z_m,empirical_rms_z_se_m,ratio,ratio_se,ratio_z,ratio_z_se,mean_sigma0,"
         "chi_square_pass_share,object_size_m";
}

std::string PrecisionCsv(const PointPrecision& p) {
  return fmt::format(
      "{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6f},{:.6f},{:.6f},{:.6f},"
      "{:.6f},{:.4f},{:.6f}",
      p.trials, p.points, p.predicted.rms_m, p.empirical.rms_m, p.empirical.rms_standard_error_m,
      p.predicted.rms_z_m, p.empirical.rms_z_m, p.empirical.rms_z_standard_error_m, p.ratio,
      p.ratio_standard_error, p.ratio_z, p.ratio_z_standard_error, p.mean_sigma0,
      p.chi_square_passed, p.object_size_m);
}

// ---- The modern network's scaling plot --------------------------------------------------------

struct Series {
  std::vector<double> x;
  std::vector<double> empirical;                      // relative precision N of 1 : N
  std::vector<double> empirical_low, empirical_high;  // ± one Monte Carlo standard error
  std::vector<double> predicted;
};

// `x` picks the varied number of each configuration.
template <typename X>
Series SeriesOf(const std::vector<ModernResult>& results, X x) {
  Series series;
  for (const ModernResult& r : results) {
    series.x.push_back(static_cast<double>(x(r.configuration)));
    const PointPrecision& p = r.precision;
    series.empirical.push_back(r.relative_precision);
    series.empirical_low.push_back(p.object_size_m /
                                   (p.empirical.rms_m + p.empirical.rms_standard_error_m));
    // An error bar reaching down to zero error would reach up to infinite precision (and the
    // plot's range with it): with very few trials the bar stops at half the RMS.
    series.empirical_high.push_back(
        p.object_size_m /
        std::max(p.empirical.rms_m - p.empirical.rms_standard_error_m, 0.5 * p.empirical.rms_m));
    series.predicted.push_back(r.predicted_relative_precision);
  }
  return series;
}

// One panel: log-log axes, predicted precision as a line, empirical as dots with error bars,
// gridlines at 1, 2 and 5 per decade labelled as the ratios they are, the claims the study
// measures itself against as dashed lines.
report::Plot Panel(const Series& series, const std::string& x_label, double y_low, double y_high) {
  report::Plot plot;
  plot.x.label = x_label;
  plot.x.scale = report::AxisScale::kLog;
  const auto [x_min, x_max] = std::minmax_element(series.x.begin(), series.x.end());
  plot.x.low = *x_min * std::pow(10.0, -0.08);
  plot.x.high = *x_max * std::pow(10.0, 0.08);
  plot.x.ticks = series.x;
  plot.x.grid = false;
  plot.y.scale = report::AxisScale::kLog;
  plot.y.low = y_low;
  plot.y.high = y_high;
  plot.y.format = [](double n) { return OneIn(n); };
  for (const auto& [n, claim] : {std::pair<double, const char*>{1e5, "commercial systems"},
                                 std::pair<double, const char*>{2e5, "1959 range system"}}) {
    if (n >= y_low && n <= y_high) plot.y_references.push_back({n, claim, "#888888", "5 3"});
  }
  report::Series predicted;
  predicted.colour = report::SeriesColour(0);
  predicted.line_width = 2;
  predicted.marker_radius = 0;
  predicted.x = series.x;
  predicted.y = series.predicted;
  report::Series empirical;
  empirical.kind = report::Series::Kind::kPoints;
  empirical.colour = report::SeriesColour(1);
  empirical.marker_radius = 3.5;
  empirical.x = series.x;
  empirical.y = series.empirical;
  empirical.y_low = series.empirical_low;
  empirical.y_high = series.empirical_high;
  plot.series = {predicted, empirical};
  return plot;
}

std::string ScalingPlotSvg(const ModernStudy& study) {
  const Series images =
      SeriesOf(study.by_images, [](const ModernConfiguration& c) { return c.images; });
  const Series targets =
      SeriesOf(study.by_targets, [](const ModernConfiguration& c) { return c.targets; });
  const Series noise =
      SeriesOf(study.by_noise, [](const ModernConfiguration& c) { return c.noise_px; });
  double low = 1e300, high = 0;
  for (const Series* s : {&images, &targets, &noise}) {
    for (std::size_t k = 0; k < s->x.size(); ++k) {
      low = std::min({low, s->empirical_low[k], s->predicted[k]});
      high = std::max({high, s->empirical_high[k], s->predicted[k]});
    }
  }
  // The range reaches down to the commercial systems' 1 : 100,000, so that the claims show.
  const double y_low =
      std::pow(10.0, std::floor(std::log10(std::clamp(low, 1.0, 0.9e5)) * 4.0) / 4.0);
  const double y_high = std::pow(10.0, std::ceil(std::log10(std::max(high, 10.0)) * 4.0) / 4.0);
  report::Chart chart;
  chart.title = "Relative precision 1 : (D / RMS point error) of the simulated 12 m network";
  chart.subtitle =
      "line: predicted by the adjustment; dots: Monte Carlo, ±1 standard error; the main "
      "configuration's other two numbers held";
  chart.width = 980;
  chart.panel_height = 300;
  chart.xml_declaration = false;
  for (const auto& [series, label] : {std::pair<const Series*, const char*>{&images, "images"},
                                      {&targets, "targets"},
                                      {&noise, "image noise (px)"}}) {
    if (!series->x.empty()) chart.panels.push_back(Panel(*series, label, y_low, y_high));
  }
  chart.columns = std::max<int>(1, static_cast<int>(chart.panels.size()));
  return report::ChartSvg(chart);
}

std::vector<std::string> ModernRow(const ModernResult& r) {
  const PointPrecision& p = r.precision;
  return {std::to_string(r.configuration.images),
          std::to_string(p.points),
          fmt::format("{:g}", r.configuration.noise_px),
          fmt::format("{:.2f}", p.predicted.rms_m * 1e6),
          fmt::format("{:.2f} ± {:.2f}", p.empirical.rms_m * 1e6,
                      p.empirical.rms_standard_error_m * 1e6),
          OneIn(r.relative_precision),
          OneIn(r.predicted_relative_precision),
          Ratio(p.ratio, p.ratio_standard_error)};
}

void AddModernTable(report::Document& doc, const std::string& title,
                    const std::vector<ModernResult>& results) {
  Table t{"",
          {"images", "targets", "noise (px)", "predicted RMS (µm)", "empirical RMS (µm)",
           "relative precision", "predicted", "empirical / predicted"}};
  for (const ModernResult& r : results) t.rows.push_back(ModernRow(r));
  doc.Add(title, 3).Add(t);
}

std::string ModernCsvRows(const std::string& series, const std::vector<ModernResult>& results) {
  std::string csv;
  for (const ModernResult& r : results) {
    csv += fmt::format("{},{},{},{:g},{:.1f},{:.1f},{}\n", series, r.configuration.images,
                       r.configuration.targets, r.configuration.noise_px, r.relative_precision,
                       r.predicted_relative_precision, PrecisionCsv(r.precision));
  }
  return csv;
}

}  // namespace

std::vector<StudyFile> PaperStudyFiles(const PaperStudy& study) {
  report::Document doc{"The 1959 paper's accuracy claims, by simulation", {}};
  report::Section& section = doc.Add("", 0);
  section.Paragraph(
      "Ockert (1959) gives the standard error of a surface point on the 40-ft reflector as ±10 mm "
      "(reading error ±1.2 mm on the dish, the rest from relative and absolute orientation), "
      "expects foreground control to cut it by more than 50 %, and a wide-angle, larger-format "
      "camera with foreground control to reach ±3 mm. Each set-up below is simulated and "
      "adjusted rigorously (`calib/ohio40.yaml`: P-30 plates in the stereo normal case, "
      "image noise 7.9 µm = the operator's ±0.02 mm at model scale, rim levelling ±1 mm, the "
      "chaining-pin scale ±2 mm, data snooping off).");
  section.Paragraph(TrialsLine(study.options.trials, "paper-1959"));
  Table t{"",
          {"set-up", "camera", "distance / base (m)", "foreground control", "paper",
           "reading error alone per coordinate / z", "predicted σ per coordinate",
           "empirical RMS per coordinate", "predicted σ_z", "empirical RMS z",
           "empirical / predicted", "mean σ0"}};
  for (const PaperVariant& v : study.variants) {
    const PointPrecision& p = v.precision;
    t.rows.push_back(
        {v.name, v.camera, fmt::format("{:.2f} / {:.2f}", v.geometry.distance_m, v.geometry.base_m),
         v.foreground_points == 0 ? std::string("none")
                                  : fmt::format("{} points ±{:.1f} mm", v.foreground_points,
                                                study.options.foreground_sigma_m * 1e3),
         v.paper_claim,
         Millimetres(v.reading_error_alone.rms_m) + " / " +
             Millimetres(v.reading_error_alone.rms_z_m),
         Millimetres(p.predicted.rms_m),
         Millimetres(p.empirical.rms_m, p.empirical.rms_standard_error_m),
         Millimetres(p.predicted.rms_z_m),
         Millimetres(p.empirical.rms_z_m, p.empirical.rms_z_standard_error_m),
         Ratio(p.ratio, p.ratio_standard_error), fmt::format("{:.3f}", p.mean_sigma0)});
  }
  section.Add(t);
  section.Paragraph(fmt::format(
      "Reduction of the point error by foreground control: {:.1f} % ± {:.1f} % empirical, "
      "{:.1f} % predicted (the paper: \"more than 50 %\").",
      study.foreground_reduction * 100, study.foreground_reduction_standard_error * 100,
      study.foreground_reduction_predicted * 100));
  std::string csv =
      "variant,camera,distance_m,base_m,foreground_points,reading_error_alone_m,"
      "reading_error_alone_z_m," +
      PrecisionCsvColumns() + "\n";
  for (const PaperVariant& v : study.variants) {
    csv += fmt::format("\"{}\",{},{:.4f},{:.4f},{},{:.6e},{:.6e},{}\n", v.name, v.camera,
                       v.geometry.distance_m, v.geometry.base_m, v.foreground_points,
                       v.reading_error_alone.rms_m, v.reading_error_alone.rms_z_m,
                       PrecisionCsv(v.precision));
  }
  return {{"paper-1959.md", doc.Markdown()}, {"paper-1959.csv", csv}};
}

std::vector<StudyFile> AxesStudyFiles(const AxesStudy& study) {
  report::Document doc{"Axes from shape: does the best-fit surface fix the reflector's axes?", {}};
  report::Section& intro = doc.Add("", 0);
  intro.Paragraph(
      "Ockert (1959) found that the least-squares second-degree surface did not fix the axes of "
      "the 40-ft dish from its shape alone (too little of the paraboloid exists; other quadrics, "
      "even a sphere, nearly fit) and that the levelled model was the better reference. Here the "
      "1959 set-up is simulated trial after trial and the axes found three ways: the general "
      "quadric (its axis the eigenvector of the smallest eigenvalue, its vertex where the normal "
      "is parallel to that axis), the paraboloid-constrained fit (free axis and focal length) and "
      "the levelled rim (the construction axes: the rim targets' best-fit plane and circle). "
      "Tilts are of the axis from the design axis (world z), in arc seconds; the vertex is in mm "
      "in the world frame (design vertex at the origin).");
  intro.Paragraph(TrialsLine(study.options.trials, "axes-from-shape"));
  std::string csv =
      "surface,method,trials,tilt_bias_rad,tilt_spread_rad,vertex_x_m,vertex_y_m,vertex_z_m,"
      "vertex_lateral_spread_m,vertex_axial_spread_m,reported_tilt_sigma_rad,"
      "reported_vertex_lateral_sigma_m\n";
  for (const AxesStudyCase& c : study.cases) {
    Table t{"",
            {"method", "trials", "mean tilt (″)", "tilt spread (″)", "the fit's own tilt σ (″)",
             "mean vertex x, y, z (mm)", "vertex spread across (mm)", "the fit's own σ across (mm)",
             "vertex spread along (mm)"}};
    for (const AxisSpread& m : c.methods) {
      const bool reported = m.reported_tilt_sigma_rad > 0.0;
      t.rows.push_back(
          {m.method, std::to_string(m.trials), fmt::format("{:.0f}", m.tilt_bias_rad / kArcSecond),
           fmt::format("{:.0f}", m.tilt_spread_rad / kArcSecond),
           reported ? fmt::format("{:.0f}", m.reported_tilt_sigma_rad / kArcSecond) : "—",
           fmt::format("{:.1f}, {:.1f}, {:.1f}", m.vertex_bias_m.x() * 1e3,
                       m.vertex_bias_m.y() * 1e3, m.vertex_bias_m.z() * 1e3),
           fmt::format("{:.1f}", m.vertex_lateral_spread_m * 1e3),
           reported ? fmt::format("{:.1f}", m.reported_vertex_lateral_sigma_m * 1e3) : "—",
           fmt::format("{:.1f}", m.vertex_axial_spread_m * 1e3)});
      csv += fmt::format(
          "\"{}\",{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
          c.surface, m.method, m.trials, m.tilt_bias_rad, m.tilt_spread_rad, m.vertex_bias_m.x(),
          m.vertex_bias_m.y(), m.vertex_bias_m.z(), m.vertex_lateral_spread_m,
          m.vertex_axial_spread_m, m.reported_tilt_sigma_rad, m.reported_vertex_lateral_sigma_m);
    }
    doc.Add(c.surface).Add(t);
  }
  return {{"axes-from-shape.md", doc.Markdown()}, {"axes-from-shape.csv", csv}};
}

std::vector<StudyFile> ModernStudyFiles(const ModernStudy& study) {
  const ModernResult& main = study.main;
  report::Document doc{"A modern network: how far does the rigorous adjustment go?", {}};
  report::Section& intro = doc.Add("", 0);
  intro.Paragraph(fmt::format(
      "A 12 m reflector with retro-reflective targets in rings, a calibrated full-frame camera "
      "(calib/cameras/fullframe-24mm.yaml, 8256 × 5504 px of 4.35 µm, self-calibrated: c, x0, y0, "
      "K1–K3, P1, P2), convergent images on a ring, every other one rolled 90°, image noise in "
      "pixels (1/50 px is the commercial systems' target-centring figure), the scenario "
      "`calib/studies/modern-12m.yaml`. Free network: inner constraints over all targets; the "
      "adjusted points are compared with the truth after the similarity transformation over the "
      "same points, so the figures are of shape, without a scale bar's error. Relative precision "
      "is 1 : (D / RMS), D = {:.2f} m (the largest distance between targets), RMS per "
      "coordinate. No systematic errors are simulated (target eccentricity, unmodelled "
      "distortion, refraction): these are the limits the geometry and the centring noise set.",
      main.precision.object_size_m));
  intro.Paragraph(fmt::format(
      "Regenerate with `rtcal_ba study modern-network --modern-trials {} --scaling-trials {}`; "
      "seeds 1 … N; RMS in µm; ± is one Monte Carlo standard error.",
      study.options.trials, study.options.scaling_trials));
  AddModernTable(doc, fmt::format("Main configuration ({} trials)", main.precision.trials), {main});
  doc.sections.back().Paragraph(
      fmt::format("Against the claims: the commercial systems about 1 : 100,000, the 1959 range "
                  "triangulation system 1 : 200,000; this network reaches {} (predicted {}).",
                  OneIn(main.relative_precision), OneIn(main.predicted_relative_precision)));
  const bool scaling =
      !study.by_images.empty() || !study.by_targets.empty() || !study.by_noise.empty();
  if (scaling) {
    doc.Add(fmt::format("Scaling ({} trials per configuration)", study.options.scaling_trials))
        .Add(report::Figure{"modern-network-scaling.svg",
                            "relative precision against images, targets and noise", "", ""});
    AddModernTable(doc, "Images varied", study.by_images);
    AddModernTable(doc, "Targets varied", study.by_targets);
    AddModernTable(doc, "Noise varied", study.by_noise);
  }
  std::string csv =
      "series,images,targets_requested,noise_px,relative_precision,predicted_relative_precision," +
      PrecisionCsvColumns() + "\n";
  csv += ModernCsvRows("main", {main});
  csv += ModernCsvRows("images", study.by_images);
  csv += ModernCsvRows("targets", study.by_targets);
  csv += ModernCsvRows("noise", study.by_noise);
  std::vector<StudyFile> files = {{"modern-network.md", doc.Markdown()},
                                  {"modern-network.csv", csv}};
  if (scaling) files.push_back({"modern-network-scaling.svg", ScalingPlotSvg(study)});
  return files;
}

StudyFile HonestPrecisionFile(const PaperStudy& paper, const AxesStudy& axes,
                              const ModernStudy& modern) {
  report::Document doc{"Honest precision: empirical error against predicted standard error", {}};
  report::Section& section = doc.Add("", 0);
  section.Paragraph(
      "For every configuration of the accuracy studies, the RMS of the errors against the truth "
      "divided by the standard error the adjustment (or fit) predicted, with its Monte Carlo "
      "standard error. 1 within that uncertainty: the stated precision is the real one.");
  Table t{"", {"study", "configuration", "trials", "per coordinate", "z (along the axis)"}};
  auto row = [&](const std::string& name, const std::string& configuration,
                 const PointPrecision& p) {
    t.rows.push_back({name, configuration, std::to_string(p.trials),
                      Ratio(p.ratio, p.ratio_standard_error),
                      Ratio(p.ratio_z, p.ratio_z_standard_error)});
  };
  for (const PaperVariant& v : paper.variants) row("paper-1959", v.name, v.precision);
  for (const AxesStudyCase& c : axes.cases) {
    for (const AxisSpread& m : c.methods) {
      if (!(m.reported_tilt_sigma_rad > 0.0) || m.trials < 2) continue;
      // The spread of a standard deviation from n samples of a 2-D quantity: 1 / √(2 (2n − 2)).
      const double standard_error = 1.0 / std::sqrt(4.0 * (m.trials - 1.0));
      t.rows.push_back(
          {"axes-from-shape",
           fmt::format("{}, {}: tilt spread / the fit's tilt σ", c.surface, m.method),
           std::to_string(m.trials),
           Ratio(m.tilt_spread_rad / m.reported_tilt_sigma_rad, standard_error),
           "vertex across: " + Ratio(m.vertex_lateral_spread_m / m.reported_vertex_lateral_sigma_m,
                                     standard_error)});
    }
  }
  auto modern_row = [&](const ModernResult& r) {
    row("modern-network",
        fmt::format("{} images, {} targets, {:g} px", r.configuration.images, r.precision.points,
                    r.configuration.noise_px),
        r.precision);
  };
  modern_row(modern.main);
  for (const auto* series : {&modern.by_images, &modern.by_targets, &modern.by_noise}) {
    for (const ModernResult& r : *series) modern_row(r);
  }
  section.Add(t);
  section.Paragraph(
      "The axes study's Table IV row is below 1 by construction: that surface's errors are the "
      "same in every trial, so they shift the fitted axis alike each time (a bias) instead of "
      "spreading it, while the fit's σ, from its residuals, counts them as random. The modern "
      "network's noise series share their seeds, so their ratios coincide: the adjustment is "
      "linear in the image noise to this precision (docs/accuracy-studies.md).");
  return {"honest-precision.md", doc.Markdown()};
}

void WriteStudyFiles(const std::vector<StudyFile>& files, const std::filesystem::path& directory) {
  report::WriteFiles(directory, files);
}

}  // namespace rtcal::study
