#include "rtcal/camera/camera_calibration.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::camera {

namespace {

using io::Field;

constexpr double kMinPrincipalDistanceM = 1e-3;
constexpr double kMaxPrincipalDistanceM = 10.0;

// Rejects `field` with a message that names what it means rather than its key.
[[noreturn]] void Reject(const Field& field, const std::string& message) {
  throw InputError(message, field.Where());
}

// The section `key` of `parent`, with only the keys the schema gives it.
Field Section(const Field& parent, const char* key, const std::vector<std::string>& keys) {
  const Field section = parent[key];
  section.OnlyKeys(keys);
  return section;
}

ValueStatus ReadStatus(const Field& section) {
  return section["status"].Choice<ValueStatus>(
      {{"nominal", ValueStatus::kNominal}, {"calibrated", ValueStatus::kCalibrated}});
}

// A number that must be > 0; `what` and `unit` name it in the message.
double Positive(const Field& field, const std::string& what, const std::string& unit) {
  const double value = field.Number();
  if (!(value > 0.0)) {
    Reject(field,
           fmt::format("{} must be > 0, got {}{}", what, value, unit.empty() ? "" : " " + unit));
  }
  return value;
}

int PositiveInteger(const Field& field) {
  const std::int64_t value = field.Int64();
  if (value < 1 || value > 1000000) {
    Reject(field, fmt::format("expected a whole number 1 … 1000000, got {}", value));
  }
  return static_cast<int>(value);
}

// Metres per unit for a field that names an image-plane length unit (m, mm, um).
double ImagePlaneMetresPer(const Field& field) {
  return MetresPer(field.Parsed([](const std::string& symbol, const std::string& name) {
    const char* expected = "a length unit for the image plane: m, mm or um";
    LengthUnit unit = LengthUnit::kMetres;
    try {
      unit = ParseLengthUnit(symbol, name);
    } catch (const InvalidArgumentError&) {
      throw InvalidArgumentError(name, expected, "'" + symbol + "'");
    }
    if (unit == LengthUnit::kFeet || unit == LengthUnit::kInches) {
      throw InvalidArgumentError(name, expected, "'" + symbol + "'");
    }
    return unit;
  }));
}

struct Units {
  double length_m = 0.0;       // metres per file length unit
  std::string length_symbol;   // for messages
  double pixel_pitch_m = 0.0;  // metres per file pixel-pitch unit (digital only)
};

// A width × height pair in the file's length unit, converted to metres.
Eigen::Vector2d ReadSize(const Field& plate, const char* key, const Units& units) {
  const Field size = Section(plate, key, {"width", "height"});
  return units.length_m * Eigen::Vector2d(Positive(size["width"], "width", units.length_symbol),
                                          Positive(size["height"], "height", units.length_symbol));
}

PlateFormat ReadPlate(const Field& root, const Units& units) {
  const Field plate = Section(root, "plate", {"size", "format", "fiducial_tolerance", "fiducials"});
  PlateFormat format;
  const Eigen::Vector2d plate_size = ReadSize(plate, "size", units);
  const Eigen::Vector2d image_size = ReadSize(plate, "format", units);
  if (image_size.x() > plate_size.x() || image_size.y() > plate_size.y()) {
    Reject(plate["format"], "the image format must fit on the plate (size)");
  }
  format.plate_width_m = plate_size.x();
  format.plate_height_m = plate_size.y();
  format.format_width_m = image_size.x();
  format.format_height_m = image_size.y();
  format.fiducial_tolerance_m =
      units.length_m *
      Positive(plate["fiducial_tolerance"], "fiducial tolerance", units.length_symbol);

  const Field fiducials = Section(plate, "fiducials", {"status", "marks"});
  format.fiducials_status = ReadStatus(fiducials);
  const Field marks = fiducials["marks"];
  if (!marks.IsSequence()) Reject(marks, "expected a list of fiducial marks");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const Field mark = marks[i];
    mark.OnlyKeys({"id", "x", "y"});
    Fiducial fiducial;
    fiducial.id = mark["id"].String();
    if (!ids.insert(fiducial.id).second) {
      Reject(mark["id"], fmt::format("fiducial id '{}' appears twice", fiducial.id));
    }
    fiducial.point_in_image =
        units.length_m * Eigen::Vector2d(mark["x"].Number(), mark["y"].Number());
    if (std::abs(fiducial.point_in_image.x()) > 0.5 * format.plate_width_m ||
        std::abs(fiducial.point_in_image.y()) > 0.5 * format.plate_height_m) {
      Reject(mark, "the fiducial lies outside the plate (plate.size)");
    }
    format.fiducials.push_back(fiducial);
  }
  if (format.fiducials.size() < 2) {
    Reject(marks, fmt::format("interior orientation needs at least 2 fiducial marks, got {}",
                              format.fiducials.size()));
  }
  return format;
}

