#include "rtcal/io/elevation_series_file.h"

#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::io {
namespace {

// An angle {value: V, unit: deg|rad} within 0 … 90°, radians.
double ElevationAngle(const Field& field) {
  if (!field.IsMap()) field.Fail("must be an angle {value: V, unit: deg | rad}");
  field.OnlyKeys({"value", "unit"});
  const double value = field["value"].Number();
  const double per_unit = field["unit"].Choice<double>({{"deg", kDegree}, {"rad", 1.0}});
  const double radians = value * per_unit;
  if (radians < 0 || radians > kPi / 2 + 1e-12) {
    field.Fail(fmt::format("must be within 0 … 90°, got {:g}°", radians / kDegree));
  }
  return radians;
}

ElevationSeriesEntry ReadSurvey(const Field& item, const std::filesystem::path& base) {
  item.OnlyKeys({"id", "elevation", "surface", "project"});
  ElevationSeriesEntry entry;
  entry.elevation_rad = ElevationAngle(item["elevation"]);
  entry.id = item.StringOr("id", fmt::format("E{:g}", entry.elevation_rad / kDegree));
  if (item.Has("surface") == item.Has("project")) {
    item.Fail("must give exactly one of 'surface' (a surface job) and 'project' (a project)");
  }
  const Field file = item[item.Has("surface") ? "surface" : "project"];
  entry.path = (base / file.String()).lexically_normal();
  if (item.Has("surface")) {
    entry.surface_job = ReadSurfaceJob(entry.path);
  } else {
    entry.project = ReadProject(entry.path);
    if (!entry.project->surface) {
      file.Fail(
          fmt::format("names {}, which has no surface section to analyse", entry.path.string()));
    }
  }
  return entry;
}

}  // namespace

ElevationSeriesFile ReadElevationSeriesFile(const std::filesystem::path& path) {
  const Field root = Field::LoadFile(path, "elevation series file");
  root.OnlyKeys({"rtcal_elevation_series", "name", "rigging_elevation", "model", "reference",
                 "output", "surveys"});
  root.RequireSchemaVersion("rtcal_elevation_series", kElevationSeriesSchemaVersion);
  const std::filesystem::path base = path.parent_path();
  ElevationSeriesFile series;
  series.path = path;
  series.name = root.StringOr("name", path.stem().string());
  if (root.Has("rigging_elevation")) {
    series.options.rigging_elevation_rad = ElevationAngle(root["rigging_elevation"]);
  }
  if (root.Has("model")) {
    using surface::ElevationModel;
    series.options.model =
        root["model"].Choice<ElevationModel>({{"auto", ElevationModel::kAuto},
                                              {"homologous", ElevationModel::kHomologous},
                                              {"linear", ElevationModel::kLinear},
                                              {"constant", ElevationModel::kConstant}});
  }
  series.output_directory = base / "elevation";
  if (root.Has("output")) {
    const Field output = root["output"];
    output.OnlyKeys({"directory"});
    series.output_directory = base / output["directory"].String();
  }
  const Field surveys = root["surveys"];
  if (!surveys.IsSequence() || surveys.size() == 0) {
    surveys.Fail("must be a list of surveys, each {id, elevation, surface | project}");
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < surveys.size(); ++k) {
    ElevationSeriesEntry entry = ReadSurvey(surveys[k], base);
    if (!ids.insert(entry.id).second) {
      surveys[k].Fail(fmt::format("has the id '{}' of an earlier survey", entry.id));
    }
    series.surveys.push_back(std::move(entry));
  }
  if (root.Has("reference")) {
    const Field reference = root["reference"];
    series.options.reference_id = reference.String();
    if (!ids.count(series.options.reference_id)) {
      reference.Fail(
          fmt::format("is '{}', which is no survey of the series", series.options.reference_id));
    }
  }
  return series;
}

std::vector<std::filesystem::path> ElevationSeriesInputFiles(const ElevationSeriesFile& series) {
  std::vector<std::filesystem::path> files{series.path};
  for (const ElevationSeriesEntry& entry : series.surveys) {
    files.push_back(entry.path);
    if (entry.surface_job) files.push_back(entry.surface_job->points_file);
    if (entry.project) {
      const auto project_files = ProjectInputFiles(*entry.project);
      files.insert(files.end(), project_files.begin(), project_files.end());
    }
  }
  return files;
}

}  // namespace rtcal::io
