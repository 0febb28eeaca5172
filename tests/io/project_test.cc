// The project file: a written project reads back the same; every kind of bad input names its
// file, line and field.

#include "rtcal/io/project.h"

#include <fstream>
#include <random>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/geo/site_frame.h"

namespace rtcal::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Calib(const std::string& name) {
  return fs::path(RTCAL_SOURCE_DIR) / "calib" / "cameras" / name;
}

class ProjectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rtcal_project_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A project with a plate camera (comparator + fiducials) and a digital one (pixels), control
  // in both forms, a distance, and a surface section; numbers drawn at random.
  Project Sample(bool geodetic) const {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    Project p;
    p.name = "sample";
    p.description = "two cameras";
    p.handedness = Handedness::kLeft;
    p.unit = LengthUnit::kFeet;
    if (geodetic) p.site_origin = geo::Geodetic{40.0 * kDegree, -83.0 * kDegree, 230.0};
    ProjectCamera plate{"p30",
                        Calib("wild-p30.yaml"),
                        camera::LoadCameraCalibration(Calib("wild-p30.yaml").string()),
                        {camera::CollinearityModel::kC, camera::CollinearityModel::kK1}};
    ProjectCamera digital{"ff",
                          Calib("fullframe-24mm.yaml"),
                          camera::LoadCameraCalibration(Calib("fullframe-24mm.yaml").string()),
                          {}};
    p.cameras = {plate, digital};
    const char* ids[] = {"1", "2", "3", "4", "5"};
    for (int i = 0; i < 3; ++i) {
      ProjectImage image;
      image.id = "img" + std::to_string(i);
      image.camera_id = i == 2 ? "ff" : "p30";
      image.frame = i == 2 ? MeasurementFrame::kPixels : MeasurementFrame::kComparator;
      image.sigma = i == 2 ? 0.05 : 2e-6;
      for (const char* id : ids) {
        ImagePointRecord r;
        r.point_id = id;
        r.xy = i == 2 ? Eigen::Vector2d(1000 + 1e4 * u(random), 900 + 1e4 * u(random))
                      : Eigen::Vector2d(u(random), u(random));
        if (id[0] == '3') r.sigma = i == 2 ? 0.1 : 3e-6;
        image.points.push_back(r);
      }
      if (image.frame == MeasurementFrame::kComparator) {
        image.fiducial_transform = camera::FiducialTransform::kAffine;
        for (const auto& f : plate.calibration.plate->fiducials)
          image.fiducials.push_back({f.id, f.point_in_image + Eigen::Vector2d(0.01, 0.02)});
      }
      p.images.push_back(image);
    }
    p.control_geodetic = geodetic;
    p.control.push_back({{"1", {1.5, -2.25, 0.75}, {0.0, 0.0, 0.0}, false}, 0});
    p.control.push_back(
        {{"2", {3.0, 4.0, 0.5}, {adjust::kFreeAxis, adjust::kFreeAxis, 0.002}, false}, 0});
    p.control.push_back({{"4", {-3.0, 1.0, 0.25}, {0.003, 0.003, 0.004}, true}, 0});
    p.distances.push_back({"1", "5", 9.144, 0.001});
    p.adjustment.datum.kind = adjust::DatumKind::kControl;
    p.adjustment.data_snooping.enabled = true;
    p.adjustment.data_snooping.alpha = 1e-4;
    p.adjustment.robust_loss = adjust::RobustLoss::kHuber;
    ProjectSurface s;
    s.analysis.design_focal_length_m = 18 * kFoot;
    s.analysis.construction_axes.kind = surface::ConstructionAxes::Kind::kRim;
    s.analysis.construction_axes.rim_ids = {"1", "2", "5"};
    s.analysis.ruze_frequencies_hz = {1.42e9};
    s.exclude_points = {"4"};
    p.surface = s;
    p.output_directory = dir_ / "out";
    return p;
  }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }

  fs::path dir_;
};

