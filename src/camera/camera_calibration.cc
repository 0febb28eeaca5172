#include "rtcal/camera/camera_calibration.h"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::camera {

namespace {

constexpr double kMinPrincipalDistanceM = 1e-3;
constexpr double kMaxPrincipalDistanceM = 10.0;

std::string Join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// Reads typed fields from the parsed YAML tree, turning every problem into an InputError that
// names the file, the line and column of the offending node (or of its map when a key is missing)
// and the dotted field path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& problem) const {
    InputLocation where{source_, 0, 0, field};
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) {
      where.line = mark.line + 1;
      where.column = mark.column + 1;
    }
    throw InputError(problem, where);
  }

  // The child `key` of `map`; fails when it is missing (or null).
  YAML::Node Child(const YAML::Node& map, const std::string& map_field, const char* key) const {
    const YAML::Node child = map[key];
    if (!child || child.IsNull()) {
      Fail(map, Join(map_field, key), fmt::format("required field '{}' is missing", key));
    }
    return child;
  }

  YAML::Node Map(const YAML::Node& map, const std::string& map_field, const char* key,
                 std::initializer_list<const char*> allowed_keys) const {
    const YAML::Node child = Child(map, map_field, key);
    const std::string field = Join(map_field, key);
    if (!child.IsMap()) Fail(child, field, "expected a map of fields");
    OnlyKeys(child, field, allowed_keys);
    return child;
  }

  void OnlyKeys(const YAML::Node& map, const std::string& field,
                std::initializer_list<const char*> allowed_keys) const {
    const std::set<std::string> allowed(allowed_keys.begin(), allowed_keys.end());
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>("");
      if (allowed.count(key) == 0) {
        std::string list;
        for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
        Fail(entry.first, Join(field, key),
             fmt::format("unknown field '{}' (expected one of: {})", key, list));
      }
    }
  }

  std::string String(const YAML::Node& map, const std::string& map_field, const char* key) const {
    const YAML::Node node = Child(map, map_field, key);
    if (!node.IsScalar()) Fail(node, Join(map_field, key), "expected a text value");
    return node.Scalar();
  }

  double Number(const YAML::Node& map, const std::string& map_field, const char* key) const {
    const YAML::Node node = Child(map, map_field, key);
    const std::string field = Join(map_field, key);
    double value = 0.0;
    try {
      if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, field, fmt::format("expected a number, got '{}'", Describe(node)));
    }
    if (!std::isfinite(value)) Fail(node, field, fmt::format("expected a finite number"));
    return value;
  }

  // A number that must be > 0, in `unit` (for the message).
  double Positive(const YAML::Node& map, const std::string& map_field, const char* key,
                  const std::string& what, const std::string& unit) const {
    const double value = Number(map, map_field, key);
    if (!(value > 0.0)) {
      Fail(map[key], Join(map_field, key),
           fmt::format("{} must be > 0, got {}{}", what, value, unit.empty() ? "" : " " + unit));
    }
    return value;
  }

  int PositiveInteger(const YAML::Node& map, const std::string& map_field, const char* key) const {
    const YAML::Node node = Child(map, map_field, key);
    const std::string field = Join(map_field, key);
    long long value = 0;
    try {
      value = node.as<long long>();
    } catch (const YAML::Exception&) {
      Fail(node, field, fmt::format("expected a whole number, got '{}'", Describe(node)));
    }
    if (value < 1 || value > 1000000) {
      Fail(node, field, fmt::format("expected a whole number 1 … 1000000, got {}", value));
    }
    return static_cast<int>(value);
  }

  // One of `names` (mapped to values 0, 1, …).
  int Choice(const YAML::Node& map, const std::string& map_field, const char* key,
             std::initializer_list<const char*> names) const {
    const std::string value = String(map, map_field, key);
    int index = 0;
    std::string list;
    for (const char* name : names) {
      if (value == name) return index;
      list += (list.empty() ? "" : ", ") + std::string(name);
      ++index;
    }
    Fail(map[key], Join(map_field, key), fmt::format("expected one of {}, got '{}'", list, value));
  }

  // Metres per unit for a field that names an image-plane length unit (m, mm, um).
  double LengthUnit(const YAML::Node& map, const std::string& map_field, const char* key) const {
    const std::string symbol = String(map, map_field, key);
    const std::string expected = "a length unit for the image plane: m, mm or um";
    try {
      const rtcal::LengthUnit unit = ParseLengthUnit(symbol, key);
      if (unit == rtcal::LengthUnit::kFeet || unit == rtcal::LengthUnit::kInches) {
        throw InvalidArgumentError(key, expected, symbol);
      }
      return MetresPer(unit);
    } catch (const InvalidArgumentError&) {
      Fail(map[key], Join(map_field, key), fmt::format("expected {}, got '{}'", expected, symbol));
    }
  }

  const std::string& source() const noexcept { return source_; }

 private:
  static std::string Describe(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    return node.IsMap() ? "a map" : "a list";
  }

  std::string source_;
};

