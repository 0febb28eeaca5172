#include "rtcal/io/surface_fields.h"

#include <filesystem>

#include <fmt/format.h>

#include "rtcal/core/significance.h"
#include "rtcal/io/panel_layout.h"

namespace rtcal::io {

std::vector<std::string> WithSurfaceAnalysisKeys(std::vector<std::string> keys) {
  keys.insert(keys.end(), {"design", "construction_axes", "best_fit", "general_quadric",
                           "snooping_alpha", "snooping_level", "taper", "focal_zones",
                           "ruze_frequencies", "error_map", "reference", "panels"});
  return keys;
}

SnoopingLevel ReadSnoopingLevel(const Field& level) {
  return level.Choice<SnoopingLevel>(
      {{"test", SnoopingLevel::kPerTest}, {"family", SnoopingLevel::kFamily}});
}

namespace {

double ReadDesignFocalLength(const Field& section) {
  const Field design = section["design"];
  design.OnlyKeys({"focal_length", "k"});
  if (design.Has("focal_length") == design.Has("k")) {
    design.Fail("must give exactly one of focal_length or k (x² + y² = k z)");
  }
  const double focal_length_m =
      design.Has("focal_length") ? design["focal_length"].Length() : design["k"].Length() / 4;
  if (!(focal_length_m > 0)) design.Fail("must give a focal length > 0");
  return focal_length_m;
}

void ReadConstructionAxes(const Field& a, SurfaceAnalysisFields& out) {
  a.OnlyKeys({"kind", "vertex", "rim_points", "estimate_vertex_height"});
  auto& axes = out.analysis.construction_axes;
  using Kind = surface::ConstructionAxes::Kind;
  axes.kind =
      a["kind"].Choice<Kind>({{"given", Kind::kGiven}, {"rim", Kind::kRim}, {"none", Kind::kNone}});
  if (axes.kind == Kind::kGiven) {
    out.given_vertex = a["vertex"].Vector3();
  } else if (axes.kind == Kind::kRim) {
    const Field rim = a["rim_points"];
    if (!rim.IsSequence() || rim.size() < 3) rim.Fail("must be a list of at least 3 point ids");
    axes.rim_ids = rim.Strings();
  }
  axes.estimate_vertex_height = a.BoolOr("estimate_vertex_height", axes.estimate_vertex_height);
}

// Returns whether the fit is weighted by the taper (read later).
bool ReadBestFit(const Field& b, SurfaceAnalysisFields& out) {
  b.OnlyKeys({"focal_length", "fix_tilts", "fix_lateral_shift", "residual", "use_point_covariances",
              "weight_by_taper"});
  auto& fit = out.analysis.best_fit;
  if (b.Has("focal_length") && b["focal_length"].Choice({"free", "design"}) == "design") {
    fit.fixed_focal_length_m = out.analysis.design_focal_length_m;
  }
  fit.fix_tilts = b.BoolOr("fix_tilts", fit.fix_tilts);
  fit.fix_lateral_shift = b.BoolOr("fix_lateral_shift", fit.fix_lateral_shift);
  if (b.Has("residual")) {
    fit.minimise = b["residual"].Choice<surface::ParaboloidResidual>(
        {{"normal", surface::ParaboloidResidual::kNormal},
         {"axial", surface::ParaboloidResidual::kAxial}});
  }
  fit.use_point_covariances = b.BoolOr("use_point_covariances", fit.use_point_covariances);
  return b.BoolOr("weight_by_taper", false);
}

void ReadErrorMap(const Field& e, SurfaceAnalysisFields& out) {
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

std::vector<double> ReadRuzeFrequencies(const Field& r) {
  r.OnlyKeys({"values", "unit"});
  const double hz_per_unit = r["unit"].Choice<double>({{"Hz", 1.0}, {"MHz", 1e6}, {"GHz", 1e9}});
  const Field values = r["values"];
  if (!values.IsSequence()) values.Fail("must be a list of frequencies");
  std::vector<double> frequencies_hz;
  for (std::size_t i = 0; i < values.size(); ++i) {
    frequencies_hz.push_back(values[i].Positive() * hz_per_unit);
  }
  return frequencies_hz;
}

// `panels: {layout: FILE, thread_pitch: LENGTH, bending: BOOL, reference: best_fit|design}`, the
// file relative to the one being read.
surface::PanelOptions ReadPanels(const Field& p) {
  p.OnlyKeys({"layout", "thread_pitch", "bending", "reference"});
  surface::PanelOptions panels;
  const Field layout = p["layout"];
  const std::filesystem::path file =
      std::filesystem::path(p.file()).parent_path() / layout.String();
  if (!std::filesystem::is_regular_file(file)) {
    layout.Fail(fmt::format("names '{}', which is no file (looked for {})", layout.String(),
                            file.string()));
  }
  panels.layout = ReadPanelLayout(file);
  panels.layout_source = file.string();
  panels.thread_pitch_m = p["thread_pitch"].PositiveLength();
  panels.bending = p.BoolOr("bending", panels.bending);
  if (p.Has("reference")) {
    panels.reference = p["reference"].Choice<surface::PanelReference>(
        {{"best_fit", surface::PanelReference::kBestFit},
         {"design", surface::PanelReference::kDesign}});
  }
  return panels;
}

}  // namespace

SurfaceAnalysisFields ReadSurfaceAnalysisFields(const Field& section,
                                                std::optional<double> design_focal_length_m) {
  SurfaceAnalysisFields out;
  out.analysis.design_focal_length_m =
      design_focal_length_m ? *design_focal_length_m : ReadDesignFocalLength(section);
  if (section.Has("construction_axes")) ReadConstructionAxes(section["construction_axes"], out);
  const bool weight_fit_by_taper = section.Has("best_fit") && ReadBestFit(section["best_fit"], out);
  auto& fit = out.analysis.best_fit;
  out.analysis.fit_general_quadric =
      section.BoolOr("general_quadric", out.analysis.fit_general_quadric);
  if (section.Has("snooping_alpha")) {
    const Field alpha = section["snooping_alpha"];
    fit.snooping_alpha = alpha.Number();
    if (!(fit.snooping_alpha == 0 || IsSignificanceLevel(fit.snooping_alpha))) {
      alpha.Fail("must be 0 (no snooping) or " + SignificanceLevelDomain());
    }
  }
  if (section.Has("snooping_level"))
    fit.snooping_level = ReadSnoopingLevel(section["snooping_level"]);
  if (section.Has("taper")) {
    const Field t = section["taper"];
    t.OnlyKeys({"edge_db", "exponent"});
    auto& taper = out.analysis.figures_taper;
    taper.edge_taper_db = t["edge_db"].Number();
    if (taper.edge_taper_db < 0) t["edge_db"].Fail("must be >= 0");
    taper.exponent = t.PositiveOr("exponent", taper.exponent);
  }
  if (weight_fit_by_taper) fit.taper = out.analysis.figures_taper;
  if (section.Has("focal_zones")) {
    const Field zones = section["focal_zones"];
    out.analysis.focal_lengths.zones = zones.Int();
    if (out.analysis.focal_lengths.zones < 1) zones.Fail("must be >= 1");
    if (out.analysis.focal_lengths.zones > surface::kMaxFocalZones) {
      zones.Fail(fmt::format("must be at most {}", surface::kMaxFocalZones));
    }
  }
  if (section.Has("ruze_frequencies")) {
    out.analysis.ruze_frequencies_hz = ReadRuzeFrequencies(section["ruze_frequencies"]);
  }
  if (section.Has("error_map")) ReadErrorMap(section["error_map"], out);
  if (section.Has("reference")) {
    out.analysis.published_focal_length = ReadReferenceFocalLength(section["reference"]);
  }
  if (section.Has("panels")) {
    out.analysis.panels = ReadPanels(section["panels"]);
    out.analysis.panels->use_point_covariances = fit.use_point_covariances;
  }
  if (out.error_map_on_construction_axes &&
      out.analysis.construction_axes.kind == surface::ConstructionAxes::Kind::kNone) {
    out.error_map_on_construction_axes = false;
  }
  return out;
}

surface::PublishedFocalLength ReadReferenceFocalLength(const Field& reference) {
  reference.OnlyKeys({"focal_length", "sigma", "source"});
  surface::PublishedFocalLength out;
  out.focal_length_m = reference["focal_length"].Length();
  if (!(out.focal_length_m > 0)) reference["focal_length"]["value"].Fail("must be > 0");
  if (reference.Has("sigma")) {
    out.sigma_m = reference["sigma"].Length();
    if (!(out.sigma_m >= 0)) reference["sigma"]["value"].Fail("must be >= 0");
  }
  out.source = reference.StringOr("source", "");
  return out;
}

}  // namespace rtcal::io