void ExpectSameProject(const Project& a, const Project& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.handedness, b.handedness);
  EXPECT_EQ(a.unit, b.unit);
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    EXPECT_EQ(a.cameras[i].id, b.cameras[i].id);
    EXPECT_EQ(a.cameras[i].self_calibration, b.cameras[i].self_calibration);
    EXPECT_EQ(a.cameras[i].calibration.name, b.cameras[i].calibration.name);
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    const auto &x = a.images[i], &y = b.images[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.camera_id, y.camera_id);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.fiducial_transform, y.fiducial_transform);
    EXPECT_NEAR(x.sigma, y.sigma, 1e-15 * (1 + x.sigma));
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t k = 0; k < x.points.size(); ++k) {
      EXPECT_EQ(x.points[k].point_id, y.points[k].point_id);
      EXPECT_LT((x.points[k].xy - y.points[k].xy).norm(), 1e-12 * (1 + x.points[k].xy.norm()));
      EXPECT_EQ(x.points[k].sigma.has_value(), y.points[k].sigma.has_value());
    }
    ASSERT_EQ(x.fiducials.size(), y.fiducials.size());
    for (std::size_t k = 0; k < x.fiducials.size(); ++k) {
      EXPECT_EQ(x.fiducials[k].id, y.fiducials[k].id);
      EXPECT_LT((x.fiducials[k].point_in_comparator - y.fiducials[k].point_in_comparator).norm(),
                1e-15);
    }
  }
  ASSERT_EQ(a.control.size(), b.control.size());
  for (std::size_t i = 0; i < a.control.size(); ++i) {
    const auto &x = a.control[i].control, &y = b.control[i].control;
    EXPECT_EQ(x.point_id, y.point_id);
    EXPECT_LT((x.point_in_world - y.point_in_world).norm(), 1e-6);  // geodetic: 12 decimals of °
    for (int k = 0; k < 3; ++k) {
      if (x.sigma_m[k] == adjust::kFreeAxis) {
        EXPECT_EQ(y.sigma_m[k], adjust::kFreeAxis);
      } else {
        EXPECT_NEAR(x.sigma_m[k], y.sigma_m[k], 1e-15);
      }
    }
    EXPECT_EQ(x.check_only, y.check_only);
  }
  ASSERT_EQ(a.distances.size(), b.distances.size());
  EXPECT_NEAR(a.distances[0].distance_m, b.distances[0].distance_m, 1e-12);
  EXPECT_NEAR(a.distances[0].sigma_m, b.distances[0].sigma_m, 1e-15);
  EXPECT_EQ(a.adjustment.datum.kind, b.adjustment.datum.kind);
  EXPECT_EQ(a.adjustment.data_snooping.enabled, b.adjustment.data_snooping.enabled);
  EXPECT_EQ(a.adjustment.data_snooping.alpha, b.adjustment.data_snooping.alpha);
  EXPECT_EQ(a.adjustment.robust_loss, b.adjustment.robust_loss);
  ASSERT_EQ(a.surface.has_value(), b.surface.has_value());
  if (a.surface) {
    EXPECT_NEAR(a.surface->analysis.design_focal_length_m,
                b.surface->analysis.design_focal_length_m, 1e-12);
    EXPECT_EQ(a.surface->analysis.construction_axes.rim_ids,
              b.surface->analysis.construction_axes.rim_ids);
    EXPECT_EQ(a.surface->exclude_points, b.surface->exclude_points);
    EXPECT_EQ(a.surface->analysis.ruze_frequencies_hz.size(),
              b.surface->analysis.ruze_frequencies_hz.size());
  }
  EXPECT_EQ(fs::weakly_canonical(a.output_directory), fs::weakly_canonical(b.output_directory));
}

TEST_F(ProjectTest, WrittenProjectReadsBackTheSame) {
  const Project original = Sample(false);
  WriteProject(original, dir_ / "project.yaml");
  ExpectSameProject(original, ReadProject(dir_ / "project.yaml"));
}

TEST_F(ProjectTest, GeodeticControlReadsBackInTheSiteFrame) {
  const Project original = Sample(true);
  WriteProject(original, dir_ / "project.yaml");
  const Project read = ReadProject(dir_ / "project.yaml");
  ExpectSameProject(original, read);
  // The file holds WGS84 coordinates that GeographicLib maps to the same site point.
  const geo::SiteFrame site(*original.site_origin);
  const geo::Geodetic g = site.GeodeticFromPointInSite(original.control[0].control.point_in_world);
  EXPECT_NEAR(g.latitude_rad / kDegree, 40.0, 1e-4);
  EXPECT_LT((site.PointInSiteFromGeodetic(g) - read.control[0].control.point_in_world).norm(),
            1e-6);
}

