#include "rtcal/camera/camera_calibration.h"

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "camera_cases.h"

namespace rtcal::camera {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string CameraFile(const std::string& name) {
  return std::string(RTCAL_SOURCE_DIR) + "/calib/cameras/" + name;
}

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// Full angle of view across `size_m` at principal distance `c_m`.
double CoverageDeg(double size_m, double c_m) {
  return 2.0 * std::atan(0.5 * size_m / c_m) / kDegree;
}

TEST(CameraCalibration, WildP30IsThePhototheodoliteOf1959) {
  const CameraCalibration p30 = LoadCameraCalibration(CameraFile("wild-p30.yaml"));
  EXPECT_EQ(p30.kind, CameraKind::kPlate);
  EXPECT_EQ(p30.name, "wild-p30");
  // The figures of the paper: 165 mm, f/12, 150 × 100 mm plates, about 45° × 30°, no distortion.
  EXPECT_DOUBLE_EQ(p30.model.c_m(), 165 * kMillimetre);
  EXPECT_EQ(p30.f_number, 12.0);
  ASSERT_TRUE(p30.plate.has_value());
  EXPECT_FALSE(p30.sensor.has_value());
  EXPECT_DOUBLE_EQ(p30.plate->plate_width_m, 150 * kMillimetre);
  EXPECT_DOUBLE_EQ(p30.plate->plate_height_m, 100 * kMillimetre);
  EXPECT_NEAR(CoverageDeg(p30.format_size_m().x(), p30.model.c_m()), 45.0, 0.5);
  EXPECT_NEAR(CoverageDeg(p30.format_size_m().y(), p30.model.c_m()), 30.0, 0.5);
  for (int i = CollinearityModel::kK1; i < CollinearityModel::kNumParameters; ++i) {
    EXPECT_EQ(p30.model.parameters()[i], 0.0) << i;
  }
  // Nothing of it is calibrated; the file says so.
  EXPECT_EQ(p30.interior_status, ValueStatus::kNominal);
  EXPECT_EQ(p30.distortion_status, ValueStatus::kNominal);
  EXPECT_EQ(p30.plate->fiducials_status, ValueStatus::kNominal);
  EXPECT_GE(p30.plate->fiducials.size(), 4u);
  EXPECT_GT(p30.plate->fiducial_tolerance_m, 0.0);
}

TEST(CameraCalibration, FullFrameWideAngleHasARealisticDistortion) {
  const CameraCalibration ff = LoadCameraCalibration(CameraFile("fullframe-24mm.yaml"));
  EXPECT_EQ(ff.kind, CameraKind::kDigital);
  ASSERT_TRUE(ff.sensor.has_value());
  EXPECT_NEAR(ff.sensor->width_m(), 36 * kMillimetre, 0.5 * kMillimetre);  // full frame
  EXPECT_NEAR(ff.sensor->height_m(), 24 * kMillimetre, 0.5 * kMillimetre);
  // Wide angle: over 70° across the long side, a larger format than the P-30's 45°.
  EXPECT_GT(CoverageDeg(ff.format_size_m().x(), ff.model.c_m()), 70.0);
  // Distortion at the image corner: tens of pixels, as a real 24 mm lens has, yet invertible.
  const Eigen::Vector2d corner_px(ff.sensor->width_px() - 1, ff.sensor->height_px() - 1);
  const Eigen::Vector2d corner = ff.sensor->ImageFromPixel(corner_px);
  const RayResult ray = ff.model.CamFromImage(corner);
  ASSERT_TRUE(ray.ok());
  const Eigen::Vector2d ideal =
      ff.model.principal_point_m() + ff.model.c_m() * ray.ray_in_cam.head<2>();
  const double distortion_px = (corner - ideal).norm() / ff.sensor->pitch_x_m();
  EXPECT_GT(distortion_px, 10.0);
  EXPECT_LT(distortion_px, 300.0);
}

TEST(CameraCalibration, EveryBundledFileLoads) {
  const auto files = testing::CalibrationFiles();
  EXPECT_GE(files.size(), 2u);
  for (const std::string& file : files) {
    EXPECT_NO_THROW(LoadCameraCalibration(file)) << file;
  }
}

TEST(CameraCalibration, ConvertsTheFileUnitsToSi) {
  // The same camera written in micrometres must load to the same SI values.
  std::string text = ReadText(CameraFile("fullframe-24mm.yaml"));
  const CameraCalibration mm = ParseCameraCalibration(text, "mm");
  auto replace = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("length: mm", "length: um");
  replace("c: 24.35 ", "c: 24350 ");
  replace("x0: 0.082", "x0: 82");
  replace("y0: -0.051", "y0: -51");
  replace("k1: -4.0e-5 ", "k1: -4.0e-11 ");
  replace("k2: 6.0e-8 ", "k2: 6.0e-20 ");
  replace("k3: -6.0e-11 ", "k3: -6.0e-29 ");
  replace("p1: 2.1e-6 ", "p1: 2.1e-9 ");
  replace("p2: -1.4e-6 ", "p2: -1.4e-9 ");
  const CameraCalibration um = ParseCameraCalibration(text, "um");
  for (int i = 0; i < CollinearityModel::kNumParameters; ++i) {
    EXPECT_NEAR(um.model.parameters()[i], mm.model.parameters()[i],
                1e-12 * std::abs(mm.model.parameters()[i]))
        << i;
  }
}

// One corruption of the Wild P-30 file and the error it must give.
struct BadFile {
  const char* name;
  const char* replace;       // text of the good file …
  const char* with;          // … replaced by this
  const char* field;         // InputLocation::field expected
  const char* message;       // a part of the message expected
  bool line_of_replacement;  // the reported line is the replaced text's (else only > 0)
};

std::string BadFileName(const ::testing::TestParamInfo<BadFile>& param_info) {
  return param_info.param.name;
}

// gtest names a parameter by its bytes (pointer values among them) unless told.
void PrintTo(const BadFile& file, std::ostream* os) { *os << file.name; }

class BadCalibrationFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadCalibrationFile, GivesTheDocumentedInputError) {
  const BadFile& bad = GetParam();
  std::string text = ReadText(CameraFile("wild-p30.yaml"));
  const auto at = text.find(bad.replace);
  ASSERT_NE(at, std::string::npos) << bad.replace;
  text.replace(at, std::string(bad.replace).size(), bad.with);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  try {
    ParseCameraCalibration(text, "calib/cameras/bad.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, "calib/cameras/bad.yaml");
    EXPECT_EQ(e.location().field, bad.field);
    EXPECT_THAT(e.what(), HasSubstr(bad.message));
    if (bad.line_of_replacement) {
      EXPECT_EQ(e.location().line, line) << e.what();
    } else {
      EXPECT_GT(e.location().line, 0) << e.what();
    }
    EXPECT_THAT(e.what(), HasSubstr("calib/cameras/bad.yaml: line "));
  }
}

INSTANTIATE_TEST_SUITE_P(
    WildP30, BadCalibrationFile,
    ::testing::Values(
        BadFile{"missing_c", "  c: 165.0\n", "", "interior.c", "is missing the required field 'c'",
                false},
        BadFile{"negative_c", "c: 165.0", "c: -165", "interior.c",
                "principal distance must be > 0, got -165 mm", true},
        BadFile{"c_not_a_number", "c: 165.0", "c: abc", "interior.c", "must be a number, got 'abc'",
                true},
        BadFile{"c_infinite", "c: 165.0", "c: .inf", "interior.c", "must be finite", true},
        BadFile{"unknown_unit", "length: mm", "length: furlong", "units.length",
                "must be a length unit for the image plane: m, mm or um, got 'furlong'", true},
        BadFile{"feet_on_a_plate", "length: mm", "length: ft", "units.length",
                "m, mm or um, got 'ft'", true},
        BadFile{"metres_for_millimetres", "length: mm", "length: m", "interior.c",
                "is outside 1 mm … 10 m; is units.length right?", false},
        BadFile{"missing_units", "units:\n  length: mm\n", "", "units",
                "is missing the required field 'units'", false},
        BadFile{"one_fiducial",
                "      - {id: \"right\", x: 68.0, y: 0.0}\n"
                "      - {id: \"top\", x: 0.0, y: -44.0}\n"
                "      - {id: \"bottom\", x: 0.0, y: 44.0}\n",
                "", "plate.fiducials.marks", "needs at least 2 fiducial marks, got 1", false},
        BadFile{"duplicate_fiducial", "id: \"right\"", "id: \"left\"",
                "plate.fiducials.marks[1].id", "fiducial id 'left' appears twice", true},
        BadFile{"fiducial_off_the_plate", "x: 68.0", "x: 80.0", "plate.fiducials.marks[1]",
                "outside the plate", true},
        BadFile{"negative_tolerance", "fiducial_tolerance: 0.015", "fiducial_tolerance: -0.015",
                "plate.fiducial_tolerance", "fiducial tolerance must be > 0", true},
        BadFile{"unknown_status", "status: nominal           #", "status: guessed #",
                "distortion.status", "must be one of nominal, calibrated, got 'guessed'", true},
        BadFile{"misspelt_key", "  k3: 0.0", "  kk3: 0.0", "distortion.kk3",
                "distortion.kk3 is not a known field", true},
        BadFile{"y_up_frame", "image_frame: x-right-y-down", "image_frame: x-right-y-up",
                "image_frame", "expected 'x-right-y-down'", true},
        BadFile{"wrong_format", "format: rtcal-camera", "format: colmap", "format",
                "expected 'rtcal-camera'", true},
        BadFile{"sensor_on_a_plate_camera",
                "image_frame:", "sensor: {width_px: 10, height_px: 10}\nimage_frame:", "sensor",
                "a plate camera has no 'sensor' section", true},
        BadFile{"affinity_out_of_domain", "b1: 0.0", "b1: -2.0", "distortion",
                "affinity b1 must be > -1", false},
        BadFile{"not_yaml", "  c: 165.0", "  c: [165.0", "", "YAML syntax error", false},
        // A key given twice was once read as its first value and the second dropped silently.
        BadFile{"duplicate_key", "  c: 165.0\n", "  c: 150.0\n  c: 165.0\n", "interior.c",
                "interior.c is given twice", false}),
    BadFileName);

TEST(CameraCalibration, AMissingFileNamesTheFile) {
  try {
    LoadCameraCalibration("/nonexistent/camera.yaml");
    FAIL() << "loaded a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, "/nonexistent/camera.yaml");
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(CameraCalibration, GarbageNeverCrashes) {
  // Every prefix of a valid file is either valid or an InputError; nothing else escapes.
  const std::string text = ReadText(CameraFile("fullframe-24mm.yaml"));
  for (std::size_t length = 0; length < text.size(); length += 7) {
    try {
      ParseCameraCalibration(text.substr(0, length), "prefix.yaml");
    } catch (const InputError&) {
    }
  }
  for (const char* junk : {"", "[]", "42", "{format: rtcal-camera, version: [1]}", "\t\t: :"}) {
    EXPECT_THROW(ParseCameraCalibration(junk, "junk.yaml"), InputError) << junk;
  }
}

// --- Writing ------------------------------------------------------------------------------------

namespace fs = std::filesystem;

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// Every field of the schema, doubles compared bit for bit (`source` is not part of the file).
void ExpectSameCalibration(const CameraCalibration& a, const CameraCalibration& b,
                           const std::string& context) {
  SCOPED_TRACE(context);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(Bits(a.f_number), Bits(b.f_number));
  EXPECT_EQ(a.interior_status, b.interior_status);
  EXPECT_EQ(a.distortion_status, b.distortion_status);
  for (int k = 0; k < CollinearityModel::kNumParameters; ++k) {
    EXPECT_EQ(Bits(a.model.parameters()[k]), Bits(b.model.parameters()[k]))
        << CollinearityModel::ParameterName(static_cast<CollinearityModel::Parameter>(k)) << ": "
        << a.model.parameters()[k] << " vs " << b.model.parameters()[k];
  }
  ASSERT_EQ(a.plate.has_value(), b.plate.has_value());
  if (a.plate) {
    const PlateFormat& p = *a.plate;
    const PlateFormat& q = *b.plate;
    EXPECT_EQ(Bits(p.plate_width_m), Bits(q.plate_width_m));
    EXPECT_EQ(Bits(p.plate_height_m), Bits(q.plate_height_m));
    EXPECT_EQ(Bits(p.format_width_m), Bits(q.format_width_m));
    EXPECT_EQ(Bits(p.format_height_m), Bits(q.format_height_m));
    EXPECT_EQ(Bits(p.fiducial_tolerance_m), Bits(q.fiducial_tolerance_m));
    EXPECT_EQ(p.fiducials_status, q.fiducials_status);
    ASSERT_EQ(p.fiducials.size(), q.fiducials.size());
    for (size_t i = 0; i < p.fiducials.size(); ++i) {
      EXPECT_EQ(p.fiducials[i].id, q.fiducials[i].id);
      EXPECT_EQ(Bits(p.fiducials[i].point_in_image.x()), Bits(q.fiducials[i].point_in_image.x()));
      EXPECT_EQ(Bits(p.fiducials[i].point_in_image.y()), Bits(q.fiducials[i].point_in_image.y()));
    }
  }
  ASSERT_EQ(a.sensor.has_value(), b.sensor.has_value());
  if (a.sensor) {
    EXPECT_EQ(a.sensor->width_px(), b.sensor->width_px());
    EXPECT_EQ(a.sensor->height_px(), b.sensor->height_px());
    EXPECT_EQ(Bits(a.sensor->pitch_x_m()), Bits(b.sensor->pitch_x_m()));
    EXPECT_EQ(Bits(a.sensor->pitch_y_m()), Bits(b.sensor->pitch_y_m()));
  }
}

const std::vector<CameraFileUnits>& EveryUnitChoice() {
  static const std::vector<CameraFileUnits> choices = {
      {},  // mm and um, the default
      {LengthUnit::kMetres, LengthUnit::kMetres},
      {LengthUnit::kMicrometres, LengthUnit::kMillimetres},
  };
  return choices;
}

std::string UnitsName(const CameraFileUnits& units) {
  return std::string(LengthUnitSymbol(units.length)) + "/" + LengthUnitSymbol(units.pixel_pitch);
}

TEST(CameraCalibrationWriter, EveryBundledCameraReadsBackBitForBitInEveryUnit) {
  for (const std::string& file : testing::CalibrationFiles()) {
    const CameraCalibration original = LoadCameraCalibration(file);
    for (const CameraFileUnits& units : EveryUnitChoice()) {
      const std::string text = CameraCalibrationYaml(original, units);
      ExpectSameCalibration(original, ParseCameraCalibration(text, "written"),
                            file + " in " + UnitsName(units) + ":\n" + text);
    }
  }
}

TEST(CameraCalibrationWriter, TheDefaultIsMillimetresAndMicrometres) {
  const std::string text =
      CameraCalibrationYaml(LoadCameraCalibration(CameraFile("fullframe-24mm.yaml")));
  EXPECT_THAT(text, HasSubstr("length: mm"));
  EXPECT_THAT(text, HasSubstr("pixel_pitch: um"));
  // The file's own numbers come back as written: the shortest decimals of the same values.
  EXPECT_THAT(text, HasSubstr("c: 24.35\n"));
  EXPECT_THAT(text, HasSubstr("k1: -4e-5\n"));
  EXPECT_THAT(text, HasSubstr("{x: 4.35, y: 4.35}"));
  EXPECT_EQ(text.rfind("# ", 0), 0u) << "starts with the comment naming the writer";
}

// The millimetre terms reports print are the camera file's own numbers: the bundled full-frame
// camera's file (in mm) read into SI and taken back by MillimetreScale.
TEST(CollinearityModelUnits, MillimetreTermsAreTheCameraFilesNumbers) {
  using Model = CollinearityModel;
  const Model::ParameterVector p =
      LoadCameraCalibration(CameraFile("fullframe-24mm.yaml")).model.parameters();
  const std::pair<Model::Parameter, double> in_file[] = {
      {Model::kC, 24.35},    {Model::kX0, 0.082},   {Model::kY0, -0.051},
      {Model::kK1, -4.0e-5}, {Model::kK2, 6.0e-8},  {Model::kK3, -6.0e-11},
      {Model::kP1, 2.1e-6},  {Model::kP2, -1.4e-6}, {Model::kB1, -2.0e-5}};
  for (const auto& [parameter, value] : in_file) {
    EXPECT_NEAR(p[parameter] * Model::MillimetreScale(parameter), value, 1e-14 * std::abs(value))
        << Model::ParameterName(parameter);
  }
  EXPECT_STREQ(Model::MillimetreUnit(Model::kC), "mm");
  EXPECT_STREQ(Model::MillimetreUnit(Model::kK3), "mm⁻⁶");
  EXPECT_STREQ(Model::MillimetreUnit(Model::kP2), "mm⁻¹");
  EXPECT_STREQ(Model::MillimetreUnit(Model::kB2), "1");
}

// A log-uniform magnitude in [10^low, 10^high] with a random sign; now and then an exact zero,
// a negative zero, or a value from the other end of the range.
double RandomValue(std::mt19937_64& random, double low, double high, bool signed_value = true) {
  std::uniform_real_distribution<double> exponent(low, high);
  std::uniform_int_distribution<int> pick(0, 19);
  const int choice = pick(random);
  if (signed_value && choice == 0) return 0.0;
  if (signed_value && choice == 1) return -0.0;
  const double value = std::pow(10.0, exponent(random));
  return signed_value && choice % 2 == 0 ? -value : value;
}

CameraCalibration RandomCalibration(std::mt19937_64& random, int trial) {
  CameraCalibration calibration;
  calibration.name = fmt::format("random-{}", trial);
  const char* names[] = {"", "true", "1", "null", "a: b # c", "ünïcode \"quoted\"\nsecond line"};
  calibration.description = names[trial % 6];
  std::bernoulli_distribution coin(0.5);
  calibration.kind = coin(random) ? CameraKind::kPlate : CameraKind::kDigital;
  calibration.f_number = coin(random) ? 0.0 : RandomValue(random, -0.5, 1.5, false);
  auto status = [&] { return coin(random) ? ValueStatus::kNominal : ValueStatus::kCalibrated; };
  calibration.interior_status = status();
  calibration.distortion_status = status();
  CollinearityModel::ParameterVector p{};
  p[CollinearityModel::kC] = RandomValue(random, -2.99, 0.99, false);
  p[CollinearityModel::kX0] = RandomValue(random, -9.0, -1.0);
  p[CollinearityModel::kY0] = RandomValue(random, -9.0, -1.0);
  p[CollinearityModel::kK1] = RandomValue(random, -6.0, 6.0);
  p[CollinearityModel::kK2] = RandomValue(random, -3.0, 12.0);
  p[CollinearityModel::kK3] = RandomValue(random, 0.0, 18.0);
  p[CollinearityModel::kP1] = RandomValue(random, -8.0, 2.0);
  p[CollinearityModel::kP2] = RandomValue(random, -8.0, 2.0);
  p[CollinearityModel::kB1] = RandomValue(random, -9.0, -0.5);
  p[CollinearityModel::kB2] = RandomValue(random, -9.0, -0.5);
  calibration.model = CollinearityModel(p);
  if (calibration.kind == CameraKind::kPlate) {
    PlateFormat plate;
    plate.plate_width_m = RandomValue(random, -2.0, 0.0, false);
    plate.plate_height_m = RandomValue(random, -2.0, 0.0, false);
    std::uniform_real_distribution<double> fraction(0.1, 1.0);
    plate.format_width_m = plate.plate_width_m * fraction(random);
    plate.format_height_m = plate.plate_height_m * fraction(random);
    plate.fiducial_tolerance_m = RandomValue(random, -7.0, -3.0, false);
    plate.fiducials_status = status();
    std::uniform_real_distribution<double> across(-0.5, 0.5);
    for (int i = 0; i < 2 + trial % 5; ++i) {
      plate.fiducials.push_back(
          {i == 1 ? "1" : fmt::format("mark {}: #{}", i, trial),
           {across(random) * plate.plate_width_m, across(random) * plate.plate_height_m}});
    }
    calibration.plate = plate;
  } else {
    std::uniform_int_distribution<int> pixels(1, 20000);
    calibration.sensor =
        DigitalSensor(pixels(random), pixels(random), RandomValue(random, -7.0, -4.0, false),
                      RandomValue(random, -7.0, -4.0, false));
  }
  return calibration;
}

TEST(CameraCalibrationWriter, RandomCalibrationsReadBackBitForBitInEveryUnit) {
  std::mt19937_64 random(20240523);
  for (int trial = 0; trial < 400; ++trial) {
    const CameraCalibration original = RandomCalibration(random, trial);
    for (const CameraFileUnits& units : EveryUnitChoice()) {
      const std::string text = CameraCalibrationYaml(original, units);
      ExpectSameCalibration(original, ParseCameraCalibration(text, "written"),
                            fmt::format("trial {} in {}:\n{}", trial, UnitsName(units), text));
      if (::testing::Test::HasFailure()) return;
    }
  }
}

class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& name)
      : path_(fs::temp_directory_path() / ("rtcal_camera_writer_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDirectory() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  size_t Entries() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

TEST(CameraCalibrationWriter, WritesAFileThatLoadsBack) {
  const ScratchDirectory scratch("loads_back");
  const CameraCalibration p30 = LoadCameraCalibration(CameraFile("wild-p30.yaml"));
  const fs::path path = scratch.path() / "p30.yaml";
  WriteCameraCalibration(p30, path, {LengthUnit::kMicrometres});
  const CameraCalibration back = LoadCameraCalibration(path.string());
  ExpectSameCalibration(p30, back, path.string());
  EXPECT_EQ(back.source, path.string());
  EXPECT_THAT(ReadText(path.string()), HasSubstr("c: 165000\n"));
}

TEST(CameraCalibrationWriter, AFailedWriteLeavesTheEarlierFileIntact) {
  const ScratchDirectory scratch("failed_write");
  const fs::path path = scratch.path() / "camera.yaml";
  const std::string earlier = "earlier: content\n";
  { std::ofstream(path) << earlier; }
  const CameraCalibration ff = LoadCameraCalibration(CameraFile("fullframe-24mm.yaml"));

  // Refused before anything is written: a unit the schema has no place for, a digital camera
  // without its sensor, a principal distance the reader would take for a unit mistake.
  EXPECT_THROW(WriteCameraCalibration(ff, path, {LengthUnit::kFeet}), InvalidArgumentError);
  CameraCalibration no_sensor = ff;
  no_sensor.sensor.reset();
  EXPECT_THROW(WriteCameraCalibration(no_sensor, path), InvalidArgumentError);
  CameraCalibration pinhole = ff;
  pinhole.model = CollinearityModel::Ideal(0.5e-3);
  try {
    WriteCameraCalibration(pinhole, path);
    ADD_FAILURE() << "wrote a 0.5 mm principal distance";
  } catch (const InvalidArgumentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("interior.c"));
  }
  EXPECT_EQ(ReadText(path.string()), earlier);

  // The operating system refuses the write part way: a file-size limit below the file's size
  // (SIGXFSZ ignored, so that write(2) fails with EFBIG instead of the process being killed).
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit previous_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &previous_limit), 0);
  rlimit small = previous_limit;
  small.rlim_cur = 64;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  EXPECT_THROW(WriteCameraCalibration(ff, path), OutputError);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &previous_limit), 0);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(ReadText(path.string()), earlier);
  EXPECT_EQ(scratch.Entries(), 1u) << "no temporary file left beside it";

  // And with the limit lifted the same call replaces it.
  WriteCameraCalibration(ff, path);
  ExpectSameCalibration(ff, LoadCameraCalibration(path.string()), path.string());
}

