#include "rtcal/study/study_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "core/one_in.h"
#include "core/xml_escape.h"

namespace rtcal::study {
namespace {

constexpr double kArcSecond = kPi / (180.0 * 3600.0);

std::string Millimetres(double metres, double standard_error_m = -1.0, int digits = 2) {
  if (standard_error_m < 0.0) return fmt::format("{:.{}f}", metres * 1e3, digits);
  return fmt::format("{:.{}f} ± {:.{}f}", metres * 1e3, digits, standard_error_m * 1e3, digits);
}

std::string Ratio(double ratio, double standard_error) {
  return fmt::format("{:.3f} ± {:.3f}", ratio, standard_error);
}

std::string TrialsLine(int trials, const std::string& command) {
  return fmt::format(
      "Regenerate with `{}` ({} seeded trials per configuration, seeds 1 … {}). Lengths in mm; "
      "every Monte Carlo figure carries its standard error (±). \"Per coordinate\" is the RMS over "
      "the targets of √((e_x² + e_y² + e_z²) / 3); predicted figures come from the adjustment's "
      "a-priori covariances, empirical ones from the adjusted points against the truth.\n\n",
      command, trials, trials);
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

// One panel: log-log axes, predicted precision as a line, empirical as dots with error bars.
std::string PanelSvg(const Series& series, const std::string& x_label, double left, double top,
                     double width, double height, double y_low, double y_high) {
  if (series.x.empty()) return {};
  const auto [x_min_it, x_max_it] = std::minmax_element(series.x.begin(), series.x.end());
  const double x_low = std::log10(*x_min_it) - 0.08;
  const double x_high = std::log10(*x_max_it) + 0.08;
  auto sx = [&](double x) { return left + (std::log10(x) - x_low) / (x_high - x_low) * width; };
  auto sy = [&](double y) {
    return top + height - (std::log10(y) - y_low) / (y_high - y_low) * height;
  };
  std::string svg = fmt::format(
      "<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='none' stroke='#444'/>\n",
      left, top, width, height);
  // Gridlines at 1, 2 and 5 per decade, labelled as the ratios they are.
  for (int decade = static_cast<int>(std::floor(y_low)); decade <= std::ceil(y_high); ++decade) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double n = mantissa * std::pow(10.0, decade);
      if (std::log10(n) < y_low || std::log10(n) > y_high) continue;
      svg += fmt::format(
          "<line x1='{:.1f}' y1='{:.1f}' x2='{:.1f}' y2='{:.1f}' stroke='#e4e4e4'/>"
          "<text x='{:.1f}' y='{:.1f}' font-size='10' text-anchor='end'>{}</text>\n",
          left, sy(n), left + width, sy(n), left - 4, sy(n) + 3.5, OneIn(n));
    }
  }
  // The claims the study measures itself against.
  for (const auto& [n, claim] : {std::pair<double, const char*>{1e5, "commercial systems"},
                                 std::pair<double, const char*>{2e5, "1959 range system"}}) {
    if (std::log10(n) < y_low || std::log10(n) > y_high) continue;
    svg += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.1f}' x2='{2:.1f}' y2='{1:.1f}' stroke='#888' "
        "stroke-dasharray='5,3'/><text x='{3:.1f}' y='{4:.1f}' font-size='10' fill='#555' "
        "text-anchor='end'>{5}</text>\n",
        left, sy(n), left + width, left + width - 3, sy(n) - 3, claim);
  }
  for (double x : series.x) {
    svg +=
        fmt::format("<text x='{:.1f}' y='{:.1f}' font-size='11' text-anchor='middle'>{:g}</text>\n",
                    sx(x), top + height + 14, x);
  }
  svg += fmt::format("<text x='{:.1f}' y='{:.1f}' font-size='12' text-anchor='middle'>{}</text>\n",
                     left + width / 2, top + height + 32, XmlEscaped(x_label));
  std::string line;
  for (std::size_t k = 0; k < series.x.size(); ++k) {
    line +=
        fmt::format("{}{:.1f},{:.1f}", k == 0 ? "" : " ", sx(series.x[k]), sy(series.predicted[k]));
  }
  svg +=
      fmt::format("<polyline points='{}' fill='none' stroke='#1f77b4' stroke-width='2'/>\n", line);
  for (std::size_t k = 0; k < series.x.size(); ++k) {
    const double x = sx(series.x[k]);
    svg += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.1f}' x2='{0:.1f}' y2='{2:.1f}' stroke='#d62728'/>"
        "<circle cx='{0:.1f}' cy='{3:.1f}' r='3.5' fill='#d62728'/>\n",
        x, sy(series.empirical_low[k]), sy(series.empirical_high[k]), sy(series.empirical[k]));
  }
  return svg;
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
  const double y_low = std::floor(std::log10(std::clamp(low, 1.0, 0.9e5)) * 4.0) / 4.0;
  const double y_high = std::ceil(std::log10(std::max(high, 10.0)) * 4.0) / 4.0;
  std::string svg =
      "<svg xmlns='http://www.w3.org/2000/svg' width='980' height='350' "
      "font-family='sans-serif'>\n<rect width='980' height='350' fill='white'/>\n"
      "<text x='490' y='20' font-size='14' text-anchor='middle'>Relative precision 1 : (D / RMS "
      "point error) of the simulated 12 m network</text>\n"
      "<text x='490' y='38' font-size='11' text-anchor='middle'>line: predicted by the "
      "adjustment; dots: Monte Carlo, ±1 standard error; the main configuration's other two "
      "numbers held</text>\n";
  svg += PanelSvg(images, "images", 95, 55, 220, 230, y_low, y_high);
  svg += PanelSvg(targets, "targets", 420, 55, 220, 230, y_low, y_high);
  svg += PanelSvg(noise, "image noise (px)", 745, 55, 220, 230, y_low, y_high);
  svg += "</svg>\n";
  return svg;
}

