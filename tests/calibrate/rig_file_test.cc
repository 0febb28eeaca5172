// Rig files: written and read back, and the refusals.

#include "rtcal/io/rig_file.h"

#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/error.h"
#include "rtcal/io/project.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::io {
namespace {

Rig ExampleRig(bool in_squares) {
  Rig rig;
  rig.source = "/data/rigs/stereo.yaml";
  rig.name = "stereo";
  rig.reference = "left";
  rig.in_squares = in_squares;
  rig.unit = LengthUnit::kMillimetres;
  rig.cameras.push_back({"left", "left.yaml", Rigid3d{}, {}});
  RigCamera right{"right", "../cams/right.yaml", {}, {}};
  right.cam_from_ref.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.0123, Eigen::Vector3d(0.3, -0.9, 0.1).normalized()));
  right.cam_from_ref.translation = {-0.1234567, 0.0021, -0.0003};
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  right.covariance = 1e-8 * a * a.transpose();
  rig.cameras.push_back(right);
  return rig;
}

TEST(RigFile, RoundTripsInMillimetresAndInSquares) {
  for (bool squares : {false, true}) {
    const Rig rig = ExampleRig(squares);
    const std::string text = RigFileYaml(rig);
    const Rig back = ParseRigFile(text, rig.source);
    EXPECT_EQ(back.name, rig.name);
    EXPECT_EQ(back.reference, "left");
    EXPECT_EQ(back.in_squares, squares);
    ASSERT_EQ(back.cameras.size(), 2u);
    EXPECT_EQ(back.cameras[1].calibration, "../cams/right.yaml");
    EXPECT_EQ(back.CalibrationPath(1), "/data/rigs/../cams/right.yaml");
    const RigCamera& a = rig.cameras[1];
    const RigCamera& b = back.cameras[1];
    // Rotation vectors and millimetres are exact in decimal only to rounding: a few ulps.
    EXPECT_LT(a.cam_from_ref.rotation.angularDistance(b.cam_from_ref.rotation), 1e-15);
    EXPECT_LT((a.cam_from_ref.translation - b.cam_from_ref.translation).norm(), 1e-16);
    EXPECT_LT((a.covariance - b.covariance).cwiseAbs().maxCoeff(), 1e-22);
    EXPECT_EQ(back.cameras[0].covariance, (Eigen::Matrix<double, 6, 6>::Zero()));
    EXPECT_NE(text.find(squares ? "length: squares" : "length: mm"), std::string::npos) << text;
  }
}

TEST(RigFile, RefusesAMissingReferenceAndRepeatedIds) {
  Rig rig = ExampleRig(false);
  rig.reference = "middle";
  EXPECT_THROW(RigFileYaml(rig), InvalidArgumentError);
  rig = ExampleRig(false);
  rig.cameras[1].id = "left";
  EXPECT_THROW(RigFileYaml(rig), InvalidArgumentError);
  std::string text = RigFileYaml(ExampleRig(false));
  text.replace(text.find("frames: right-handed"), 20, "frames: left-handed");
  try {
    ParseRigFile(text, "rig.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "frames");
  }
  text = RigFileYaml(ExampleRig(false));
  text.replace(text.find("reference: left"), 15, "reference: mid");
  EXPECT_THROW(ParseRigFile(text, "rig.yaml"), InputError);
}

// A project's camera list takes a camera from a rig file: its calibration is the rig's file.
TEST(RigFile, ProjectCamerasComeFromARig) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("rtcal-rig-project-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "rig");
  camera::CameraCalibration c;
  c.kind = camera::CameraKind::kDigital;
  c.model = camera::CollinearityModel::Ideal(2.7e-3);
  c.sensor = camera::DigitalSensor(640, 480, 5e-6, 5e-6);
  for (const char* id : {"left", "right"}) {
    c.name = id;
    camera::WriteCameraCalibration(c, dir / "rig" / (std::string(id) + ".yaml"));
  }
  Rig rig = ExampleRig(true);
  rig.cameras[1].calibration = "right.yaml";
  std::ofstream(dir / "rig" / "rig.yaml") << RigFileYaml(rig);
  const auto cameras = ReadCameraList(
      Field::Parse("- {id: a, rig: rig/rig.yaml, rig_camera: right, self_calibration: [c]}\n"
                   "- {id: left, rig: rig/rig.yaml}\n",
                   "project"),
      dir);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].calibration.name, "right");
  ASSERT_TRUE(cameras[0].rig);
  EXPECT_EQ(cameras[0].rig->camera.id, "right");
  EXPECT_EQ(cameras[0].rig->reference, "left");
  EXPECT_EQ(cameras[0].rig->path, dir / "rig/rig.yaml");
  EXPECT_LT(cameras[0].rig->camera.cam_from_ref.translation.x(), 0.0);
  EXPECT_EQ(cameras[1].calibration.name, "left");
  EXPECT_THROW(ReadCameraList(Field::Parse("- {id: x, rig: rig/rig.yaml}\n", "project"), dir),
               InputError);
  EXPECT_THROW(ReadCameraList(Field::Parse("- {id: left, rig: rig/rig.yaml, calibration: "
                                           "rig/left.yaml}\n",
                                           "project"),
                              dir),
               InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rtcal::io
