// The project schema's photograph entries: what ReadProject accepts and the errors it gives.

#include "photo_project.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/core/error.h"
#include "rtcal/io/project.h"

#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

namespace fs = std::filesystem;

class PhotoProject : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per process: ctest runs this suite's tests side by side.
    dir_ =
        fs::temp_directory_path() / ("rtcal_targets_photo_project_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    testing::WriteCameraFile(dir_ / "cam.yaml", "cam", testing::TestModel(), testing::TestSensor());
    std::ofstream(dir_ / "field.yaml")
        << "rtcal_targets: 1\nname: f\ntag_size: {value: 30, unit: mm}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& images, bool targets = true) {
    std::ofstream(dir_ / "p.yaml") << "rtcal_project: 1\nname: p\n"
                                   << (targets ? "targets: field.yaml\n" : "")
                                   << "cameras:\n  - {id: c, calibration: cam.yaml}\nimages:\n"
                                   << images;
    return dir_ / "p.yaml";
  }
  void ExpectError(const fs::path& project, const std::string& fragment,
                   const fs::path& file = {}) {
    try {
      io::ReadProject(project);
      FAIL() << "no error: " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_EQ(e.location().file, (file.empty() ? project : file).string());
    }
  }
  fs::path dir_;
};

TEST_F(PhotoProject, ReadsPhotographsAndWritesThemBack) {
  const io::Project p = io::ReadProject(
      Write("  - {id: a, camera: c, image: photos/a.tif}\n"
            "  - {id: b, camera: c, image: photos/b.tif, sigma: {value: 0.05, unit: px}}\n"));
  ASSERT_TRUE(p.targets.has_value());
  EXPECT_EQ(p.targets_path, dir_ / "field.yaml");
  EXPECT_EQ(p.images[0].image_path, dir_ / "photos" / "a.tif");
  EXPECT_EQ(p.images[0].sigma, 0.0);  // each point's own
  EXPECT_EQ(p.images[1].sigma, 0.05);
  EXPECT_TRUE(p.images[0].points.empty());
  io::WriteProject(p, dir_ / "copy" / "p.yaml");
  const io::Project q = io::ReadProject(dir_ / "copy" / "p.yaml");
  EXPECT_EQ(q.images[1].image_path, p.images[1].image_path);
  EXPECT_EQ(q.images[1].sigma, 0.05);
  EXPECT_EQ(q.targets_path, p.targets_path);
}

TEST_F(PhotoProject, ErrorsNameTheField) {
  ExpectError(Write("  - {id: a, camera: c, image: a.tif, measurements: a.csv}\n"),
              "images[0].image and measurements exclude each other");
  ExpectError(Write("  - {id: a, camera: c, image: a.tif}\n", false),
              "images[0].image needs the project's targets");
  ExpectError(Write("  - {id: a, camera: c, image: a.tif, sigma: {value: 1, unit: mm}}\n"),
              "images[0].sigma.unit must be px");
  std::ofstream(dir_ / "field.yaml") << "rtcal_targets: 1\nname: f\n";
  ExpectError(Write("  - {id: a, camera: c, image: a.tif}\n"),
              "missing the required field 'tag_size'", dir_ / "field.yaml");
}

}  // namespace
}  // namespace rtcal::targets