TEST_F(ProjectTest, LeftHandedFileNegatesY) {
  Project original = Sample(false);
  WriteProject(original, dir_ / "project.yaml");
  std::ifstream in(dir_ / "control.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Point 1 at y = −2.25 m in the right-handed site frame is +2.25 m / 0.3048 in the file.
  EXPECT_THAT(text, HasSubstr(fmt::format("1,{},{},", 1.5 / kFoot, 2.25 / kFoot)));
}

// Writes a sample, then lets `edit` break one thing; the read must fail naming `file`, `line`
// and a message containing `message`.
struct BadCase {
  const char* name;
  const char* file;        // which file to edit ("project.yaml", "img0.csv", …)
  const char* find;        // text replaced …
  const char* replace;     // … by this
  const char* message;     // expected in the message
  const char* error_file;  // expected location file (suffix)
  int line;                // expected location line (0: any)
};

class ProjectBadInputTest : public ProjectTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(ProjectBadInputTest, NamesFileLineAndField) {
  const BadCase& c = GetParam();
  WriteProject(Sample(false), dir_ / "project.yaml");
  const fs::path edited = dir_ / c.file;
  std::ifstream in(edited);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const auto at = text.find(c.find);
  ASSERT_NE(at, std::string::npos) << c.find << " not in\n" << text;
  text.replace(at, std::string(c.find).size(), c.replace);
  std::ofstream(edited) << text;
  try {
    ReadProject(dir_ / "project.yaml");
    FAIL() << "no error for " << c.name;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(c.message)) << c.name;
    EXPECT_THAT(e.location().file, ::testing::EndsWith(c.error_file)) << c.name;
    if (c.line > 0) {
      EXPECT_EQ(e.location().line, c.line) << c.name << ": " << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ProjectBadInputTest,
    ::testing::Values(BadCase{"unknown camera", "project.yaml", "camera: ff", "camera: nikon",
                              "names camera 'nikon'", "project.yaml", 0},
                      BadCase{"missing measurement file", "project.yaml", "measurements: img1.csv",
                              "measurements: nowhere.csv", "cannot open measurement file",
                              "nowhere.csv", 0},
                      BadCase{"malformed row", "img0.csv", "\n2,", "\n2,abc", "not a finite number",
                              "img0.csv", 4},
                      BadCase{"point in one image only", "img2.csv", "\n5,", "\n6,",
                              "measured in image 'img2' only", "img2.csv", 7},
                      BadCase{"point measured twice", "img1.csv", "\n2,", "\n1,", "measured twice",
                              "img1.csv", 4},
                      BadCase{"unknown key", "project.yaml", "rtcal_project: 1",
                              "rtcal_project: 1\nfocal: 3", "not a known field", "project.yaml", 3},
                      BadCase{"schema version", "project.yaml", "rtcal_project: 1",
                              "rtcal_project: 2", "must be 1", "project.yaml", 2},
                      BadCase{"negative control sigma", "control.csv", "fixed,fixed,fixed",
                              "-1,fixed,fixed", "sigma must be >= 0", "control.csv", 0},
                      BadCase{"distance to nothing", "project.yaml", "to: 5", "to: 99",
                              "names point '99'", "project.yaml", 0},
                      BadCase{"pixel unit on a plate", "img0.csv", "x_mm", "x_px",
                              "is not a length unit", "img0.csv", 2},
                      BadCase{"no sigma", "project.yaml", "sigma: {value: 0.05, unit: px}",
                              "sigma: {value: 0, unit: px}", "must be > 0", "project.yaml", 0}),
    [](const ::testing::TestParamInfo<BadCase>& case_info) {
      std::string name = case_info.param.name;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

TEST_F(ProjectTest, GeodeticControlNeedsASiteOrigin) {
  WriteProject(Sample(true), dir_ / "project.yaml");
  std::ifstream in(dir_ / "project.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const auto begin = text.find("site:");
  const auto end = text.find("cameras:");
  ASSERT_NE(begin, std::string::npos);
  text.erase(begin, end - begin);
  std::ofstream(dir_ / "project.yaml") << text;
  try {
    ReadProject(dir_ / "project.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no site.origin"));
    EXPECT_EQ(e.location().field, "control.frame");
  }
}

}  // namespace
}  // namespace rtcal::io
