#include "rtcal/report/elevation_report.h"

#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rtcal/core/units.h"
#include "rtcal/io/json_arrays.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {
namespace {

using nlohmann::json;
using surface::ElevationSeries;
using surface::SurveyResult;

constexpr double kMm = 1e3;
constexpr const char* kFrame =
    "reference axes: origin at the reference survey's best-fit vertex, z along its axis towards "
    "the focus, x the antenna-fixed data frame's x perpendicular to the axis, y = z × x; tilts "
    "rotate the reference axes, axis = Ry(tilt_y) Rx(tilt_x) z";

// How one parameter is shown: its scale from SI and unit.
struct Shown {
  int parameter;
  const char* label;
  double scale;
  const char* unit;
};
constexpr Shown kShown[] = {
    {surface::kVertexX, "vertex x", kMm, "mm"},
    {surface::kVertexY, "vertex y", kMm, "mm"},
    {surface::kVertexZ, "vertex z (axial)", kMm, "mm"},
    {surface::kTiltX, "tilt x", 1.0 / kArcSecond, "arcsec"},
    {surface::kTiltY, "tilt y", 1.0 / kArcSecond, "arcsec"},
    {surface::kFocalLength, "focal length", kMm, "mm"},
};

double Deg(double radians) { return radians / kDegree; }

// The family of parameter k (or the RMS model) sampled over 0 … 90°.
struct Curve {
  std::vector<double> x, y, low, high;
};

Curve Sample(const std::function<std::pair<double, double>(double)>& value_and_sigma) {
  Curve c;
  for (int d = 0; d <= 90; ++d) {
    const auto [v, s] = value_and_sigma(d * kDegree);
    c.x.push_back(d);
    c.y.push_back(v);
    c.low.push_back(v - s);
    c.high.push_back(v + s);
  }
  return c;
}

/// The legend's name of a parameter: "vertex z" without the "(axial)" the axis label gives.
std::string ShortLabel(const Shown& s) {
  const std::string label = s.label;
  return label.substr(0, label.find(" ("));
}

// The curve as a ±1σ band and a line over it.
void AddCurve(Plot& plot, const Curve& c, const std::string& colour, const std::string& label) {
  Series band;
  band.kind = Series::Kind::kBand;
  band.colour = colour;
  band.opacity = 0.15;
  band.x = c.x;
  band.y_low = c.low;
  band.y_high = c.high;
  plot.series.push_back(band);
  Series line;
  line.label = label;
  line.colour = colour;
  line.marker_radius = 0;
  line.x = c.x;
  line.y = c.y;
  plot.series.push_back(line);
}

// The surveys' values (shown units) with ±1σ error bars.
void AddSurveys(Plot& plot, const ElevationSeries& series, const std::string& colour,
                const std::string& label,
                const std::function<std::pair<double, double>(const SurveyResult&)>& value) {
  Series points;
  points.kind = Series::Kind::kPoints;
  points.label = label;
  points.colour = colour;
  for (const SurveyResult& r : series.surveys) {
    const auto [v, sigma] = value(r);
    points.x.push_back(Deg(r.elevation_rad));
    points.y.push_back(v);
    points.y_low.push_back(v - sigma);
    points.y_high.push_back(v + sigma);
  }
  plot.series.push_back(points);
}

Plot ElevationPlot(const ElevationSeries& series, const std::string& title,
                   const std::string& y_label) {
  Plot plot;
  plot.title = title;
  plot.x.label = "elevation (deg)";
  plot.x.low = 0;
  plot.x.high = 90;
  plot.y.label = y_label;
  plot.x_references.push_back({Deg(series.rigging_elevation_rad), "rigging", "#888888", "5 3"});
  return plot;
}

// One panel: the surveys' values with ±σ and the family curve with its band. `offset` (shown
// units) is subtracted from everything.
Plot ParameterPanel(const ElevationSeries& series, const std::vector<Shown>& shown,
                    const std::string& title, const std::string& y_label, double offset = 0) {
  Plot plot = ElevationPlot(series, title, y_label);
  for (std::size_t n = 0; n < shown.size(); ++n) {
    const Shown& s = shown[n];
    const std::string colour = SeriesColour(n);
    if (series.family.fitted[s.parameter]) {
      AddCurve(plot, Sample([&](double e) {
                 const surface::FamilyPrediction p = series.family.Predict(e);
                 return std::pair{s.scale * p.values[s.parameter] - offset,
                                  s.scale * p.StandardError(s.parameter)};
               }),
               colour,
               // The model's name is in the subtitle; the legend's room is narrow.
               fmt::format("{}: family", ShortLabel(s)));
    }
    AddSurveys(plot, series, colour, ShortLabel(s) + ": ±1σ", [&](const SurveyResult& r) {
      return std::pair{s.scale * r.parameters.values[s.parameter] - offset,
                       s.scale * r.parameters.StandardError(s.parameter)};
    });
  }
  return plot;
}

std::string Subtitle(const ElevationSeries& series) {
  return fmt::format("{} model, rigging elevation {:g}°, reference survey {}; ±1σ",
                     surface::ElevationModelName(series.family.model),
                     Deg(series.rigging_elevation_rad), series.reference_id);
}

double FocalAtRigging_mm(const ElevationSeries& series) {
  return kMm * series.family.coefficients(surface::kFocalLength, 0);
}

std::string FocalLengthSvg(const ElevationSeries& series) {
  return ChartSvg(
      {"Focal length against elevation",
       fmt::format("{} (f(ε_r) = {:.2f} mm)", Subtitle(series), FocalAtRigging_mm(series)),
       {ParameterPanel(series, {kShown[5]}, "", "f − f(ε_r) (mm)", FocalAtRigging_mm(series))}});
}

std::string VertexSvg(const ElevationSeries& series) {
  Chart chart{"Vertex against elevation", Subtitle(series), {}};
  chart.panels.push_back(ParameterPanel(series, {kShown[2]}, "axial", "vertex z (mm)"));
  chart.panels.push_back(
      ParameterPanel(series, {kShown[0], kShown[1]}, "lateral", "vertex x, y (mm)"));
  return ChartSvg(chart);
}

std::string TiltSvg(const ElevationSeries& series) {
  return ChartSvg({"Axis tilt against elevation",
                   Subtitle(series),
                   {ParameterPanel(series, {kShown[3], kShown[4]}, "", "tilt (arcsec)")}});
}

std::string RmsSvg(const ElevationSeries& series) {
  Plot plot = ElevationPlot(series, "", "refocused half-path RMS (mm)");
  const std::string colour = SeriesColour(0);
  if (series.rms.fitted) {
    AddCurve(plot, Sample([&](double e) {
               double sigma = 0;
               const double rms = series.rms.Predict(e, &sigma);
               return std::pair{kMm * rms, kMm * sigma};
             }),
             colour, "RMS² model");
  }
  AddSurveys(plot, series, colour, "surveys ±1σ", [](const SurveyResult& r) {
    return std::pair{kMm * r.refocused_rms.rms_m, kMm * r.refocused_rms.sigma_m};
  });
  return ChartSvg({"Refocused surface RMS against elevation",
                   series.rms.fitted ? "RMS² = q0 + q_ss Δs² + 2 q_sc Δs Δc + q_cc Δc²; ±1σ"
                                     : "fewer than 4 elevations: no model; ±1σ",
                   {plot}});
}

json JsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string ElevationJson(const io::ElevationSeriesFile& file, const ElevationSeries& series) {
  using io::JsonMatrix;
  using io::JsonVector;
  json names = json::array();
  for (int k = 0; k < surface::kParaboloidParameters; ++k) {
    names.push_back(surface::ParaboloidParameterName(k));
  }
  json doc;
  doc["rtcal_elevation"] = 1;
  doc["name"] = file.name;
  doc["units"] = "SI: metres, radians; elevations in radians";
  doc["frame"] = kFrame;
  doc["parameters"] = names;
  doc["rigging_elevation_rad"] = series.rigging_elevation_rad;
  doc["reference_survey"] = series.reference_id;
  doc["reference_axes"] = {
      {"vertex_m", JsonVector<json>(series.reference_axes.vertex_m)},
      {"data_from_dish", JsonMatrix<json>(series.reference_axes.data_from_dish)}};
  doc["distinct_elevations"] = series.distinct_elevations;
  json surveys = json::array();
  for (std::size_t i = 0; i < series.surveys.size(); ++i) {
    const SurveyResult& r = series.surveys[i];
    json s;
    s["id"] = r.id;
    s["elevation_rad"] = r.elevation_rad;
    if (i < file.surveys.size()) s["source"] = file.surveys[i].path.generic_string();
    s["values"] = JsonVector<json>(r.parameters.values);
    json sigma = json::array();
    for (int k = 0; k < 6; ++k) sigma.push_back(r.parameters.StandardError(k));
    s["standard_errors"] = sigma;
    s["covariance"] = JsonMatrix<json>(r.parameters.covariance);
    s["estimated"] = r.parameters.estimated;
    s["refocused_rms_half_path_m"] = r.refocused_rms.rms_m;
    s["refocused_rms_sigma_m"] = r.refocused_rms.sigma_m;
    s["refocused_rms_normal_m"] = r.rms_normal_m;
    s["points"] = r.refocused_rms.points;
    s["fit_sigma0"] = r.sigma0;
    s["blunders"] = r.blunders;
    s["family_chi_square"] = r.family_chi_square;
    surveys.push_back(s);
  }
  doc["surveys"] = surveys;
  const surface::ElevationFamily& f = series.family;
  json coefficients = json::object();
  for (int k = 0; k < 6; ++k) {
    json c;
    c["fitted"] = f.fitted[k];
    c["p_r"] = f.coefficients(k, 0);
    c["a_sin"] = f.coefficients(k, 1);
    c["b_cos"] = f.coefficients(k, 2);
    c["standard_errors"] = {f.StandardError(k, 0), f.StandardError(k, 1), f.StandardError(k, 2)};
    coefficients[surface::ParaboloidParameterName(k)] = c;
  }
  json predictions = json::array();
  for (int d = 0; d <= 90; d += 5) {
    const surface::FamilyPrediction p = f.Predict(d * kDegree);
    predictions.push_back({{"elevation_rad", d * kDegree},
                           {"values", JsonVector<json>(p.values)},
                           {"covariance", JsonMatrix<json>(p.covariance)}});
  }
  doc["family"] = {{"model", surface::ElevationModelName(f.model)},
                   {"form", "p(e) = p_r + a_sin (sin e - sin e_r) + b_cos (cos e - cos e_r)"},
                   {"coefficients", coefficients},
                   {"covariance_order", "3 * parameter + (p_r, a_sin, b_cos)"},
                   {"covariance", JsonMatrix<json>(f.covariance)},
                   {"chi_square", f.chi_square},
                   {"redundancy", f.redundancy},
                   {"sigma0", f.sigma0},
                   {"p_value", JsonNumber(f.p_value)},
                   {"predictions", predictions}};
  const surface::RmsModel& m = series.rms;
  doc["rms_model"] = {{"fitted", m.fitted},
                      {"form", "RMS^2 = q0 + q_ss ds^2 + 2 q_sc ds dc + q_cc dc^2"},
                      {"coefficients_m2", JsonVector<json>(m.coefficients)},
                      {"covariance", JsonMatrix<json>(m.covariance)},
                      {"chi_square", m.chi_square},
                      {"redundancy", m.redundancy},
                      {"sigma0", m.sigma0}};
  doc["warnings"] = series.warnings;
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string ElevationCsv(const io::ElevationSeriesFile& file, const ElevationSeries& series) {
  std::vector<std::string> columns{"survey", "elevation_deg"};
  for (const char* n : {"vertex_x_mm", "vertex_y_mm", "vertex_z_mm", "tilt_x_arcsec",
                        "tilt_y_arcsec", "focal_length_mm"}) {
    columns.push_back(n);
    columns.push_back(std::string("sigma_") + n);
  }
  columns.insert(columns.end(), {"rms_half_path_mm", "sigma_rms_half_path_mm", "rms_normal_mm",
                                 "family_chi_square"});
  io::TableWriter csv(
      columns, ',',
      {"rtcal elevation series: " + file.name, std::string("frame: ") + kFrame,
       "units: elevation deg; vertex, focal length, RMS mm; tilts arcsec. Signs: vertex z "
       "positive towards the focus; tilts right-handed about the reference x and y axes",
       fmt::format("reference survey {}, rigging elevation {:g} deg, {} model", series.reference_id,
                   Deg(series.rigging_elevation_rad),
                   surface::ElevationModelName(series.family.model))});
  auto fixed = [](double value, int decimals) { return fmt::format("{:.{}f}", value, decimals); };
  for (const SurveyResult& r : series.surveys) {
    std::vector<io::TableCell> row{r.id, fmt::format("{:.6g}", Deg(r.elevation_rad))};
    for (const Shown& s : kShown) {
      row.emplace_back(fixed(s.scale * r.parameters.values[s.parameter], 6));
      row.emplace_back(fixed(s.scale * r.parameters.StandardError(s.parameter), 6));
    }
    row.insert(row.end(),
               {fixed(kMm * r.refocused_rms.rms_m, 6), fixed(kMm * r.refocused_rms.sigma_m, 6),
                fixed(kMm * r.rms_normal_m, 6), fixed(r.family_chi_square, 4)});
    csv.Row(row);
  }
  return csv.text();
}

std::string WithSigma(double value, double sigma, int decimals) {
  return fmt::format("{:+.{}f} ± {:.{}f}", value, decimals, sigma, decimals);
}

Document ElevationDocument(const io::ElevationSeriesFile& file, const ElevationSeries& series,
                           const std::map<std::string, std::string>& svgs) {
  Document doc{"Elevation series: " + file.name, {}};
  Section& intro = doc.Add("The series");
  intro.Paragraph(fmt::format(
      "{} surveys at {} distinct elevations. Every survey's best-fit paraboloid is expressed in "
      "the **reference axes** of survey `{}`: {}. The family across elevations is the "
      "**{}** model p(ε) = p_r + a (sin ε − sin ε_r) + b (cos ε − cos ε_r), rigging elevation "
      "ε_r = {:g}°, fitted by weighted least squares with each survey's full 6 × 6 covariance.",
      series.surveys.size(), series.distinct_elevations, series.reference_id, kFrame,
      surface::ElevationModelName(series.family.model), Deg(series.rigging_elevation_rad)));
  for (const std::string& w : series.warnings) intro.Warning(w);

  Section& surveys = doc.Add("Surveys");
  Table t{"Best-fit paraboloid per survey (reference axes, ±1σ)",
          {"survey", "elevation (°)", "f (mm)", "vertex x (mm)", "vertex y (mm)", "vertex z (mm)",
           "tilt x (″)", "tilt y (″)", "refocused RMS (mm)", "χ² share"},
          {Align::kLeft}};
  for (const SurveyResult& r : series.surveys) {
    std::vector<std::string> row{r.id, fmt::format("{:g}", Deg(r.elevation_rad))};
    for (int k : {5, 0, 1, 2, 3, 4}) {
      const Shown& s = kShown[k];
      row.push_back(WithSigma(s.scale * r.parameters.values[s.parameter],
                              s.scale * r.parameters.StandardError(s.parameter),
                              s.parameter == surface::kFocalLength ? 3 : 2));
    }
    row.push_back(WithSigma(kMm * r.refocused_rms.rms_m, kMm * r.refocused_rms.sigma_m, 4));
    row.push_back(fmt::format("{:.2f}", r.family_chi_square));
    t.rows.push_back(row);
  }
  surveys.Add(t);

  Section& family = doc.Add("The family across elevations");
  const surface::ElevationFamily& f = series.family;
  family.Paragraph(fmt::format(
      "χ² = {:.2f} on {} degrees of freedom, σ0 = {}, p = {:.3g}. σ of the coefficients are "
      "propagated from the surveys' covariances (not scaled by σ0).",
      f.chi_square, f.redundancy, f.redundancy > 0 ? fmt::format("{:.3f}", f.sigma0) : "—",
      f.p_value));
  Table c{
      "Coefficients (±1σ): p_r at ε_r; a per unit of sin ε − sin ε_r; b per unit of cos ε − "
      "cos ε_r",
      {"parameter", "unit", "p_r", "a (along the axis)", "b (across the axis)"},
      {Align::kLeft, Align::kLeft}};
  for (const Shown& s : kShown) {
    if (!f.fitted[s.parameter]) {
      c.rows.push_back({s.label, s.unit, "not fitted (held in a survey)", "", ""});
      continue;
    }
    std::vector<std::string> row{s.label, s.unit};
    for (int j = 0; j < 3; ++j) {
      row.push_back(j < surface::CoefficientsOf(f.model)
                        ? WithSigma(s.scale * f.coefficients(s.parameter, j),
                                    s.scale * f.StandardError(s.parameter, j), 3)
                        : "—");
    }
    c.rows.push_back(row);
  }
  family.Add(c);
  Table p{"Predictions (±1σ)",
          {"elevation (°)", "f (mm)", "vertex y (mm)", "vertex z (mm)", "tilt x (″)"},
          {Align::kRight}};
  for (int d = 0; d <= 90; d += 15) {
    const surface::FamilyPrediction at = f.Predict(d * kDegree);
    std::vector<std::string> row{fmt::format("{}", d)};
    for (int k : {5, 1, 2, 3}) {
      const Shown& s = kShown[k];
      row.push_back(
          WithSigma(s.scale * at.values[s.parameter], s.scale * at.StandardError(s.parameter), 3));
    }
    p.rows.push_back(row);
  }
  family.Add(p);
  for (const char* name : {"focal-length.svg", "vertex.svg", "tilt.svg"}) {
    family.Add(Figure{name, name, "", svgs.at(name)});
  }

  Section& rms = doc.Add("Refocused surface RMS");
  rms.Paragraph(
      "The half-path RMS about each survey's own best-fit paraboloid (what no feed position takes "
      "out), with its sampling σ = √((m4 − m2²)/n) / (2 RMS) from the deviations' moments.");
  if (series.rms.fitted) {
    const auto& m = series.rms;
    rms.Paragraph(fmt::format(
        "RMS² = q0 + q_ss Δs² + 2 q_sc Δs Δc + q_cc Δc²: q0 = {:.4g} mm², q_ss = {:.4g} mm², "
        "q_sc = {:.4g} mm², q_cc = {:.4g} mm²; χ² = {:.2f} on {} degrees of freedom.",
        1e6 * m.coefficients[0], 1e6 * m.coefficients[1], 1e6 * m.coefficients[2],
        1e6 * m.coefficients[3], m.chi_square, m.redundancy));
  } else {
    rms.Note("Fewer than 4 distinct elevations: the RMS is tabulated, not modelled.");
  }
  rms.Add(Figure{"rms.svg", "rms.svg", "", svgs.at("rms.svg")});
  return doc;
}

}  // namespace

std::vector<OutputFile> ElevationReportFiles(const io::ElevationSeriesFile& file,
                                             const ElevationSeries& series) {
  std::map<std::string, std::string> svgs{{"focal-length.svg", FocalLengthSvg(series)},
                                          {"vertex.svg", VertexSvg(series)},
                                          {"tilt.svg", TiltSvg(series)},
                                          {"rms.svg", RmsSvg(series)}};
  const Document doc = ElevationDocument(file, series, svgs);
  std::vector<OutputFile> files{{"elevation.json", ElevationJson(file, series)},
                                {"elevation.csv", ElevationCsv(file, series)}};
  for (const auto& [name, svg] : svgs) files.push_back({name, svg});
  files.push_back({"report.md", doc.Markdown()});
  files.push_back({"report.html", doc.Html()});
  return files;
}

std::vector<std::filesystem::path> WriteElevationReport(const io::ElevationSeriesFile& file,
                                                        const ElevationSeries& series,
                                                        const std::filesystem::path& directory) {
  return WriteFiles(directory, ElevationReportFiles(file, series));
}

}  // namespace rtcal::report