TEST(CameraCalibration, EveryUnitReadsTheSameDouble) {
  // Read by shifting the decimal exponent, 24.35 mm and 24350 um are the same double: the one
  // nearest 0.02435 m, as the compiler rounds the literal.
  std::string text = ReadText(CameraFile("fullframe-24mm.yaml"));
  const CameraCalibration mm = ParseCameraCalibration(text, "mm");
  EXPECT_EQ(mm.model.c_m(), 0.02435);
  EXPECT_EQ(mm.model.parameters()[CollinearityModel::kK1], -40.0);  // -4e-5 mm⁻² = -40 m⁻²
  EXPECT_EQ(mm.sensor->pitch_x_m(), 4.35e-6);
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{{"length: mm", "length: um"},
                                                        {"c: 24.35 ", "c: 24350 "},
                                                        {"k1: -4.0e-5 ", "k1: -4.0e-11 "}}) {
    text.replace(text.find(from), from.size(), to);
  }
  const CameraCalibration um = ParseCameraCalibration(text, "um");
  EXPECT_EQ(Bits(um.model.c_m()), Bits(mm.model.c_m()));
  EXPECT_EQ(Bits(um.model.parameters()[CollinearityModel::kK1]),
            Bits(mm.model.parameters()[CollinearityModel::kK1]));
}

TEST(CameraCalibration, TheLensIsOptional) {
  std::string text = ReadText(CameraFile("wild-p30.yaml"));
  const std::string lens = "lens:\n  f_number: 12\n";
  text.replace(text.find(lens), lens.size(), "");
  const CameraCalibration p30 = ParseCameraCalibration(text, "no lens");
  EXPECT_EQ(p30.f_number, 0.0);
  EXPECT_THAT(CameraCalibrationYaml(p30), Not(HasSubstr("lens")));
}

}  // namespace
}  // namespace rtcal::camera
