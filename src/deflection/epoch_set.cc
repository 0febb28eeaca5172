#include "rtcal/deflection/epoch_set.h"

#include <set>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/io/yaml_writer.h"

#include "deflection/analysis_field.h"

namespace rtcal::deflection {
namespace {

using io::Field;
using Style = io::YamlWriter::Style;

std::filesystem::path Resolve(const std::filesystem::path& base, const std::string& relative) {
  return (base / relative).lexically_normal();
}

ModelGeometry ReadModel(const Field& model) {
  model.OnlyKeys({"unit", "outline", "span_axis", "root", "series_points"});
  ModelGeometry geometry;
  geometry.unit = model["unit"].Unit();
  const double scale = MetresPer(geometry.unit);
  if (model.Has("outline")) {
    const Field outline = model["outline"];
    if (!outline.IsSequence()) outline.Fail("must be a list of [x, y] pairs");
    for (std::size_t k = 0; k < outline.size(); ++k) {
      geometry.outline_m.push_back(scale * outline[k].Vector2());
    }
    if (geometry.outline_m.size() < 3) outline.Fail("must have at least 3 vertices");
  }
  if (model.Has("span_axis")) {
    geometry.span_axis = model["span_axis"].Choice({"x", "y"}) == "x" ? 0 : 1;
  }
  if (model.Has("root")) geometry.root_m = scale * model["root"].Number();
  if (model.Has("series_points")) geometry.series_points = model["series_points"].Strings();
  return geometry;
}

// An epoch's exposure must be in the log with exactly the project's images.
void CheckExposure(const Epoch& epoch, const EpochSet& set, const Field& field) {
  std::set<std::string> logged;
  for (const capture::ExposureRecord& record : set.exposures) {
    if (record.counter == *epoch.exposure) logged.insert(record.image_id);
  }
  if (logged.empty()) {
    field.Fail(fmt::format("is exposure {}, which the exposure log {} does not hold",
                           *epoch.exposure, set.exposure_log_path.string()));
  }
  std::set<std::string> images;
  for (const io::ProjectImage& image : epoch.project.images) images.insert(image.id);
  if (logged != images) {
    field.Fail(fmt::format("is exposure {}, whose logged images ({}) are not the project's",
                           *epoch.exposure, fmt::join(logged, ", ")));
  }
}

}  // namespace

const Epoch& EpochSet::Find(const std::string& id) const {
  for (const Epoch& epoch : epochs) {
    if (epoch.id == id) return epoch;
  }
  throw InvalidArgumentError("epoch id", "an epoch of the set", "'" + id + "'");
}

EpochSet ReadEpochSet(const std::filesystem::path& path) {
  const Field root = Field::LoadFile(path, "epoch file");
  root.OnlyKeys(
      {"rtcal_epochs", "name", "reference", "exposure_log", "model", "analysis", "epochs"});
  root.RequireSchemaVersion("rtcal_epochs", kEpochSchemaVersion);
  const std::filesystem::path base = path.parent_path();
  EpochSet set;
  set.path = path;
  set.name = root["name"].String();
  set.reference_id = root["reference"].String();
  if (root.Has("exposure_log")) {
    set.exposure_log_path = Resolve(base, root["exposure_log"].String());
    set.exposures = capture::ReadExposureLog(set.exposure_log_path.string()).records;
  }
  if (root.Has("model")) set.model = ReadModel(root["model"]);
  if (root.Has("analysis")) set.analysis = ReadAnalysisSettings(root["analysis"], set.analysis);
  const Field epochs = root["epochs"];
  if (!epochs.IsSequence() || epochs.size() < 2) {
    epochs.Fail("must be a list of at least two epochs (the reference and one more)");
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    const Field item = epochs[k];
    item.OnlyKeys({"id", "load", "project", "exposure"});
    Epoch epoch;
    epoch.id = item["id"].String();
    if (!ids.insert(epoch.id).second) item["id"].Fail("is given to two epochs");
    epoch.load = item.StringOr("load", epoch.load);
    epoch.project_path = Resolve(base, item["project"].String());
    epoch.project = io::ReadProject(epoch.project_path);
    if (item.Has("exposure")) {
      if (set.exposure_log_path.empty()) {
        item["exposure"].Fail("needs the exposure_log the set does not name");
      }
      epoch.exposure = item["exposure"].Int64("an exposure counter");
      CheckExposure(epoch, set, item["exposure"]);
    }
    set.epochs.push_back(std::move(epoch));
  }
  if (!ids.count(set.reference_id)) {
    root["reference"].Fail(fmt::format("is '{}', which is no epoch of the set", set.reference_id));
  }
  return set;
}

void WriteEpochSet(const EpochSet& set, const std::filesystem::path& path) {
  const std::filesystem::path base = path.parent_path();
  auto relative = [&](const std::filesystem::path& p) {
    return p.is_absolute() ? p.lexically_relative(base).generic_string() : p.generic_string();
  };
  io::YamlWriter out;
  out.BeginMap();
  out.Key("rtcal_epochs").Value(kEpochSchemaVersion);
  out.Key("name").Value(set.name);
  out.Key("reference").Value(set.reference_id);
  if (!set.exposure_log_path.empty()) {
    out.Key("exposure_log").Value(relative(set.exposure_log_path));
  }
  const ModelGeometry& model = set.model;
  const double scale = 1.0 / MetresPer(model.unit);
  out.Key("model").BeginMap();
  out.Key("unit").Value(LengthUnitSymbol(model.unit));
  if (!model.outline_m.empty()) {
    out.Key("outline").BeginList(Style::kFlow);
    for (const Eigen::Vector2d& v : model.outline_m) {
      out.BeginList(Style::kFlow).Value(scale * v.x()).Value(scale * v.y()).EndList();
    }
    out.EndList();
  }
  out.Key("span_axis").Value(model.span_axis == 0 ? "x" : "y");
  out.Key("root").Value(scale * model.root_m);
  if (!model.series_points.empty()) out.Key("series_points").Strings(model.series_points);
  out.EndMap();
  WriteAnalysisSettings(set.analysis, out);
  out.Key("epochs").BeginList();
  for (const Epoch& epoch : set.epochs) {
    out.BeginMap(Style::kFlow);
    out.Key("id").Value(epoch.id);
    out.Key("load").Value(epoch.load);
    out.Key("project").Value(relative(epoch.project_path));
    if (epoch.exposure) out.Key("exposure").Value(*epoch.exposure);
    out.EndMap();
  }
  out.EndList().EndMap();
  WriteFileAtomically(path, out.str() + "\n");
}

}  // namespace rtcal::deflection
