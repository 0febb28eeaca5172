#include "rtcal/io/surface_job.h"

#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/core/error.h"

namespace rtcal::io {
namespace {

// A YAML node with the path of keys that led to it, so that every error names file, line and
// field.
class Field {
 public:
  Field(YAML::Node node, std::string name, const std::string& file)
      : node_(std::move(node)), name_(std::move(name)), file_(file) {}

  bool Has(const std::string& key) const { return node_.IsMap() && node_[key]; }
  Field operator[](const std::string& key) const {
    if (!node_.IsMap()) Fail("must be a mapping");
    const YAML::Node child = node_[key];
    if (!child) Fail(fmt::format("is missing the required field '{}'", key));
    return Field(child, name_.empty() ? key : name_ + "." + key, file_);
  }
  Field operator[](std::size_t index) const {
    return Field(node_[index], fmt::format("{}[{}]", name_, index), file_);
  }
  std::size_t size() const { return node_.size(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsMap() const { return node_.IsMap(); }

  template <typename T>
  T As(const char* expected) const {
    try {
      return node_.as<T>();
    } catch (const YAML::Exception&) {
      Fail(fmt::format("must be {}, got '{}'", expected, Text()));
    }
  }
  double Number() const {
    const double value = As<double>("a number");
    if (!std::isfinite(value)) Fail("must be finite");
    return value;
  }
  double Positive() const {
    const double value = Number();
    if (!(value > 0)) Fail(fmt::format("must be > 0, got {}", value));
    return value;
  }
  std::string String() const { return As<std::string>("a string"); }
  bool Bool() const { return As<bool>("true or false"); }
  std::string Choice(std::initializer_list<const char*> choices) const {
    const std::string value = String();
    std::string list;
    for (const char* c : choices) {
      if (value == c) return value;
      list += (list.empty() ? "" : ", ") + std::string(c);
    }
    Fail(fmt::format("must be one of {}, got '{}'", list, value));
  }
  // {value: V, unit: U} → metres.
  double Length() const {
    const double value = (*this)["value"].Number();
    const std::string unit = (*this)["unit"].String();
    try {
      return value * MetresPer(ParseLengthUnit(unit, name_ + ".unit"));
    } catch (const InvalidArgumentError& e) {
      (*this)["unit"].Fail(fmt::format("must be one of m, mm, um, ft, in, got '{}'", unit));
    }
  }
  // Rejects keys that the schema does not know: a typo must not be silently ignored.
  void OnlyKeys(std::initializer_list<const char*> known) const {
    if (!node_.IsMap()) Fail("must be a mapping");
    const std::set<std::string> allowed(known.begin(), known.end());
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar())
        Field(entry.first, name_, file_).Fail("has a key that is not a name");
      const std::string key = entry.first.Scalar();
      // yaml-cpp keeps one of two equal keys silently; a job that says a thing twice is wrong.
      if (!seen.insert(key).second) {
        Field(entry.first, name_.empty() ? key : name_ + "." + key, file_).Fail("is given twice");
      }
      if (!allowed.count(key)) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        Field(entry.first, name_.empty() ? key : name_ + "." + key, file_)
            .Fail(fmt::format("is not a known field here (known: {})", list));
      }
    }
  }
  [[noreturn]] void Fail(const std::string& problem) const {
    const YAML::Mark mark = node_.Mark();
    throw InputError(fmt::format("{} {}", name_.empty() ? "the document" : name_, problem),
                     InputLocation{file_, mark.line >= 0 ? mark.line + 1 : 0,
                                   mark.column >= 0 ? mark.column + 1 : 0, name_});
  }

 private:
  std::string Text() const {
    try {
      return node_.IsScalar() ? node_.Scalar()
                              : "(a " + std::string(node_.IsMap() ? "mapping" : "list") + ")";
    } catch (const YAML::Exception&) {
      return "?";
    }
  }
  YAML::Node node_;
  std::string name_;
  const std::string& file_;
};

}  // namespace

