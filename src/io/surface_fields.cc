#include "io/surface_fields.h"

namespace rtcal::io {

SurfaceAnalysisFields ReadSurfaceAnalysisFields(const Field& section) {
  SurfaceAnalysisFields out;
  const Field design = section["design"];
  design.OnlyKeys({"focal_length", "k"});
  if (design.Has("focal_length") == design.Has("k")) {
    design.Fail("must give exactly one of focal_length or k (x² + y² = k z)");
  }
  out.analysis.design_focal_length_m =
      design.Has("focal_length") ? design["focal_length"].Length() : design["k"].Length() / 4;
  if (!(out.analysis.design_focal_length_m > 0)) design.Fail("must give a focal length > 0");

  auto& axes = out.analysis.construction_axes;
  if (section.Has("construction_axes")) {
    const Field a = section["construction_axes"];
    a.OnlyKeys({"kind", "vertex", "rim_points", "estimate_vertex_height"});
    const std::string kind = a["kind"].Choice({"given", "rim", "none"});
    if (kind == "given") {
      axes.kind = surface::ConstructionAxes::Kind::kGiven;
      const Field vertex = a["vertex"];
      if (!vertex.IsSequence() || vertex.size() != 3) vertex.Fail("must be a list of 3 numbers");
      out.given_vertex =
          Eigen::Vector3d(vertex[0].Number(), vertex[1].Number(), vertex[2].Number());
    } else if (kind == "rim") {
      axes.kind = surface::ConstructionAxes::Kind::kRim;
      const Field rim = a["rim_points"];
      if (!rim.IsSequence() || rim.size() < 3) rim.Fail("must be a list of at least 3 point ids");
      for (std::size_t i = 0; i < rim.size(); ++i) axes.rim_ids.push_back(rim[i].String());
    }
    if (a.Has("estimate_vertex_height"))
      axes.estimate_vertex_height = a["estimate_vertex_height"].Bool();
  }

  auto& fit = out.analysis.best_fit;
  bool weight_fit_by_taper = false;
  if (section.Has("best_fit")) {
    const Field b = section["best_fit"];
    b.OnlyKeys({"focal_length", "fix_tilts", "fix_lateral_shift", "residual",
                "use_point_covariances", "weight_by_taper"});
    if (b.Has("weight_by_taper")) weight_fit_by_taper = b["weight_by_taper"].Bool();
    if (b.Has("focal_length") && b["focal_length"].Choice({"free", "design"}) == "design") {
      fit.fixed_focal_length_m = out.analysis.design_focal_length_m;
    }
    if (b.Has("fix_tilts")) fit.fix_tilts = b["fix_tilts"].Bool();
    if (b.Has("fix_lateral_shift")) fit.fix_lateral_shift = b["fix_lateral_shift"].Bool();
    if (b.Has("residual")) {
      fit.minimise = b["residual"].Choice({"normal", "axial"}) == "axial"
                         ? surface::ParaboloidResidual::kAxial
                         : surface::ParaboloidResidual::kNormal;
    }
    if (b.Has("use_point_covariances"))
      fit.use_point_covariances = b["use_point_covariances"].Bool();
  }
  if (section.Has("general_quadric"))
    out.analysis.fit_general_quadric = section["general_quadric"].Bool();
  if (section.Has("snooping_alpha")) {
    const Field alpha = section["snooping_alpha"];
    fit.snooping_alpha = alpha.Number();
    if (!(fit.snooping_alpha >= 0 && fit.snooping_alpha < 1)) alpha.Fail("must be in [0, 1)");
  }
  if (section.Has("taper")) {
    const Field t = section["taper"];
    t.OnlyKeys({"edge_db", "exponent"});
    auto& taper = out.analysis.figures_taper;
    taper.edge_taper_db = t["edge_db"].Number();
    if (taper.edge_taper_db < 0) t["edge_db"].Fail("must be >= 0");
    if (t.Has("exponent")) taper.exponent = t["exponent"].Positive();
  }
  if (weight_fit_by_taper) fit.taper = out.analysis.figures_taper;
  if (section.Has("focal_zones")) {
    const Field zones = section["focal_zones"];
    out.analysis.focal_lengths.zones = zones.As<int>("a whole number");
    if (out.analysis.focal_lengths.zones < 1) zones.Fail("must be >= 1");
  }
  if (section.Has("ruze_frequencies")) {
    const Field r = section["ruze_frequencies"];
    r.OnlyKeys({"values", "unit"});
    const double factor = r["unit"].Choice({"Hz", "MHz", "GHz"}) == "GHz" ? 1e9
                          : r["unit"].String() == "MHz"                   ? 1e6
                                                                          : 1.0;
    const Field values = r["values"];
    if (!values.IsSequence()) values.Fail("must be a list of frequencies");
    for (std::size_t i = 0; i < values.size(); ++i) {
      out.analysis.ruze_frequencies_hz.push_back(values[i].Positive() * factor);
    }
  }
  if (section.Has("error_map")) {
    const Field e = section["error_map"];
    e.OnlyKeys({"interval", "axes"});
    if (e.Has("interval")) {
      out.error_map_interval_m = e["interval"].Length();
      if (!(out.error_map_interval_m > 0)) e["interval"].Fail("must be > 0");
    }
    if (e.Has("axes")) {
      out.error_map_on_construction_axes =
          e["axes"].Choice({"construction", "best_fit"}) == "construction";
    }
  }
  if (out.error_map_on_construction_axes && axes.kind == surface::ConstructionAxes::Kind::kNone) {
    out.error_map_on_construction_axes = false;
  }
  return out;
}

ReferenceFocalLength ReadReferenceFocalLength(const Field& reference) {
  reference.OnlyKeys({"focal_length", "source"});
  ReferenceFocalLength out;
  out.focal_length_m = reference["focal_length"].Length();
  if (!(out.focal_length_m > 0)) reference["focal_length"]["value"].Fail("must be > 0");
  if (reference.Has("source")) out.source = reference["source"].String();
  return out;
}

}  // namespace rtcal::io