std::string ModernRow(const ModernResult& r) {
  const PointPrecision& p = r.precision;
  return fmt::format("| {} | {} | {:g} | {:.2f} | {:.2f} ± {:.2f} | {} | {} | {} |\n",
                     r.configuration.images, p.points, r.configuration.noise_px,
                     p.predicted.rms_m * 1e6, p.empirical.rms_m * 1e6,
                     p.empirical.rms_standard_error_m * 1e6, OneIn(r.relative_precision),
                     OneIn(r.predicted_relative_precision), Ratio(p.ratio, p.ratio_standard_error));
}

std::string ModernTable(const std::string& title, const std::vector<ModernResult>& results) {
  std::string text = fmt::format(
      "### {}\n\n| images | targets | noise (px) | predicted RMS (µm) | empirical RMS (µm) | "
      "relative precision | predicted | empirical / predicted "
      "|\n|---|---|---|---|---|---|---|---|\n",
      title);
  for (const ModernResult& r : results) text += ModernRow(r);
  return text + "\n";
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
  std::string md =
      "# The 1959 paper's accuracy claims, by simulation\n\n"
      "Ockert (1959) gives the standard error of a surface point on the 40-ft reflector as ±10 mm "
      "(reading error ±1.2 mm on the dish, the rest from relative and absolute orientation), "
      "expects foreground control to cut it by more than 50 %, and a wide-angle, larger-format "
      "camera with foreground control to reach ±3 mm. Each set-up below is simulated and "
      "adjusted rigorously (`calib/ohio40/scenario.yaml`: P-30 plates in the stereo normal case, "
      "image noise 7.9 µm = the operator's ±0.02 mm at model scale, rim levelling ±1 mm, the "
      "chaining-pin scale ±2 mm, data snooping off).\n\n";
  md += TrialsLine(study.options.trials,
                   fmt::format("rtcal_ba study paper-1959 --trials {}", study.options.trials));
  md +=
      "| set-up | camera | distance / base (m) | foreground control | paper | reading error "
      "alone per coordinate / z | predicted σ per coordinate | empirical RMS per coordinate | "
      "predicted σ_z | empirical RMS z | empirical / predicted | mean σ0 |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PaperVariant& v : study.variants) {
    const PointPrecision& p = v.precision;
    md += fmt::format(
        "| {} | {} | {:.2f} / {:.2f} | {} | {} | {} / {} | {} | {} | {} | {} | {} | "
        "{:.3f} |\n",
        v.name, v.camera, v.geometry.distance_m, v.geometry.base_m,
        v.foreground_points == 0 ? std::string("none")
                                 : fmt::format("{} points ±{:.1f} mm", v.foreground_points,
                                               study.options.foreground_sigma_m * 1e3),
        v.paper_claim, Millimetres(v.reading_error_alone.rms_m),
        Millimetres(v.reading_error_alone.rms_z_m), Millimetres(p.predicted.rms_m),
        Millimetres(p.empirical.rms_m, p.empirical.rms_standard_error_m),
        Millimetres(p.predicted.rms_z_m),
        Millimetres(p.empirical.rms_z_m, p.empirical.rms_z_standard_error_m),
        Ratio(p.ratio, p.ratio_standard_error), p.mean_sigma0);
  }
  md += fmt::format(
      "\nReduction of the point error by foreground control: {:.1f} % ± {:.1f} % empirical, "
      "{:.1f} % predicted (the paper: \"more than 50 %\").\n",
      study.foreground_reduction * 100, study.foreground_reduction_standard_error * 100,
      study.foreground_reduction_predicted * 100);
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
  return {{"paper-1959.md", md}, {"paper-1959.csv", csv}};
}

