#include "panel_json.h"

#include "rtcal/io/json_arrays.h"

namespace rtcal::io::detail {
namespace {

using nlohmann::json;

json Figures(const surface::PanelFigures& f) {
  return {{"points", f.points},
          {"rms_normal_m", f.rms_normal_m},
          {"sigma_rms_normal_m", f.sigma_rms_normal_m},
          {"rms_half_path_m", f.rms_half_path_m},
          {"sigma_rms_half_path_m", f.sigma_rms_half_path_m}};
}

json Fit(const surface::PanelFit& fit) {
  json out = {{"panel", fit.panel_id},
              {"centre_m", {fit.centre_m.x(), fit.centre_m.y()}},
              {"points", fit.points},
              {"determined", fit.determined}};
  if (!fit.determined) {
    out["reason"] = fit.undetermined_reason;
    return out;
  }
  json parameters = json::object();
  for (int j = 0; j < fit.parameters.size(); ++j) {
    parameters[surface::PanelParameterName(j)] = {{"value", fit.parameters(j)},
                                                  {"standard_error", fit.standard_errors[j]}};
  }
  json adjusters = json::array();
  for (const surface::AdjusterSetting& s : fit.adjusters) {
    adjusters.push_back({{"id", s.id},
                         {"position_m", {s.position_m.x(), s.position_m.y()}},
                         {"correction_m", s.correction_m},
                         {"sigma_m", s.sigma_m},
                         {"turns", s.turns},
                         {"sigma_turns", s.sigma_turns}});
  }
  out.update({{"redundancy", fit.redundancy},
              {"parameters", parameters},
              {"covariance", JsonMatrix<json>(fit.covariance)},
              {"sigma0", fit.sigma0},
              {"sigma0_source", surface::Sigma0SourceName(fit.sigma0_source)},
              {"rms_residual_m", fit.rms_residual_m},
              {"adjusters", adjusters}});
  return out;
}

}  // namespace

json PanelAnalysisJson(const surface::PanelAnalysis& a) {
  json panels = json::array();
  for (const surface::PanelFit& fit : a.panels) panels.push_back(Fit(fit));
  json ruze = json::array();
  for (const surface::PanelRuze& r : a.ruze) {
    ruze.push_back({{"frequency_hz", r.frequency_hz},
                    {"valid_before", r.valid_before},
                    {"valid_after", r.valid_after},
                    {"gain_factor_before", r.gain_factor_before},
                    {"gain_factor_after", r.gain_factor_after},
                    {"loss_db_before", r.loss_db_before},
                    {"loss_db_after", r.loss_db_after}});
  }
  return {{"reference", surface::PanelReferenceName(a.reference_kind)},
          {"layout", a.layout_source},
          {"layout_axes",
           {{"vertex_m", JsonVector<json>(a.layout_axes.vertex_m)},
            {"data_from_dish", JsonMatrix<json>(a.layout_axes.data_from_dish)}}},
          {"sign_convention",
           "corrections positive towards the focus, along the reference normal "
           "at the panel centre"},
          {"thread_pitch_m", a.thread_pitch_m},
          {"bending", a.bending},
          {"weighted_by_covariances", a.weighted_by_covariances},
          {"pooled_sigma0", a.pooled_sigma0},
          {"pooled_redundancy", a.pooled_redundancy},
          {"points_outside", a.points_outside},
          {"before", Figures(a.before)},
          {"residual", Figures(a.residual)},
          {"predicted", Figures(a.predicted)},
          {"ruze", ruze},
          {"panels", panels},
          {"warnings", a.warnings}};
}

}  // namespace rtcal::io::detail
