#include "rtcal/camera/camera_calibration.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "camera_cases.h"

namespace rtcal::camera {
namespace {

using ::testing::HasSubstr;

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

}  // namespace
}  // namespace rtcal::camera