DigitalSensor ReadSensor(const Field& root, const Units& units) {
  const Field sensor = Section(root, "sensor", {"width_px", "height_px", "pixel_pitch"});
  const Field pitch = Section(sensor, "pixel_pitch", {"x", "y"});
  const char* unit = "(units.pixel_pitch)";
  return DigitalSensor(PositiveInteger(sensor["width_px"]), PositiveInteger(sensor["height_px"]),
                       units.pixel_pitch_m * Positive(pitch["x"], "pixel pitch", unit),
                       units.pixel_pitch_m * Positive(pitch["y"], "pixel pitch", unit));
}

CollinearityModel ReadModel(const Field& root, const Units& units, CameraCalibration* calibration) {
  const Field interior = Section(root, "interior", {"status", "c", "x0", "y0"});
  calibration->interior_status = ReadStatus(interior);
  const double c = Positive(interior["c"], "principal distance", units.length_symbol);
  const double c_m = c * units.length_m;
  if (c_m < kMinPrincipalDistanceM || c_m > kMaxPrincipalDistanceM) {
    Reject(interior["c"], fmt::format("principal distance {} {} = {} m is outside 1 mm … 10 m; is "
                                      "units.length right?",
                                      c, units.length_symbol, c_m));
  }
  const double u = units.length_m;
  CollinearityModel::ParameterVector p{};
  p[CollinearityModel::kC] = c_m;
  p[CollinearityModel::kX0] = u * interior["x0"].Number();
  p[CollinearityModel::kY0] = u * interior["y0"].Number();

  const Field distortion =
      Section(root, "distortion", {"status", "k1", "k2", "k3", "p1", "p2", "b1", "b2"});
  calibration->distortion_status = ReadStatus(distortion);
  // Coefficients are per the file's length unit: k1 [unit⁻²] = K1 [m⁻²] · u², and so on.
  p[CollinearityModel::kK1] = distortion["k1"].Number() / std::pow(u, 2);
  p[CollinearityModel::kK2] = distortion["k2"].Number() / std::pow(u, 4);
  p[CollinearityModel::kK3] = distortion["k3"].Number() / std::pow(u, 6);
  p[CollinearityModel::kP1] = distortion["p1"].Number() / u;
  p[CollinearityModel::kP2] = distortion["p2"].Number() / u;
  p[CollinearityModel::kB1] = distortion["b1"].Number();
  p[CollinearityModel::kB2] = distortion["b2"].Number();
  try {
    return CollinearityModel(p);
  } catch (const InvalidArgumentError& e) {
    Reject(distortion, e.what());
  }
}

CameraCalibration Parse(const Field& root) {
  root.OnlyKeys({"format", "version", "name", "description", "kind", "units", "image_frame", "lens",
                 "interior", "distortion", "plate", "sensor"});
  if (root["format"].String() != "rtcal-camera") Reject(root["format"], "expected 'rtcal-camera'");
  if (root["version"].Number() != 1.0) Reject(root["version"], "this rtcal reads version 1 only");
  CameraCalibration calibration;
  calibration.source = root.file();
  calibration.name = root["name"].String();
  calibration.description = root.StringOr("description", "");
  calibration.kind = root["kind"].Choice<CameraKind>(
      {{"plate", CameraKind::kPlate}, {"digital", CameraKind::kDigital}});
  const bool plate = calibration.kind == CameraKind::kPlate;

  const Field units_field = plate ? Section(root, "units", {"length"})
                                  : Section(root, "units", {"length", "pixel_pitch"});
  Units units;
  units.length_m = ImagePlaneMetresPer(units_field["length"]);
  units.length_symbol = units_field["length"].String();
  if (!plate) units.pixel_pitch_m = ImagePlaneMetresPer(units_field["pixel_pitch"]);

  if (root["image_frame"].String() != "x-right-y-down") {
    Reject(root["image_frame"],
           "expected 'x-right-y-down' (convert y-up coordinates before writing the file)");
  }
  calibration.f_number = Positive(Section(root, "lens", {"f_number"})["f_number"], "f-number", "");
  calibration.model = ReadModel(root, units, &calibration);

  const char* other = plate ? "sensor" : "plate";
  if (root.Has(other)) {
    Reject(root[other],
           fmt::format("a {} camera has no '{}' section", CameraKindName(calibration.kind), other));
  }
  if (plate) {
    calibration.plate = ReadPlate(root, units);
  } else {
    calibration.sensor = ReadSensor(root, units);
  }
  return calibration;
}

}  // namespace

CollinearityModel::Parameter ParseCameraParameter(const std::string& name,
                                                  const std::string& what) {
  using Model = CollinearityModel;
  std::string list;
  for (int k = 0; k < Model::kNumParameters; ++k) {
    const auto parameter = static_cast<Model::Parameter>(k);
    const std::string known = Model::ParameterName(parameter);
    list += (list.empty() ? "" : ", ") + known;
    std::string lower = known;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name == known || name == lower) return parameter;
  }
  throw InvalidArgumentError(what, fmt::format("a camera parameter ({})", list), "'" + name + "'");
}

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
  return Parse(io::Field::Parse(yaml_text, source));
}

CameraCalibration LoadCameraCalibration(const std::string& path) {
  return Parse(io::Field::LoadFile(path, "camera calibration file"));
}

}  // namespace rtcal::camera