std::vector<StudyFile> AxesStudyFiles(const AxesStudy& study) {
  std::string md =
      "# Axes from shape: does the best-fit surface fix the reflector's axes?\n\n"
      "Ockert (1959) found that the least-squares second-degree surface did not fix the axes of "
      "the 40-ft dish from its shape alone (too little of the paraboloid exists; other quadrics, "
      "even a sphere, nearly fit) and that the levelled model was the better reference. Here the "
      "1959 set-up is simulated trial after trial and the axes found three ways: the general "
      "quadric (its axis the eigenvector of the smallest eigenvalue, its vertex where the normal "
      "is parallel to that axis), the paraboloid-constrained fit (free axis and focal length) and "
      "the levelled rim (the construction axes: the rim targets' best-fit plane and circle). "
      "Tilts are of the axis from the design axis (world z), in arc seconds; the vertex is in mm "
      "in the world frame (design vertex at the origin).\n\n";
  md += TrialsLine(study.options.trials,
                   fmt::format("rtcal_ba study axes-from-shape --trials {}", study.options.trials));
  std::string csv =
      "surface,method,trials,tilt_bias_rad,tilt_spread_rad,vertex_x_m,vertex_y_m,vertex_z_m,"
      "vertex_lateral_spread_m,vertex_axial_spread_m,reported_tilt_sigma_rad,"
      "reported_vertex_lateral_sigma_m\n";
  for (const AxesStudyCase& c : study.cases) {
    md += fmt::format(
        "## {}\n\n| method | trials | mean tilt (″) | tilt spread (″) | the fit's own tilt σ (″) "
        "| mean vertex x, y, z (mm) | vertex spread across (mm) | the fit's own σ across (mm) | "
        "vertex spread along (mm) |\n|---|---|---|---|---|---|---|---|---|\n",
        c.surface);
    for (const AxisSpread& m : c.methods) {
      const bool reported = m.reported_tilt_sigma_rad > 0.0;
      md += fmt::format(
          "| {} | {} | {:.0f} | {:.0f} | {} | {:.1f}, {:.1f}, {:.1f} | {:.1f} | {} | {:.1f} |\n",
          m.method, m.trials, m.tilt_bias_rad / kArcSecond, m.tilt_spread_rad / kArcSecond,
          reported ? fmt::format("{:.0f}", m.reported_tilt_sigma_rad / kArcSecond) : "—",
          m.vertex_bias_m.x() * 1e3, m.vertex_bias_m.y() * 1e3, m.vertex_bias_m.z() * 1e3,
          m.vertex_lateral_spread_m * 1e3,
          reported ? fmt::format("{:.1f}", m.reported_vertex_lateral_sigma_m * 1e3) : "—",
          m.vertex_axial_spread_m * 1e3);
      csv += fmt::format(
          "\"{}\",{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
          c.surface, m.method, m.trials, m.tilt_bias_rad, m.tilt_spread_rad, m.vertex_bias_m.x(),
          m.vertex_bias_m.y(), m.vertex_bias_m.z(), m.vertex_lateral_spread_m,
          m.vertex_axial_spread_m, m.reported_tilt_sigma_rad, m.reported_vertex_lateral_sigma_m);
    }
    md += "\n";
  }
  return {{"axes-from-shape.md", md}, {"axes-from-shape.csv", csv}};
}

