#include "rtcal/range/range_file.h"

#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/capture/exposure_log.h"
#include "rtcal/core/error.h"
#include "rtcal/core/significance.h"
#include "rtcal/core/units.h"
#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_field.h"

#include "range/range_fields.h"

namespace rtcal::range {
namespace {

namespace fs = std::filesystem;
using io::Field;

SurveyedPosition ReadPosition(const Field& f) {
  if (f.Has("latitude_deg")) {
    f.OnlyKeys({"latitude_deg", "longitude_deg", "height_m"});
    return SurveyedPosition::Geodetic({f["latitude_deg"].Number() * kDegree,
                                       f["longitude_deg"].Number() * kDegree,
                                       f["height_m"].Number()});
  }
  if (f.Has("utm_zone")) {
    f.OnlyKeys({"utm_zone", "hemisphere", "easting_m", "northing_m", "height_m"});
    const geo::UtmUps grid{f["utm_zone"].Int("a zone number 0-60"),
                           f["hemisphere"].Choice({"north", "south"}) == "north",
                           f["easting_m"].Number(), f["northing_m"].Number()};
    return SurveyedPosition::UtmUps(grid, f["height_m"].Number());
  }
  if (f.Has("ecef_m")) {
    f.OnlyKeys({"ecef_m"});
    return SurveyedPosition::Ecef(f["ecef_m"].Vector3());
  }
  f.Fail(
      "must give latitude_deg/longitude_deg/height_m, utm_zone/hemisphere/easting_m/"
      "northing_m/height_m, or ecef_m");
}

double ArcSeconds(const Field& f, const std::string& key, bool zero_allowed) {
  const Field v = f[key];
  const double value = v.Number();
  if (value < 0.0 || (!zero_allowed && value == 0.0)) {
    v.Fail(fmt::format("must be {} 0, got {}", zero_allowed ? ">=" : ">", value));
  }
  return value * kArcSecond;
}

// The times of a table's rows, which must increase row by row: the station models interpolate
// between neighbouring samples, so a table out of order (or a repeated time) is refused here, at
// the row, rather than later by the model without a file or line.
class IncreasingTimes {
 public:
  double Check(double time_s, const InputLocation& where) {
    if (previous_s_ && !(time_s > *previous_s_)) {
      throw InputError(fmt::format("time {} s is not after the previous row's {} s: rows must be "
                                   "in strictly increasing time",
                                   time_s, *previous_s_),
                       where);
    }
    previous_s_ = time_s;
    return time_s;
  }

