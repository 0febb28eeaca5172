#include "rtcal/camera/camera_calibration.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/core/version.h"
#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/io/yaml_writer.h"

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

// A number that must be > 0, times 10^power_of_ten (the file's unit to SI); `what` and `unit`
// name it in the message.
double Positive(const Field& field, const std::string& what, const std::string& unit,
                int power_of_ten = 0) {
  const double value = field.ScaledNumber(power_of_ten);
  if (!(value > 0.0)) {
    Reject(field, fmt::format("{} must be > 0, got {}{}", what, field.Number(),
                              unit.empty() ? "" : " " + unit));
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

constexpr const char* kImagePlaneUnits = "a length unit for the image plane: m, mm or um";

// The power of ten from an image-plane unit to metres: m 0, mm −3, um −6. The file's numbers are
// converted by shifting their decimal exponent (io::ParseScaledNumber), which rounds once, so that
// what WriteCameraCalibration writes in any of these units reads back bit for bit.
std::optional<int> ImagePlaneExponent(LengthUnit unit) {
  if (unit == LengthUnit::kMetres) return 0;
  if (unit == LengthUnit::kMillimetres) return -3;
  if (unit == LengthUnit::kMicrometres) return -6;
  return std::nullopt;
}

int ImagePlaneExponent(const Field& field) {
  return field.Parsed([](const std::string& symbol, const std::string& name) {
    std::optional<int> exponent;
    try {
      exponent = ImagePlaneExponent(ParseLengthUnit(symbol, name));
    } catch (const InvalidArgumentError&) {
    }
    if (!exponent) throw InvalidArgumentError(name, kImagePlaneUnits, "'" + symbol + "'");
    return *exponent;
  });
}

struct Units {
  int length = 0;             // metres = file length · 10^length
  std::string length_symbol;  // for messages
  int pixel_pitch = 0;        // metres = file pixel pitch · 10^pixel_pitch (digital only)
};

// A width × height pair in the file's length unit, converted to metres.
Eigen::Vector2d ReadSize(const Field& plate, const char* key, const Units& units) {
  const Field size = Section(plate, key, {"width", "height"});
  return {Positive(size["width"], "width", units.length_symbol, units.length),
          Positive(size["height"], "height", units.length_symbol, units.length)};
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
  format.fiducial_tolerance_m = Positive(plate["fiducial_tolerance"], "fiducial tolerance",
                                         units.length_symbol, units.length);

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
    fiducial.point_in_image = {mark["x"].ScaledNumber(units.length),
                               mark["y"].ScaledNumber(units.length)};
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
                       Positive(pitch["x"], "pixel pitch", unit, units.pixel_pitch),
                       Positive(pitch["y"], "pixel pitch", unit, units.pixel_pitch));
}

CollinearityModel ReadModel(const Field& root, const Units& units, CameraCalibration* calibration) {
  const Field interior = Section(root, "interior", {"status", "c", "x0", "y0"});
  calibration->interior_status = ReadStatus(interior);
  const int u = units.length;  // metres = file length · 10^u
  const double c_m = Positive(interior["c"], "principal distance", units.length_symbol, u);
  if (c_m < kMinPrincipalDistanceM || c_m > kMaxPrincipalDistanceM) {
    Reject(interior["c"], fmt::format("principal distance {} {} = {} m is outside 1 mm … 10 m; is "
                                      "units.length right?",
                                      interior["c"].Number(), units.length_symbol, c_m));
  }
  CollinearityModel::ParameterVector p{};
  p[CollinearityModel::kC] = c_m;
  p[CollinearityModel::kX0] = interior["x0"].ScaledNumber(u);
  p[CollinearityModel::kY0] = interior["y0"].ScaledNumber(u);

  const Field distortion =
      Section(root, "distortion", {"status", "k1", "k2", "k3", "p1", "p2", "b1", "b2"});
  calibration->distortion_status = ReadStatus(distortion);
  // Coefficients are per the file's length unit: K1 [m⁻²] = k1 [unit⁻²] · 10^(−2u), and so on.
  p[CollinearityModel::kK1] = distortion["k1"].ScaledNumber(-2 * u);
  p[CollinearityModel::kK2] = distortion["k2"].ScaledNumber(-4 * u);
  p[CollinearityModel::kK3] = distortion["k3"].ScaledNumber(-6 * u);
  p[CollinearityModel::kP1] = distortion["p1"].ScaledNumber(-u);
  p[CollinearityModel::kP2] = distortion["p2"].ScaledNumber(-u);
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
  units.length = ImagePlaneExponent(units_field["length"]);
  units.length_symbol = units_field["length"].String();
  if (!plate) units.pixel_pitch = ImagePlaneExponent(units_field["pixel_pitch"]);

  if (root["image_frame"].String() != "x-right-y-down") {
    Reject(root["image_frame"],
           "expected 'x-right-y-down' (convert y-up coordinates before writing the file)");
  }
  if (root.Has("lens")) {
    const Field lens = Section(root, "lens", {"f_number"});
    if (lens.Has("f_number")) calibration.f_number = Positive(lens["f_number"], "f-number", "");
  }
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

namespace {

// The power of ten of an image-plane unit the writer accepts; `what` names the option.
int WrittenExponent(LengthUnit unit, const char* what) {
  const std::optional<int> exponent = ImagePlaneExponent(unit);
  if (!exponent) {
    throw InvalidArgumentError(what, kImagePlaneUnits, fmt::format("'{}'", LengthUnitSymbol(unit)));
  }
  return *exponent;
}

// The kind and its section agree, so that the text is one the reader takes.
void CheckWritable(const CameraCalibration& calibration) {
  const bool plate = calibration.kind == CameraKind::kPlate;
  if (plate != calibration.plate.has_value() || plate == calibration.sensor.has_value()) {
    throw InvalidArgumentError(fmt::format(
        "camera calibration '{}' cannot be written: a {} camera needs its {} section and no {}",
        calibration.name, CameraKindName(calibration.kind), plate ? "plate" : "sensor",
        plate ? "sensor" : "plate"));
  }
}

// Writes metres (or a per-length coefficient) as the file's number: `value` · 10^−power, exact.
std::string InUnit(double value, int power_of_ten) {
  return io::FormatScaledNumber(value, power_of_ten);
}

void WriteSize(io::YamlWriter& out, const char* key, double width_m, double height_m, int u) {
  out.Key(key).BeginMap(io::YamlWriter::Style::kFlow);
  out.Key("width").Value(InUnit(width_m, u)).Key("height").Value(InUnit(height_m, u));
  out.EndMap();
}

}  // namespace

std::string CameraCalibrationYaml(const CameraCalibration& calibration,
                                  const CameraFileUnits& units) {
  CheckWritable(calibration);
  const int u = WrittenExponent(units.length, "units.length");
  using M = CollinearityModel;
  const M::ParameterVector& p = calibration.model.parameters();
  const bool plate = calibration.kind == CameraKind::kPlate;

  io::YamlWriter out;
  out.BeginMap();
  out.Key("format").Value("rtcal-camera");
  out.Key("version").Value(1);
  out.Key("name").Value(calibration.name);
  if (!calibration.description.empty()) out.Key("description").Value(calibration.description);
  out.Key("kind").Value(CameraKindName(calibration.kind));
  out.Key("units").BeginMap();
  out.Key("length").Value(LengthUnitSymbol(units.length));
  int pitch_exponent = 0;
  if (!plate) {
    pitch_exponent = WrittenExponent(units.pixel_pitch, "units.pixel_pitch");
    out.Key("pixel_pitch").Value(LengthUnitSymbol(units.pixel_pitch));
  }
  out.EndMap();
  out.Key("image_frame").Value("x-right-y-down");
  if (calibration.f_number != 0.0) {
    out.Key("lens").BeginMap().Key("f_number").Value(calibration.f_number).EndMap();
  }
  out.Key("interior").BeginMap();
  out.Key("status").Value(ValueStatusName(calibration.interior_status));
  out.Key("c").Value(InUnit(p[M::kC], u));
  out.Key("x0").Value(InUnit(p[M::kX0], u));
  out.Key("y0").Value(InUnit(p[M::kY0], u));
  out.EndMap();
  // Per the file's unit: k1 [unit⁻²] = K1 [m⁻²] · 10^(2u), as the reader has it.
  out.Key("distortion").BeginMap();
  out.Key("status").Value(ValueStatusName(calibration.distortion_status));
  out.Key("k1").Value(InUnit(p[M::kK1], -2 * u));
  out.Key("k2").Value(InUnit(p[M::kK2], -4 * u));
  out.Key("k3").Value(InUnit(p[M::kK3], -6 * u));
  out.Key("p1").Value(InUnit(p[M::kP1], -u));
  out.Key("p2").Value(InUnit(p[M::kP2], -u));
  out.Key("b1").Value(p[M::kB1]);
  out.Key("b2").Value(p[M::kB2]);
  out.EndMap();
  if (plate) {
    const PlateFormat& format = *calibration.plate;
    out.Key("plate").BeginMap();
    WriteSize(out, "size", format.plate_width_m, format.plate_height_m, u);
    WriteSize(out, "format", format.format_width_m, format.format_height_m, u);
    out.Key("fiducial_tolerance").Value(InUnit(format.fiducial_tolerance_m, u));
    out.Key("fiducials").BeginMap();
    out.Key("status").Value(ValueStatusName(format.fiducials_status));
    out.Key("marks").BeginList();
    for (const Fiducial& mark : format.fiducials) {
      out.BeginMap(io::YamlWriter::Style::kFlow).Key("id").Value(mark.id);
      out.Key("x").Value(InUnit(mark.point_in_image.x(), u));
      out.Key("y").Value(InUnit(mark.point_in_image.y(), u));
      out.EndMap();
    }
    out.EndList().EndMap().EndMap();
  } else {
    const DigitalSensor& sensor = *calibration.sensor;
    out.Key("sensor").BeginMap();
    out.Key("width_px").Value(sensor.width_px()).Key("height_px").Value(sensor.height_px());
    out.Key("pixel_pitch").BeginMap(io::YamlWriter::Style::kFlow);
    out.Key("x").Value(InUnit(sensor.pitch_x_m(), pitch_exponent));
    out.Key("y").Value(InUnit(sensor.pitch_y_m(), pitch_exponent));
    out.EndMap().EndMap();
  }
  out.EndMap();

  const std::string text = fmt::format(
      "# Camera calibration written by rtcal {}; schema: "
      "include/rtcal/camera/camera_calibration.h.\n"
      "# Every number is the shortest decimal that reads back as exactly the value.\n{}\n",
      VersionString(), out.str());
  // Read back before it is written: a calibration the reader would refuse (a principal distance
  // outside 1 mm … 10 m, one fiducial) is the caller's argument, not a file to find later.
  try {
    ParseCameraCalibration(text, calibration.name);
  } catch (const InputError& e) {
    throw InvalidArgumentError(
        fmt::format("camera calibration '{}' cannot be written as an rtcal-camera file: {} "
                    "(field {})",
                    calibration.name, e.problem(), e.location().field));
  }
  return text;
}

void WriteCameraCalibration(const CameraCalibration& calibration, const std::filesystem::path& path,
                            const CameraFileUnits& units) {
  WriteFileAtomically(path, CameraCalibrationYaml(calibration, units));
}

}  // namespace rtcal::camera