ValueStatus ReadStatus(const Reader& reader, const YAML::Node& map, const std::string& field) {
  return reader.Choice(map, field, "status", {"nominal", "calibrated"}) == 0
             ? ValueStatus::kNominal
             : ValueStatus::kCalibrated;
}

struct Units {
  double length_m = 0.0;       // metres per file length unit
  std::string length_symbol;   // for messages
  double pixel_pitch_m = 0.0;  // metres per file pixel-pitch unit (digital only)
};

// A width × height pair in the file's length unit, converted to metres.
Eigen::Vector2d ReadSize(const Reader& reader, const YAML::Node& map, const std::string& field,
                         const char* key, const Units& units) {
  const YAML::Node size = reader.Map(map, field, key, {"width", "height"});
  const std::string size_field = Join(field, key);
  return units.length_m *
         Eigen::Vector2d(
             reader.Positive(size, size_field, "width", "width", units.length_symbol),
             reader.Positive(size, size_field, "height", "height", units.length_symbol));
}

PlateFormat ReadPlate(const Reader& reader, const YAML::Node& root, const Units& units) {
  const std::string field = "plate";
  const YAML::Node plate =
      reader.Map(root, "", "plate", {"size", "format", "fiducial_tolerance", "fiducials"});
  PlateFormat format;
  const Eigen::Vector2d plate_size = ReadSize(reader, plate, field, "size", units);
  const Eigen::Vector2d image_size = ReadSize(reader, plate, field, "format", units);
  if (image_size.x() > plate_size.x() || image_size.y() > plate_size.y()) {
    reader.Fail(plate["format"], "plate.format", "the image format must fit on the plate (size)");
  }
  format.plate_width_m = plate_size.x();
  format.plate_height_m = plate_size.y();
  format.format_width_m = image_size.x();
  format.format_height_m = image_size.y();
  format.fiducial_tolerance_m =
      units.length_m * reader.Positive(plate, field, "fiducial_tolerance", "fiducial tolerance",
                                       units.length_symbol);

  const YAML::Node fiducials = reader.Map(plate, field, "fiducials", {"status", "marks"});
  const std::string fiducials_field = "plate.fiducials";
  format.fiducials_status = ReadStatus(reader, fiducials, fiducials_field);
  const YAML::Node marks = reader.Child(fiducials, fiducials_field, "marks");
  const std::string marks_field = fiducials_field + ".marks";
  if (!marks.IsSequence()) reader.Fail(marks, marks_field, "expected a list of fiducial marks");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const YAML::Node mark = marks[i];
    const std::string mark_field = fmt::format("{}[{}]", marks_field, i);
    if (!mark.IsMap()) reader.Fail(mark, mark_field, "expected a map {id, x, y}");
    reader.OnlyKeys(mark, mark_field, {"id", "x", "y"});
    Fiducial fiducial;
    fiducial.id = reader.String(mark, mark_field, "id");
    if (!ids.insert(fiducial.id).second) {
      reader.Fail(mark["id"], Join(mark_field, "id"),
                  fmt::format("fiducial id '{}' appears twice", fiducial.id));
    }
    fiducial.point_in_image =
        units.length_m *
        Eigen::Vector2d(reader.Number(mark, mark_field, "x"), reader.Number(mark, mark_field, "y"));
    if (std::abs(fiducial.point_in_image.x()) > 0.5 * format.plate_width_m ||
        std::abs(fiducial.point_in_image.y()) > 0.5 * format.plate_height_m) {
      reader.Fail(mark, mark_field, "the fiducial lies outside the plate (plate.size)");
    }
    format.fiducials.push_back(fiducial);
  }
  if (format.fiducials.size() < 2) {
    reader.Fail(marks, marks_field,
                fmt::format("interior orientation needs at least 2 fiducial marks, got {}",
                            format.fiducials.size()));
  }
  return format;
}