std::vector<StudyFile> ModernStudyFiles(const ModernStudy& study) {
  const ModernResult& main = study.main;
  std::string md = fmt::format(
      "# A modern network: how far does the rigorous adjustment go?\n\n"
      "A 12 m reflector with retro-reflective targets in rings, a calibrated full-frame camera "
      "(calib/cameras/fullframe-24mm.yaml, 8256 × 5504 px of 4.35 µm, self-calibrated: c, x0, y0, "
      "K1–K3, P1, P2), convergent images on a ring, every other one rolled 90°, image noise in "
      "pixels (1/50 px is the commercial systems' target-centring figure), the scenario "
      "`calib/studies/modern-12m.yaml`. Free network: inner constraints over all targets; the "
      "adjusted points are compared with the truth after the similarity transformation over the "
      "same points, so the figures are of shape, without a scale bar's error. Relative precision "
      "is 1 : (D / RMS), D = {:.2f} m (the largest distance between targets), RMS per "
      "coordinate. No systematic errors are simulated (target eccentricity, unmodelled "
      "distortion, refraction): these are the limits the geometry and the centring noise set.\n\n",
      main.precision.object_size_m);
  md += fmt::format(
      "Regenerate with `rtcal_ba study modern-network --modern-trials {} --scaling-trials {}`; "
      "seeds 1 … N; RMS in µm; ± is one Monte Carlo standard error.\n\n",
      study.options.trials, study.options.scaling_trials);
  md += ModernTable(fmt::format("Main configuration ({} trials)", main.precision.trials), {main});
  md += fmt::format(
      "Against the claims: the commercial systems about 1 : 100,000, the 1959 range "
      "triangulation system 1 : 200,000; this network reaches {} (predicted {}).\n\n",
      OneIn(main.relative_precision), OneIn(main.predicted_relative_precision));
  if (!study.by_images.empty() || !study.by_targets.empty() || !study.by_noise.empty()) {
    md += fmt::format(
        "## Scaling ({} trials per configuration)\n\n![relative precision against "
        "images, targets and noise](modern-network-scaling.svg)\n\n",
        study.options.scaling_trials);
    md += ModernTable("Images varied", study.by_images);
    md += ModernTable("Targets varied", study.by_targets);
    md += ModernTable("Noise varied", study.by_noise);
  }
  std::string csv =
      "series,images,targets_requested,noise_px,relative_precision,predicted_relative_precision," +
      PrecisionCsvColumns() + "\n";
  csv += ModernCsvRows("main", {main});
  csv += ModernCsvRows("images", study.by_images);
  csv += ModernCsvRows("targets", study.by_targets);
  csv += ModernCsvRows("noise", study.by_noise);
  std::vector<StudyFile> files = {{"modern-network.md", md}, {"modern-network.csv", csv}};
  if (!study.by_images.empty() || !study.by_targets.empty() || !study.by_noise.empty()) {
    files.push_back({"modern-network-scaling.svg", ScalingPlotSvg(study)});
  }
  return files;
}

StudyFile HonestPrecisionFile(const PaperStudy& paper, const AxesStudy& axes,
                              const ModernStudy& modern) {
  std::string md =
      "# Honest precision: empirical error against predicted standard error\n\n"
      "For every configuration of the accuracy studies, the RMS of the errors against the truth "
      "divided by the standard error the adjustment (or fit) predicted, with its Monte Carlo "
      "standard error. 1 within that uncertainty: the stated precision is the real one.\n\n"
      "| study | configuration | trials | per coordinate | z (along the axis) |\n"
      "|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const std::string& configuration,
                 const PointPrecision& p) {
    md += fmt::format("| {} | {} | {} | {} | {} |\n", name, configuration, p.trials,
                      Ratio(p.ratio, p.ratio_standard_error),
                      Ratio(p.ratio_z, p.ratio_z_standard_error));
  };
  for (const PaperVariant& v : paper.variants) row("paper-1959", v.name, v.precision);
  for (const AxesStudyCase& c : axes.cases) {
    for (const AxisSpread& m : c.methods) {
      if (!(m.reported_tilt_sigma_rad > 0.0) || m.trials < 2) continue;
      // The spread of a standard deviation from n samples of a 2-D quantity: 1 / √(2 (2n − 2)).
      const double standard_error = 1.0 / std::sqrt(4.0 * (m.trials - 1.0));
      md += fmt::format(
          "| axes-from-shape | {}, {}: tilt spread / the fit's tilt σ | {} | {} | vertex across: "
          "{} |\n",
          c.surface, m.method, m.trials,
          Ratio(m.tilt_spread_rad / m.reported_tilt_sigma_rad, standard_error),
          Ratio(m.vertex_lateral_spread_m / m.reported_vertex_lateral_sigma_m, standard_error));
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
  md +=
      "\nThe axes study's Table IV row is below 1 by construction: that surface's errors are the "
      "same in every trial, so they shift the fitted axis alike each time (a bias) instead of "
      "spreading it, while the fit's σ, from its residuals, counts them as random. The modern "
      "network's noise series share their seeds, so their ratios coincide: the adjustment is "
      "linear in the image noise to this precision (docs/accuracy-studies.md).\n";
  return {"honest-precision.md", md};
}

void WriteStudyFiles(const std::vector<StudyFile>& files, const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError(fmt::format("cannot create the output directory: {}", error.message()),
                     {directory.string(), 0, 0, ""});
  }
  for (const StudyFile& file : files) WriteFileAtomically(directory / file.name, file.content);
}

}  // namespace rtcal::study
