#include "rtcal/io/surface_results.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/significance.h"
#include "rtcal/core/version.h"
#include "rtcal/io/json_arrays.h"

#include "panel_json.h"

namespace rtcal::io {
namespace {

using nlohmann::json;

json JsonVector(const Eigen::Vector3d& v) { return io::JsonVector<json>(v); }
json JsonMatrix(const Eigen::MatrixXd& m) { return io::JsonMatrix<json>(m); }

json Figures(const surface::SurfaceFigures& f) {
  return {{"points", f.points},
          {"rms_axial_m", f.rms_axial_m},
          {"rms_normal_m", f.rms_normal_m},
          {"rms_half_path_m", f.rms_half_path_m},
          {"rms_half_path_weighted_m", f.rms_half_path_weighted_m},
          {"diameter_m", f.diameter_m},
          {"diameter_over_rms", f.diameter_over_rms}};
}

json Axes(const surface::AxesDeviations& a) {
  return {{"vertex_m", JsonVector(a.design.vertex_m)},
          {"axis", JsonVector(a.design.Axis())},
          {"design_focal_length_m", a.design.focal_length_m},
          {"vertex_height_offset_m", a.vertex_height_offset_m},
          {"figures", Figures(a.figures)}};
}

template <int N>
json EstimateJson(const surface::Estimate<N>& e) {
  return {{"value", io::JsonVector<json>(e.value)},
          {"covariance", JsonMatrix(e.covariance)},
          {"standard_errors", io::JsonVector<json>(e.Sigmas())}};
}

json Feed(const surface::FeedPosition& f) {
  json names = json::array();
  for (int k = 0; k < 8; ++k) names.push_back(surface::FeedFigureName(k));
  return {{"frame",
           "design axes: x, y lateral, z along the design axis towards the focus, origin at the "
           "design vertex; tilts in rad (towards +x, towards +y)"},
          {"vertex_shift_m", EstimateJson(f.vertex_shift)},
          {"axis_tilt_rad", EstimateJson(f.axis_tilt)},
          {"focus_shift_m", EstimateJson(f.focus_shift)},
          {"focal_length_change_m", EstimateJson(f.focal_length_change)},
          {"figure_order", names},
          {"covariance", JsonMatrix(f.covariance)},
          {"correlation", JsonMatrix(f.correlation)},
          {"site",
           {{"vertex_m", EstimateJson(f.vertex_site)},
            {"focus_m", EstimateJson(f.focus_site)},
            {"focus_shift_m", EstimateJson(f.focus_shift_site)},
            {"axis", JsonVector(f.axis_site)},
            {"design_focus_m", JsonVector(f.design_focus_site)}}}};
}

json Comparison(const surface::FocalLengthComparison& c) {
  return {{"difference_m", c.difference_m},
          {"sigma_m", c.sigma_m},
          {"test_value", c.test_value},
          {"critical_value", c.critical_value},
          {"consistent", c.consistent}};
}

json Paraboloid(const surface::ParaboloidFit& fit) {
  json parameters = json::object();
  json names = json::array();
  for (int k = 0; k < surface::kParaboloidParameters; ++k) {
    parameters[surface::ParaboloidParameterName(k)] = {{"estimated", fit.estimated[k]},
                                                       {"standard_error", fit.standard_errors[k]}};
    names.push_back(surface::ParaboloidParameterName(k));
  }
  return {{"focal_length_m", fit.paraboloid.focal_length_m},
          {"focal_length_se_m", fit.standard_errors[surface::kFocalLength]},
          {"vertex_m", JsonVector(fit.paraboloid.vertex_m)},
          {"axis", JsonVector(fit.paraboloid.Axis())},
          {"data_from_dish", JsonMatrix(fit.paraboloid.data_from_dish)},
          {"parameters", parameters},
          {"parameter_order", names},
          {"correlation", JsonMatrix(fit.correlation)},
          {"sigma0", fit.sigma0},
          {"sigma0_kind", fit.weighted_by_point_covariances
                              ? "variance factor of the points' covariances (dimensionless)"
                              : "RMS residual with unit weights (m)"},
          {"observations", fit.observations},
          {"redundancy", fit.redundancy},
          {"test_alpha", fit.test_alpha},
          {"critical_value", fit.critical_value},
          {"iterations", fit.iterations},
          {"warnings", fit.warnings}};
}

json Quadric(const surface::QuadricFit& fit) {
  json consistent = json::array();
  for (auto type : fit.classification.consistent_types) {
    consistent.push_back(surface::QuadricTypeName(type));
  }
  return {{"coefficients", io::JsonVector<json>(fit.quadric.coefficients)},
          {"type", surface::QuadricTypeName(fit.classification.type)},
          {"consistent_types", consistent},
          {"shape_decides_type", !fit.classification.Ambiguous()},
          {"eigenvalues", JsonVector(fit.classification.eigenvalues)},
          {"eigenvalue_standard_errors", JsonVector(fit.classification.eigenvalue_standard_errors)},
          {"axes", JsonMatrix(fit.classification.axes)},
          {"sigma0_m", fit.sigma0_m},
          {"redundancy", fit.redundancy},
          {"blunders", fit.blunders},
          {"centre_m",
           fit.classification.centre ? JsonVector(*fit.classification.centre) : json(nullptr)}};
}

json Paper(const PaperModeResult& paper) {
  const auto& n = paper.fit.normal_equations;
  json rows = json::array();
  for (int r = 0; r < 10; ++r) {
    json normal = json::array(), reduced = json::array(), divided = json::array();
    for (int c = r; c < 10; ++c) {
      const double scale = surface::PaperNormalEquations::PrintedScale(r, c);
      normal.push_back(n.augmented(r, c) * scale);
      reduced.push_back(n.reduced(r, c) * scale);
      divided.push_back(n.divided(r, c));
    }
    rows.push_back({{"unknown", std::string(1, "ABCDEFGHIJ"[r])},
                    {"normal", normal},
                    {"reduced", reduced},
                    {"divided", divided}});
  }
  json out = {{"note",
               "the 1959 computation on the points file's own numbers (its unit and "
               "frame, before scaling or change of handedness)"},
              {"unit", LengthUnitSymbol(paper.unit)},
              {"table_iii", rows},
              {"table_iii_scaling", "entries among A-F x 1e-6, between A-F and G-J x 1e-3"},
              {"coefficients", io::JsonVector<json>(paper.fit.quadric.coefficients)}};
  if (paper.standard_position) {
    const auto& s = *paper.standard_position;
    out["standard_position"] = {
        {"translation", JsonVector(s.translation)},
        {"constant_k", s.constant_k},
        {"characteristic_polynomial", JsonVector(s.characteristic_polynomial)},
        {"eigenvalues", JsonVector(s.eigenvalues)},
        {"p", JsonMatrix(s.p)},
        {"determinant", s.determinant},
        {"reflection_corrected", s.reflection_corrected}};
  } else {
    out["standard_position"] = nullptr;
    out["failure"] = paper.failure;
  }
  return out;
}

json AnalysisJson(const MeasuredPoints& points, const surface::SurfaceAnalysis& analysis) {
  const surface::ParaboloidFit& fit = analysis.best_fit;
  if (fit.points.size() != points.size() ||
      analysis.best_fit_axes.deviations.size() != points.size() ||
      analysis.focal_lengths.per_point_m.size() != points.size() ||
      analysis.refocused.sigma_m.size() != points.size() ||
      (analysis.construction_axes &&
       analysis.construction_axes->deviations.size() != points.size())) {
    throw InvalidArgumentError(
        "surface analysis", "one result per analysed point",
        fmt::format("{} points, {} fitted", points.size(), fit.points.size()));
  }
  json doc;
  doc["paraboloid"] = Paraboloid(fit);
  doc["quadric"] = analysis.quadric ? Quadric(*analysis.quadric) : json(nullptr);
  doc["blunders"] = fit.blunders;
  const auto& focal = analysis.focal_lengths;
  json zones = json::array();
  for (const auto& z : focal.zones) {
    zones.push_back({{"inner_radius_m", z.inner_radius_m},
                     {"outer_radius_m", z.outer_radius_m},
                     {"points", z.points},
                     {"mean_m", z.mean_m},
                     {"standard_error_m", z.standard_error_m}});
  }
  doc["focal_length"] = {{"best_fit_m", fit.paraboloid.focal_length_m},
                         {"best_fit_se_m", fit.standard_errors[surface::kFocalLength]},
                         {"per_point_mean_m", focal.mean_m},
                         {"per_point_se_m", focal.standard_error_m},
                         {"per_point_count", focal.points},
                         {"zones", zones}};
  doc["axes"] = {{"best_fit", Axes(analysis.best_fit_axes)}};
  doc["axes"]["construction"] =
      analysis.construction_axes ? Axes(*analysis.construction_axes) : json(nullptr);
  doc["focal_length"]["vs_design"] = Comparison(analysis.focal_length_vs_design);
  doc["focal_length"]["vs_published"] = analysis.focal_length_vs_published
                                            ? Comparison(*analysis.focal_length_vs_published)
                                            : json(nullptr);
  doc["refocused"] = {
      {"what", "deviations from the best-fit paraboloid, positive towards the focus"},
      {"figures", Figures(analysis.refocused.figures)},
      {"taper_efficiency", analysis.refocused.taper_efficiency}};
  doc["feed"] = analysis.feed ? Feed(*analysis.feed) : json(nullptr);
  json ruze = json::array();
  for (const auto& r : analysis.ruze) {
    ruze.push_back({{"frequency_hz", r.frequency_hz},
                    {"wavelength_m", r.wavelength_m},
                    {"rms_half_path_m", r.rms_half_path_m},
                    {"valid", r.valid},
                    {"gain_factor", r.valid ? json(r.gain_factor) : json(nullptr)},
                    {"aperture_efficiency", r.valid ? json(r.aperture_efficiency) : json(nullptr)},
                    {"loss_db", r.loss_db}});
  }
  doc["ruze"] = ruze;
  doc["panels"] = analysis.panels ? detail::PanelAnalysisJson(*analysis.panels) : json(nullptr);
  json rows = json::array();
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = fit.points[i];
    json row = {{"id", points[i].id},
                {"position_m", JsonVector(points[i].position_m)},
                {"best_fit",
                 {{"axial_m", p.deviation.axial_m},
                  {"normal_m", p.deviation.normal_m},
                  {"half_path_m", p.deviation.half_path_m},
                  {"radius_m", p.deviation.radius_m}}},
                {"design_on_best_fit_axes_axial_m", analysis.best_fit_axes.deviations[i].axial_m},
                {"sigma_m", analysis.refocused.sigma_m[i]},
                {"test_value", p.test_value},
                {"redundancy", p.redundancy},
                {"blunder", p.blunder}};
    row["design_on_construction_axes_axial_m"] =
        analysis.construction_axes ? json(analysis.construction_axes->deviations[i].axial_m)
                                   : json(nullptr);
    const auto& f = focal.per_point_m[i];
    row["focal_length_m"] = f ? json(*f) : json(nullptr);
    rows.push_back(row);
  }
  doc["points"] = rows;
  return doc;
}

}  // namespace