 private:
  std::optional<double> previous_s_;
};

// Refuses an id seen before in the same list (`what`: "control point"), at `where`.
void CheckUnique(std::set<std::string>& seen, const std::string& id, const char* what,
                 const InputLocation& where) {
  if (!seen.insert(id).second) {
    throw InputError(fmt::format("{} '{}' is given twice", what, id), where);
  }
}

fs::path Beside(const fs::path& file, const std::string& relative) {
  return file.parent_path() / relative;
}

TheodoliteStation ReadTheodolite(const Field& f, const fs::path& file) {
  f.OnlyKeys({"id", "kind", "position", "position_sigma_m", "sigma_azimuth_arcsec",
              "sigma_elevation_arcsec", "azimuth_zero_sigma_arcsec", "level_sigma_arcsec",
              "observations"});
  TheodoliteStation s;
  s.id = f["id"].String();
  s.position = ReadPosition(f["position"]);
  s.position_sigma_m = f.NumberOr("position_sigma_m", 0.0);
  if (s.position_sigma_m < 0.0) f["position_sigma_m"].Fail("must be >= 0");
  s.sigma_azimuth_rad = ArcSeconds(f, "sigma_azimuth_arcsec", false);
  s.sigma_elevation_rad = ArcSeconds(f, "sigma_elevation_arcsec", false);
  s.azimuth_zero_sigma_rad = ArcSeconds(f, "azimuth_zero_sigma_arcsec", true);
  s.level_sigma_rad = ArcSeconds(f, "level_sigma_arcsec", true);
  const io::TextTable table =
      io::ReadTextTable(Beside(file, f["observations"].String()), "theodolite observation file");
  const int t = table.Require("time_s", "the reading's time in s");
  const int az = table.Require("azimuth_deg", "the azimuth reading in degrees");
  const int el = table.Require("elevation_deg", "the elevation reading in degrees");
  IncreasingTimes times;
  for (const io::TextTable::Row& row : table.rows) {
    s.samples.push_back({times.Check(table.Number(row, t), table.Where(row, t)),
                         table.NumberIn(row, az, -360.0, 360.0) * kDegree,
                         table.NumberIn(row, el, -90.0, 90.0) * kDegree});
  }
  return s;
}

// Exposure instants by image id, seconds after the camera's `exposure_log_origin_ns` on the log's
// clock (0 where it gives none). The difference is taken in 64 bits, exact to the nanosecond, and
// refused where it leaves them (two fuzzed extremes overflowed it).
std::map<std::string, double> ExposureTimes(const fs::path& log, const Field& camera) {
  const char* const key = "exposure_log_origin_ns";
  const std::int64_t origin_ns = camera.Has(key) ? camera[key].Int64("ns") : 0;
  std::map<std::string, double> times;
  for (const capture::ExposureRecord& r : capture::ReadExposureLog(log.string()).records) {
    std::int64_t since_origin_ns = 0;
    if (__builtin_sub_overflow(r.instant.mid_ns, origin_ns, &since_origin_ns)) {
      camera[key].Fail(
          fmt::format("is too far from image '{}''s exposure at {} ns on the log's clock",
                      r.image_id, r.instant.mid_ns));
    }
    times[r.image_id] = static_cast<double>(since_origin_ns) * 1e-9;
  }
  return times;
}

CameraStationInput ReadCamera(const Field& f, const fs::path& file) {
  f.OnlyKeys({"id", "kind", "camera", "image_sigma_px", "control", "observations", "exposure_log",
              "exposure_log_origin_ns"});
  CameraStationInput input;
  CameraStation& s = input.station;
  s.id = f["id"].String();
  const camera::CameraCalibration calibration =
      camera::LoadCameraCalibration(Beside(file, f["camera"].String()).string());
  if (!calibration.sensor) f["camera"].Fail("must be a digital camera (pixel measurements)");
  const camera::DigitalSensor& sensor = *calibration.sensor;
  s.camera = calibration.model;
  s.image_sigma_m = f["image_sigma_px"].Positive() * sensor.mean_pitch_m();

  const io::TextTable control =
      io::ReadTextTable(Beside(file, f["control"].String()), "camera control file");
  const int id = control.Require("id", "the control point's id");
  const int e = control.Require("east_m", "the site-frame east coordinate in m");
  const int n = control.Require("north_m", "the site-frame north coordinate in m");
  const int u = control.Require("up_m", "the site-frame up coordinate in m");
  const int cu = control.Require("u_px", "the image column in pixels");
  const int cv = control.Require("v_px", "the image row in pixels");
  std::set<std::string> control_ids;
  for (const io::TextTable::Row& row : control.rows) {
    orient::ResectionPoint p;
    p.id = control.Text(row, id);
    CheckUnique(control_ids, p.id, "control point", control.Where(row, id));
    p.point_in_world = {control.Number(row, e), control.Number(row, n), control.Number(row, u)};
    p.image.point_in_image_m =
        sensor.ImageFromPixel({control.Number(row, cu), control.Number(row, cv)});
    p.image.sigma_m = s.image_sigma_m;
    input.control.push_back(p);
  }

  const io::TextTable table =
      io::ReadTextTable(Beside(file, f["observations"].String()), "camera observation file");
  const int ou = table.Require("u_px", "the target's image column in pixels");
  const int ov = table.Require("v_px", "the target's image row in pixels");
  std::map<std::string, double> exposure_times;
  int image_column = -1;
  int time_column = -1;
  if (f.Has("exposure_log")) {
    exposure_times = ExposureTimes(Beside(file, f["exposure_log"].String()), f);
    image_column = table.Require("image_id", "the image id of the exposure log");
  } else {
    time_column = table.Require("time_s", "the exposure time in s (or give an exposure_log)");
  }
  IncreasingTimes times;
  for (const io::TextTable::Row& row : table.rows) {
    ImageSample sample;
    if (image_column >= 0) {
      const std::string& image = table.Text(row, image_column);
      const auto found = exposure_times.find(image);
      if (found == exposure_times.end()) {
        throw InputError(fmt::format("image '{}' is not in the exposure log", image),
                         table.Where(row, image_column));
      }
      sample.time_s = times.Check(found->second, table.Where(row, image_column));
    } else {
      sample.time_s = times.Check(table.Number(row, time_column), table.Where(row, time_column));
    }
    sample.point_in_image_m = sensor.ImageFromPixel({table.Number(row, ou), table.Number(row, ov)});
    s.samples.push_back(sample);
  }
  return input;
}

InstrumentTrack ReadInstrument(const Field& f, const fs::path& file) {
  f.OnlyKeys({"id", "measurement", "site", "sigma_azimuth_arcsec", "sigma_elevation_arcsec",
              "sigma_range_m", "sigma_m", "observations"});
  InstrumentTrack track;
  track.id = f["id"].String();
  const std::string kind =
      f["measurement"].Choice({"azimuth-elevation-range", "position-site", "position-ecef"});
  const io::TextTable table =
      io::ReadTextTable(Beside(file, f["observations"].String()), "instrument track file");
  const int t = table.Require("time_s", "the instrument's time in s");
  int columns[3];
  if (kind == "azimuth-elevation-range") {
    track.measurement = InstrumentMeasurement::kAzimuthElevationRange;
    track.site = ReadPosition(f["site"]);
    track.sigma << ArcSeconds(f, "sigma_azimuth_arcsec", false),
        ArcSeconds(f, "sigma_elevation_arcsec", false), f["sigma_range_m"].Positive();
    columns[0] = table.Require("azimuth_deg", "the azimuth in degrees");
    columns[1] = table.Require("elevation_deg", "the elevation in degrees");
    columns[2] = table.Require("range_m", "the range in m");
  } else {
    const bool site = kind == "position-site";
    track.measurement =
        site ? InstrumentMeasurement::kPositionInSite : InstrumentMeasurement::kPositionInEcef;
    track.sigma.setConstant(f["sigma_m"].Positive());
    const char* names[3] = {"east_m", "north_m", "up_m"};
    const char* ecef[3] = {"x_m", "y_m", "z_m"};
    for (int k = 0; k < 3; ++k) {
      columns[k] = table.Require(site ? names[k] : ecef[k], "a coordinate in m");
    }
  }
  IncreasingTimes times;
  for (const io::TextTable::Row& row : table.rows) {
    InstrumentSample s;
    s.time_s = times.Check(table.Number(row, t), table.Where(row, t));
    if (kind == "azimuth-elevation-range") {
      s.value << table.NumberIn(row, columns[0], -360.0, 360.0) * kDegree,
          table.NumberIn(row, columns[1], -90.0, 90.0) * kDegree,
          table.NumberIn(row, columns[2], 0.0, INFINITY);
    } else {
      for (int k = 0; k < 3; ++k) s.value[k] = table.Number(row, columns[k]);
    }
    track.samples.push_back(s);
  }
  return track;
}

std::vector<TruthSample> ReadTruth(const fs::path& path) {
  const io::TextTable table = io::ReadTextTable(path, "truth file");
  int c[7];
  const char* names[7] = {"time_s", "east_m", "north_m", "up_m", "ve_m_s", "vn_m_s", "vu_m_s"};
  for (int k = 0; k < 7; ++k) c[k] = table.Require(names[k], "a number");
  std::vector<TruthSample> truth;
  IncreasingTimes times;
  for (const io::TextTable::Row& row : table.rows) {
    TruthSample s;
    s.time_s = times.Check(table.Number(row, c[0]), table.Where(row, c[0]));
    s.position_in_site << table.Number(row, c[1]), table.Number(row, c[2]), table.Number(row, c[3]);
    s.velocity_in_site << table.Number(row, c[4]), table.Number(row, c[5]), table.Number(row, c[6]);
    truth.push_back(s);
  }
  return truth;
}

}  // namespace

RangeJob ReadRangeFile(const fs::path& path) {
  const Field root = Field::LoadFile(path, "range file");
  root.OnlyKeys({"rtcal_range", "units", "frame", "site", "stations", "instruments", "track",
                 "smoothing", "evaluation", "truth"});
  CheckVersionAndUnits(root, "rtcal_range");
  root["frame"].Choice({"east-north-up"});
  RangeJob job;
  job.source = path.string();
  job.site_origin = ReadSite(root["site"]);
  const Field stations = root["stations"];
  if (!stations.IsSequence()) stations.Fail("must be a list");
  std::set<std::string> ids;  // of stations and instruments: the report and track name them
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const Field s = stations[k];
    CheckUnique(ids, s["id"].String(), "station or instrument id", s["id"].Where());
    if (s["kind"].Choice({"theodolite", "camera"}) == "theodolite") {
      job.theodolites.push_back(ReadTheodolite(s, path));
    } else {
      job.cameras.push_back(ReadCamera(s, path));
    }
  }
  if (root.Has("instruments")) {
    const Field instruments = root["instruments"];
    if (!instruments.IsSequence()) instruments.Fail("must be a list");
    for (std::size_t k = 0; k < instruments.size(); ++k) {
      const Field id = instruments[k]["id"];
      CheckUnique(ids, id.String(), "station or instrument id", id.Where());
      job.instruments.push_back(ReadInstrument(instruments[k], path));
    }
  }
  if (root.Has("track")) {
    const Field t = root["track"];
    t.OnlyKeys({"epoch_station", "simultaneity_tolerance_s", "max_interpolation_span_s",
                "angular_fourth_derivative_deg_s4", "min_intersection_angle_deg",
                "skip_underdetermined_epochs"});
    job.track.epoch_station = t.StringOr("epoch_station", job.track.epoch_station);
    job.track.simultaneity_tolerance_s =
        t.PositiveOr("simultaneity_tolerance_s", job.track.simultaneity_tolerance_s);
    job.track.max_interpolation_span_s =
        t.PositiveOr("max_interpolation_span_s", job.track.max_interpolation_span_s);
    if (t.Has("angular_fourth_derivative_deg_s4")) {
      job.track.angular_fourth_derivative_rad_s4 =
          t["angular_fourth_derivative_deg_s4"].Number() * kDegree;
    }
    if (t.Has("min_intersection_angle_deg")) {
      job.track.min_intersection_angle_rad = t["min_intersection_angle_deg"].Positive() * kDegree;
    }
    job.track.skip_underdetermined_epochs =
        t.BoolOr("skip_underdetermined_epochs", job.track.skip_underdetermined_epochs);
  }
  if (root.Has("smoothing")) {
    const Field s = root["smoothing"];
    s.OnlyKeys({"model", "process_noise"});
    const std::string model =
        s["model"].Choice({"none", "constant-velocity", "constant-acceleration"});
    job.smooth = model != "none";
    job.smoothing.model = model == "constant-velocity" ? MotionModel::kConstantVelocity
                                                       : MotionModel::kConstantAcceleration;
    job.smoothing.process_noise = s.PositiveOr("process_noise", job.smoothing.process_noise);
  }
  if (root.Has("evaluation")) {
    const Field e = root["evaluation"];
    e.OnlyKeys({"significance_level", "time_offset_s"});
    job.evaluation.significance_level =
        e.NumberOr("significance_level", job.evaluation.significance_level);
    if (!IsSignificanceLevel(job.evaluation.significance_level)) {
      e["significance_level"].Fail("must be " + SignificanceLevelDomain());
    }
    job.evaluation.time_offset_s = e.NumberOr("time_offset_s", job.evaluation.time_offset_s);
  }
  if (root.Has("truth")) job.truth = ReadTruth(Beside(path, root["truth"].String()));
  return job;
}

}  // namespace rtcal::range