DigitalSensor ReadSensor(const Reader& reader, const YAML::Node& root, const Units& units) {
  const std::string field = "sensor";
  const YAML::Node sensor =
      reader.Map(root, "", "sensor", {"width_px", "height_px", "pixel_pitch"});
  const YAML::Node pitch = reader.Map(sensor, field, "pixel_pitch", {"x", "y"});
  const char* unit = "(units.pixel_pitch)";
  return DigitalSensor(
      reader.PositiveInteger(sensor, field, "width_px"),
      reader.PositiveInteger(sensor, field, "height_px"),
      units.pixel_pitch_m * reader.Positive(pitch, "sensor.pixel_pitch", "x", "pixel pitch", unit),
      units.pixel_pitch_m * reader.Positive(pitch, "sensor.pixel_pitch", "y", "pixel pitch", unit));
}

CollinearityModel ReadModel(const Reader& reader, const YAML::Node& root, const Units& units,
                            CameraCalibration* calibration) {
  const YAML::Node interior = reader.Map(root, "", "interior", {"status", "c", "x0", "y0"});
  calibration->interior_status = ReadStatus(reader, interior, "interior");
  const double c =
      reader.Positive(interior, "interior", "c", "principal distance", units.length_symbol);
  const double c_m = c * units.length_m;
  if (c_m < kMinPrincipalDistanceM || c_m > kMaxPrincipalDistanceM) {
    reader.Fail(interior["c"], "interior.c",
                fmt::format("principal distance {} {} = {} m is outside 1 mm … 10 m; is "
                            "units.length right?",
                            c, units.length_symbol, c_m));
  }
  const double u = units.length_m;
  CollinearityModel::ParameterVector p{};
  p[CollinearityModel::kC] = c_m;
  p[CollinearityModel::kX0] = u * reader.Number(interior, "interior", "x0");
  p[CollinearityModel::kY0] = u * reader.Number(interior, "interior", "y0");

  const YAML::Node distortion =
      reader.Map(root, "", "distortion", {"status", "k1", "k2", "k3", "p1", "p2", "b1", "b2"});
  calibration->distortion_status = ReadStatus(reader, distortion, "distortion");
  // Coefficients are per the file's length unit: k1 [unit⁻²] = K1 [m⁻²] · u², and so on.
  p[CollinearityModel::kK1] = reader.Number(distortion, "distortion", "k1") / std::pow(u, 2);
  p[CollinearityModel::kK2] = reader.Number(distortion, "distortion", "k2") / std::pow(u, 4);
  p[CollinearityModel::kK3] = reader.Number(distortion, "distortion", "k3") / std::pow(u, 6);
  p[CollinearityModel::kP1] = reader.Number(distortion, "distortion", "p1") / u;
  p[CollinearityModel::kP2] = reader.Number(distortion, "distortion", "p2") / u;
  p[CollinearityModel::kB1] = reader.Number(distortion, "distortion", "b1");
  p[CollinearityModel::kB2] = reader.Number(distortion, "distortion", "b2");
  try {
    return CollinearityModel(p);
  } catch (const InvalidArgumentError& e) {
    reader.Fail(distortion, "distortion", e.what());
  }
}