SurfaceJob ReadSurfaceJob(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node document;
  try {
    document = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError("cannot open the surface job file", {file, 0, 0, ""});
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("YAML syntax error: {}", e.msg),
                     {file, e.mark.line + 1, e.mark.column + 1, ""});
  }
  const Field root(document, "", file);
  root.OnlyKeys({"rtcal_surface", "name", "points", "design", "construction_axes", "best_fit",
                 "general_quadric", "paper_mode", "snooping_alpha", "taper", "focal_zones",
                 "ruze_frequencies", "error_map", "output"});
  const Field version = root["rtcal_surface"];
  if (version.As<int>("the schema version 1") != 1) {
    version.Fail(
        fmt::format("must be 1 (the schema this rtcal reads), got {}", version.As<int>("")));
  }
  const std::filesystem::path base = path.parent_path();
  SurfaceJob job;
  job.path = path;
  job.name = root.Has("name") ? root["name"].String() : path.stem().string();

  const Field points = root["points"];
  points.OnlyKeys({"file", "unit", "scale", "handedness"});
  job.points_file = base / points["file"].String();
  if (points.Has("unit")) {
    const Field unit = points["unit"];
    try {
      job.points_options.unit = ParseLengthUnit(unit.String(), "points.unit");
    } catch (const InvalidArgumentError&) {
      unit.Fail(fmt::format("must be one of m, mm, um, ft, in, got '{}'", unit.String()));
    }
  }
  if (points.Has("scale")) job.points_options.scale_denominator = points["scale"].Positive();
  if (points.Has("handedness")) {
    job.points_options.handedness = points["handedness"].Choice({"right", "left"}) == "left"
                                        ? Handedness::kLeft
                                        : Handedness::kRight;
  }

  const Field design = root["design"];
  design.OnlyKeys({"focal_length", "k"});
  if (design.Has("focal_length") == design.Has("k")) {
    design.Fail("must give exactly one of focal_length or k (x² + y² = k z)");
  }
  job.analysis.design_focal_length_m =
      design.Has("focal_length") ? design["focal_length"].Length() : design["k"].Length() / 4;
  if (!(job.analysis.design_focal_length_m > 0)) design.Fail("must give a focal length > 0");

  auto& axes = job.analysis.construction_axes;
  if (root.Has("construction_axes")) {
    const Field a = root["construction_axes"];
    a.OnlyKeys({"kind", "vertex", "rim_points", "estimate_vertex_height"});
    const std::string kind = a["kind"].Choice({"given", "rim", "none"});
    if (kind == "given") {
      axes.kind = surface::ConstructionAxes::Kind::kGiven;
      const Field vertex = a["vertex"];
      if (!vertex.IsSequence() || vertex.size() != 3) vertex.Fail("must be a list of 3 numbers");
      job.given_vertex_in_file =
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

  auto& fit = job.analysis.best_fit;
  bool weight_fit_by_taper = false;
  if (root.Has("best_fit")) {
    const Field b = root["best_fit"];
    b.OnlyKeys({"focal_length", "fix_tilts", "fix_lateral_shift", "residual",
                "use_point_covariances", "weight_by_taper"});
    if (b.Has("weight_by_taper")) weight_fit_by_taper = b["weight_by_taper"].Bool();
    if (b.Has("focal_length") && b["focal_length"].Choice({"free", "design"}) == "design") {
      fit.fixed_focal_length_m = job.analysis.design_focal_length_m;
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
  if (root.Has("general_quadric"))
    job.analysis.fit_general_quadric = root["general_quadric"].Bool();
  if (root.Has("paper_mode")) job.paper_mode = root["paper_mode"].Bool();
  if (root.Has("snooping_alpha")) {
    const Field alpha = root["snooping_alpha"];
    fit.snooping_alpha = alpha.Number();
    if (!(fit.snooping_alpha >= 0 && fit.snooping_alpha < 1)) alpha.Fail("must be in [0, 1)");
  }
  if (root.Has("taper")) {
    const Field t = root["taper"];
    t.OnlyKeys({"edge_db", "exponent"});
    auto& taper = job.analysis.figures_taper;
    taper.edge_taper_db = t["edge_db"].Number();
    if (taper.edge_taper_db < 0) t["edge_db"].Fail("must be >= 0");
    if (t.Has("exponent")) taper.exponent = t["exponent"].Positive();
  }
  if (weight_fit_by_taper) fit.taper = job.analysis.figures_taper;
  if (root.Has("focal_zones")) {
    const Field zones = root["focal_zones"];
    job.analysis.focal_lengths.zones = zones.As<int>("a whole number");
    if (job.analysis.focal_lengths.zones < 1) zones.Fail("must be >= 1");
  }
  if (root.Has("ruze_frequencies")) {
    const Field r = root["ruze_frequencies"];
    r.OnlyKeys({"values", "unit"});
    const double factor = r["unit"].Choice({"Hz", "MHz", "GHz"}) == "GHz" ? 1e9
                          : r["unit"].String() == "MHz"                   ? 1e6
                                                                          : 1.0;
    const Field values = r["values"];
    if (!values.IsSequence()) values.Fail("must be a list of frequencies");
    for (std::size_t i = 0; i < values.size(); ++i) {
      job.analysis.ruze_frequencies_hz.push_back(values[i].Positive() * factor);
    }
  }
  if (root.Has("error_map")) {
    const Field e = root["error_map"];
    e.OnlyKeys({"interval", "axes"});
    if (e.Has("interval")) {
      job.error_map_interval_m = e["interval"].Length();
      if (!(job.error_map_interval_m > 0)) e["interval"].Fail("must be > 0");
    }
    if (e.Has("axes")) {
      job.error_map_on_construction_axes =
          e["axes"].Choice({"construction", "best_fit"}) == "construction";
    }
  }
  if (job.error_map_on_construction_axes && axes.kind == surface::ConstructionAxes::Kind::kNone) {
    job.error_map_on_construction_axes = false;
  }
  job.output_directory = base / "results";
  if (root.Has("output")) {
    const Field o = root["output"];
    o.OnlyKeys({"directory", "unit"});
    if (o.Has("directory")) job.output_directory = base / o["directory"].String();
    if (o.Has("unit")) {
      const Field unit = o["unit"];
      try {
        job.output_unit = ParseLengthUnit(unit.String(), "output.unit");
      } catch (const InvalidArgumentError&) {
        unit.Fail(fmt::format("must be one of m, mm, um, ft, in, got '{}'", unit.String()));
      }
    }
  }
  return job;
}

}  // namespace rtcal::io
