#include "rtcal/io/surface_job.h"

#include "rtcal/core/error.h"
#include "rtcal/io/surface_fields.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::io {

SurfaceJob ReadSurfaceJob(const std::filesystem::path& path) {
  const Field root = Field::LoadFile(path, "surface job file");
  root.OnlyKeys(
      WithSurfaceAnalysisKeys({"rtcal_surface", "name", "points", "paper_mode", "output"}));
  root.RequireSchemaVersion("rtcal_surface", 1);
  const std::filesystem::path base = path.parent_path();
  SurfaceJob job;
  job.path = path;
  job.name = root.StringOr("name", path.stem().string());

  const Field points = root["points"];
  points.OnlyKeys({"file", "unit", "scale", "handedness", "columns"});
  job.points_file = base / points["file"].String();
  if (points.Has("unit")) job.points_options.unit = points["unit"].Unit();
  job.points_options.scale_denominator =
      points.PositiveOr("scale", job.points_options.scale_denominator);
  if (points.Has("handedness")) job.points_options.handedness = points["handedness"].Handedness();
  if (points.Has("columns")) job.points_options.columns = points["columns"].ColumnNames();

  job.paper_mode = root.BoolOr("paper_mode", job.paper_mode);
  SurfaceAnalysisFields fields = ReadSurfaceAnalysisFields(root);
  job.analysis = std::move(fields.analysis);
  job.given_vertex_in_file = fields.given_vertex;
  job.error_map_interval_m = fields.error_map_interval_m;
  job.error_map_on_construction_axes = fields.error_map_on_construction_axes;
  job.output_directory = base / "results";
  if (root.Has("output")) {
    const Field o = root["output"];
    o.OnlyKeys({"directory", "unit"});
    if (o.Has("directory")) job.output_directory = base / o["directory"].String();
    if (o.Has("unit")) job.output_unit = o["unit"].Unit();
  }
  return job;
}

SurfaceJobPoints ReadSurfaceJobPoints(SurfaceJob& job) {
  SurfaceJobPoints read;
  read.table = ReadPointsTable(job.points_file, job.points_options);
  read.points = ToRightHandedMetres(read.table);
  if (job.given_vertex_in_file) {
    job.analysis.construction_axes.given.vertex_m =
        ToRightHandedMetres(*job.given_vertex_in_file, read.table.unit, job.points_options);
  }
  return read;
}

}  // namespace rtcal::io