CameraCalibration Parse(const YAML::Node& root, const Reader& reader) {
  if (!root.IsMap()) reader.Fail(root, "", "expected a YAML map (an rtcal-camera file)");
  reader.OnlyKeys(root, "",
                  {"format", "version", "name", "description", "kind", "units", "image_frame",
                   "lens", "interior", "distortion", "plate", "sensor"});
  if (reader.String(root, "", "format") != "rtcal-camera") {
    reader.Fail(root["format"], "format", "expected 'rtcal-camera'");
  }
  if (reader.Number(root, "", "version") != 1.0) {
    reader.Fail(root["version"], "version", "this rtcal reads version 1 only");
  }
  CameraCalibration calibration;
  calibration.source = reader.source();
  calibration.name = reader.String(root, "", "name");
  if (root["description"]) calibration.description = reader.String(root, "", "description");
  calibration.kind = reader.Choice(root, "", "kind", {"plate", "digital"}) == 0
                         ? CameraKind::kPlate
                         : CameraKind::kDigital;
  const bool plate = calibration.kind == CameraKind::kPlate;

  const YAML::Node units_node = plate ? reader.Map(root, "", "units", {"length"})
                                      : reader.Map(root, "", "units", {"length", "pixel_pitch"});
  Units units;
  units.length_m = reader.LengthUnit(units_node, "units", "length");
  units.length_symbol = reader.String(units_node, "units", "length");
  if (!plate) units.pixel_pitch_m = reader.LengthUnit(units_node, "units", "pixel_pitch");

  if (reader.String(root, "", "image_frame") != "x-right-y-down") {
    reader.Fail(root["image_frame"], "image_frame",
                "expected 'x-right-y-down' (convert y-up coordinates before writing the file)");
  }
  const YAML::Node lens = reader.Map(root, "", "lens", {"f_number"});
  calibration.f_number = reader.Positive(lens, "lens", "f_number", "f-number", "");
  calibration.model = ReadModel(reader, root, units, &calibration);

  const char* other = plate ? "sensor" : "plate";
  if (root[other]) {
    reader.Fail(
        root[other], other,
        fmt::format("a {} camera has no '{}' section", CameraKindName(calibration.kind), other));
  }
  if (plate) {
    calibration.plate = ReadPlate(reader, root, units);
  } else {
    calibration.sensor = ReadSensor(reader, root, units);
  }
  return calibration;
}

}  // namespace

const char* CameraKindName(CameraKind kind) noexcept {
  return kind == CameraKind::kPlate ? "plate" : "digital";
}

const char* ValueStatusName(ValueStatus status) noexcept {
  return status == ValueStatus::kNominal ? "nominal" : "calibrated";
}

Eigen::Vector2d CameraCalibration::format_size_m() const {
  if (plate) return {plate->format_width_m, plate->format_height_m};
  if (sensor) return {sensor->width_m(), sensor->height_m()};
  return Eigen::Vector2d::Zero();
}

InteriorOrientationOptions CameraCalibration::FiducialOptions() const {
  InteriorOrientationOptions options;
  if (plate) {
    options.tolerance_m = plate->fiducial_tolerance_m;
    options.tolerance_source = source;
  }
  return options;
}

CameraCalibration ParseCameraCalibration(const std::string& yaml_text, const std::string& source) {
  const Reader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("not valid YAML: {}", e.msg),
                     InputLocation{source, e.mark.line + 1, e.mark.column + 1, ""});
  }
  try {
    return Parse(root, reader);
  } catch (const YAML::Exception& e) {
    // yaml-cpp reports anything not anticipated above (e.g. a non-scalar key) this way.
    throw InputError(fmt::format("unexpected structure: {}", e.msg),
                     InputLocation{source, e.mark.line + 1, e.mark.column + 1, ""});
  }
}

CameraCalibration LoadCameraCalibration(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError("cannot open the camera calibration file", InputLocation{path, 0, 0, ""});
  }
  std::ostringstream text;
  text << file.rdbuf();
  return ParseCameraCalibration(text.str(), path);
}

}  // namespace rtcal::camera