std::string SurfaceAnalysisJson(const MeasuredPoints& points,
                                const surface::SurfaceAnalysis& analysis) {
  return AnalysisJson(points, analysis).dump();
}

PaperModeResult RunPaperMode(const PointsTable& table) {
  std::vector<Eigen::Vector3d> raw;
  for (const auto& record : table.records) raw.push_back(record.xyz);
  PaperModeResult out;
  out.unit = table.unit;
  out.fit = surface::FitQuadricPaper(raw);
  try {
    out.standard_position = surface::StandardPositionPaper(out.fit.quadric);
  } catch (const Error& e) {
    out.failure = e.what();
  }
  return out;
}

std::string SurfaceResultsJson(const SurfaceJob& job, const MeasuredPoints& points,
                               const surface::SurfaceAnalysis& analysis,
                               const std::optional<PaperModeResult>& paper) {
  json doc;
  doc["schema"] = "rtcal.surface/1";
  doc["rtcal_version"] = VersionString();
  doc["units"] = {{"length", "m"},
                  {"angle", "rad"},
                  {"frequency", "Hz"},
                  {"frame",
                   "right-handed; the points file's frame scaled to full size, y "
                   "negated if the file was left-handed"}};
  doc["job"] = {{"name", job.name},
                {"file", job.path.string()},
                {"points_file", job.points_file.string()},
                {"scale_denominator", job.points_options.scale_denominator},
                {"file_handedness", HandednessName(job.points_options.handedness)},
                {"design_focal_length_m", job.analysis.design_focal_length_m},
                {"snooping_alpha", job.analysis.best_fit.snooping_alpha},
                {"snooping_level", SnoopingLevelName(job.analysis.best_fit.snooping_level)}};
  doc.update(AnalysisJson(points, analysis));
  doc["paper_mode"] = paper ? Paper(*paper) : json(nullptr);
  // Ids and names come from user files: invalid UTF-8 is replaced rather than thrown on.
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace rtcal::io
