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
#include "rtcal/io/panel_layout.h"
#include "rtcal/io/text_table.h"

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

// One section at a time: what WriteProject writes, ReadProject reads back equal, for each value
// the section can hold.

// Numbers pass through the file's unit (x / unit written in the shortest exact text, then × unit
// read): equal to the last bits that the unit conversion may change.
void ExpectClose(double a, double b) { EXPECT_NEAR(a, b, 4e-16 * std::max(1.0, std::abs(a))); }

class ProjectSectionTest : public ProjectTest {
 protected:
  Project RoundTrip(const Project& project) const {
    WriteProject(project, dir_ / "project.yaml");
    return ReadProject(dir_ / "project.yaml");
  }
};

TEST_F(ProjectSectionTest, HeaderAndFrame) {
  for (const Handedness handedness : {Handedness::kRight, Handedness::kLeft}) {
    for (const LengthUnit unit : {LengthUnit::kMetres, LengthUnit::kFeet, LengthUnit::kInches}) {
      Project p = Sample(false);
      p.name = "a name: with a colon";
      p.description = "";
      p.handedness = handedness;
      p.unit = unit;
      const Project read = RoundTrip(p);
      EXPECT_EQ(read.name, p.name);
      EXPECT_EQ(read.description, "");
      EXPECT_EQ(read.handedness, handedness);
      EXPECT_EQ(read.unit, unit);
    }
  }
}

TEST_F(ProjectSectionTest, Site) {
  Project p = Sample(true);
  p.site_origin = geo::Geodetic{-33.8675 * kDegree, 151.207 * kDegree, 58.25};
  const Project read = RoundTrip(p);
  ASSERT_TRUE(read.site_origin.has_value());
  EXPECT_DOUBLE_EQ(read.site_origin->latitude_rad, p.site_origin->latitude_rad);
  EXPECT_DOUBLE_EQ(read.site_origin->longitude_rad, p.site_origin->longitude_rad);
  EXPECT_EQ(read.site_origin->height_m, p.site_origin->height_m);
  EXPECT_FALSE(RoundTrip(Sample(false)).site_origin.has_value());
}

TEST_F(ProjectSectionTest, Cameras) {
  Project p = Sample(false);
  p.cameras[0].self_calibration.clear();
  for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
    p.cameras[0].self_calibration.push_back(static_cast<camera::CollinearityModel::Parameter>(k));
  }
  const Project read = RoundTrip(p);
  ASSERT_EQ(read.cameras.size(), p.cameras.size());
  for (std::size_t i = 0; i < p.cameras.size(); ++i) {
    EXPECT_EQ(read.cameras[i].id, p.cameras[i].id);
    EXPECT_EQ(read.cameras[i].calibration_path, p.cameras[i].calibration_path);
    EXPECT_EQ(read.cameras[i].self_calibration, p.cameras[i].self_calibration);
  }
}

TEST_F(ProjectSectionTest, ImagesMeasurementsAndFiducials) {
  using T = camera::FiducialTransform;
  for (const T transform : {T::kAuto, T::kSimilarity, T::kAffine, T::kProjective}) {
    Project p = Sample(false);
    p.images[0].fiducial_transform = transform;
    for (ProjectImage& image : p.images) {
      image.points[2].point_id = "id, with \"quotes\"";  // quoted in the table
    }
    p.images[1].frame = MeasurementFrame::kComparator;
    const Project read = RoundTrip(p);
    ASSERT_EQ(read.images.size(), p.images.size());
    for (std::size_t i = 0; i < p.images.size(); ++i) {
      const ProjectImage &a = p.images[i], &b = read.images[i];
      EXPECT_EQ(b.id, a.id);
      EXPECT_EQ(b.camera_id, a.camera_id);
      EXPECT_EQ(b.frame, a.frame);
      EXPECT_EQ(b.fiducial_transform, a.fiducial_transform);
      ExpectClose(b.sigma, a.sigma);
      EXPECT_EQ(b.measurements_path, fs::absolute(dir_ / (a.id + ".csv")).lexically_normal());
      ASSERT_EQ(b.points.size(), a.points.size());
      for (std::size_t k = 0; k < a.points.size(); ++k) {
        EXPECT_EQ(b.points[k].point_id, a.points[k].point_id);
        ExpectClose(b.points[k].xy.x(), a.points[k].xy.x());
        ExpectClose(b.points[k].xy.y(), a.points[k].xy.y());
        ASSERT_EQ(b.points[k].sigma.has_value(), a.points[k].sigma.has_value());
        if (a.points[k].sigma) ExpectClose(*b.points[k].sigma, *a.points[k].sigma);
      }
      ASSERT_EQ(b.fiducials.size(), a.fiducials.size());
      for (std::size_t k = 0; k < a.fiducials.size(); ++k) {
        EXPECT_EQ(b.fiducials[k].id, a.fiducials[k].id);
        ExpectClose(b.fiducials[k].point_in_comparator.x(), a.fiducials[k].point_in_comparator.x());
        ExpectClose(b.fiducials[k].point_in_comparator.y(), a.fiducials[k].point_in_comparator.y());
      }
    }
  }
}

TEST_F(ProjectSectionTest, Photographs) {
  Project p = Sample(false);
  p.targets_path = fs::path(RTCAL_SOURCE_DIR) / "calib" / "targets" / "board-10x7-30mm.yaml";
  ProjectImage photo;
  photo.id = "photo";
  photo.camera_id = "ff";
  photo.frame = MeasurementFrame::kPixels;
  photo.image_path = dir_ / "photo.png";
  photo.sigma = 0.25;
  p.images.push_back(photo);
  const Project read = RoundTrip(p);
  EXPECT_EQ(read.targets_path, p.targets_path);
  ASSERT_TRUE(read.targets.has_value());
  const ProjectImage& b = read.images.back();
  EXPECT_EQ(b.id, "photo");
  EXPECT_EQ(b.image_path, photo.image_path);
  EXPECT_TRUE(b.measurements_path.empty());
  EXPECT_EQ(b.sigma, 0.25);
}

TEST_F(ProjectSectionTest, Control) {
  for (const bool geodetic : {false, true}) {
    Project p = Sample(geodetic);
    const Project read = RoundTrip(p);
    EXPECT_EQ(read.control_geodetic, geodetic);
    EXPECT_EQ(read.control_path, fs::absolute(dir_ / "control.csv").lexically_normal());
    ASSERT_EQ(read.control.size(), p.control.size());
    for (std::size_t i = 0; i < p.control.size(); ++i) {
      const adjust::ControlPoint &a = p.control[i].control, &b = read.control[i].control;
      EXPECT_EQ(b.point_id, a.point_id);
      // Geodetic control passes through 12 decimals of a degree (0.1 µm).
      for (int k = 0; k < 3; ++k) {
        if (geodetic) {
          EXPECT_NEAR(b.point_in_world[k], a.point_in_world[k], 1e-6);
        } else {
          ExpectClose(b.point_in_world[k], a.point_in_world[k]);
        }
        if (a.sigma_m[k] == adjust::kFreeAxis || a.sigma_m[k] == 0.0) {
          EXPECT_EQ(b.sigma_m[k], a.sigma_m[k]);
        } else {
          ExpectClose(b.sigma_m[k], a.sigma_m[k]);
        }
      }
      EXPECT_EQ(b.check_only, a.check_only);
    }
  }
}

TEST_F(ProjectSectionTest, Distances) {
  Project p = Sample(false);
  p.distances.push_back({"2", "3", 12.3456789012, 0.00025});
  const Project read = RoundTrip(p);
  ASSERT_EQ(read.distances.size(), p.distances.size());
  for (std::size_t i = 0; i < p.distances.size(); ++i) {
    EXPECT_EQ(read.distances[i].point_a, p.distances[i].point_a);
    EXPECT_EQ(read.distances[i].point_b, p.distances[i].point_b);
    // Lengths are written to 12 significant digits.
    EXPECT_NEAR(read.distances[i].distance_m, p.distances[i].distance_m,
                1e-12 * p.distances[i].distance_m);
    EXPECT_NEAR(read.distances[i].sigma_m, p.distances[i].sigma_m, 1e-12 * p.distances[i].sigma_m);
  }
}

TEST_F(ProjectSectionTest, AdjustmentOptions) {
  using D = adjust::DatumKind;
  using L = adjust::RobustLoss;
  for (const D datum : {D::kControl, D::kMinimalConstraints, D::kInnerConstraints}) {
    for (const L loss : {L::kNone, L::kHuber, L::kCauchy}) {
      for (const bool snooping : {false, true}) {
        Project p = Sample(false);
        adjust::AdjustmentOptions& a = p.adjustment;
        a.datum.kind = datum;
        a.datum.fixed_coordinates = {{"1", 0}, {"2", 2}};
        a.datum.inner_constraint_points = {"1", "2", "5"};
        a.robust_loss = loss;
        a.robust_loss_scale = 2.5;
        a.data_snooping.enabled = snooping;
        a.data_snooping.alpha = 0.0025;
        a.data_snooping.power = 0.9;
        a.data_snooping.max_removals = 7;
        // The later keys, default and not (they are written only where they differ).
        a.data_snooping.level =
            loss == L::kNone ? adjust::SnoopingLevel::kPerTest : adjust::SnoopingLevel::kFamily;
        a.data_snooping.max_per_round = loss == L::kCauchy ? 0 : datum == D::kControl ? 1 : 12;
        a.estimate_variance_components = snooping;
        a.chi_square_alpha = 0.01;
        a.max_iterations = 33;
        a.linear_solver = loss == L::kNone    ? adjust::LinearSolver::kAutomatic
                          : loss == L::kHuber ? adjust::LinearSolver::kSparseSchur
                                              : adjust::LinearSolver::kIterativeSchur;
        a.statistics_form = datum == D::kControl ? adjust::ReducedSystemForm::kAutomatic
                            : snooping           ? adjust::ReducedSystemForm::kSparse
                                                 : adjust::ReducedSystemForm::kDense;
        const adjust::AdjustmentOptions b = RoundTrip(p).adjustment;
        EXPECT_EQ(b.datum.kind, a.datum.kind);
        ASSERT_EQ(b.datum.fixed_coordinates.size(), 2u);
        for (std::size_t i = 0; i < 2; ++i) {
          EXPECT_EQ(b.datum.fixed_coordinates[i].point_id, a.datum.fixed_coordinates[i].point_id);
          EXPECT_EQ(b.datum.fixed_coordinates[i].axis, a.datum.fixed_coordinates[i].axis);
        }
        EXPECT_EQ(b.datum.inner_constraint_points, a.datum.inner_constraint_points);
        EXPECT_EQ(b.robust_loss, a.robust_loss);
        EXPECT_EQ(b.robust_loss_scale, a.robust_loss_scale);
        EXPECT_EQ(b.data_snooping.enabled, snooping);
        if (snooping) {
          EXPECT_EQ(b.data_snooping.alpha, a.data_snooping.alpha);
          EXPECT_EQ(b.data_snooping.power, a.data_snooping.power);
          EXPECT_EQ(b.data_snooping.max_removals, a.data_snooping.max_removals);
          EXPECT_EQ(b.data_snooping.level, a.data_snooping.level);
          EXPECT_EQ(b.data_snooping.max_per_round, a.data_snooping.max_per_round);
        }
        EXPECT_EQ(b.estimate_variance_components, a.estimate_variance_components);
        EXPECT_EQ(b.chi_square_alpha, a.chi_square_alpha);
        EXPECT_EQ(b.max_iterations, a.max_iterations);
        EXPECT_EQ(b.linear_solver, a.linear_solver);
        EXPECT_EQ(b.statistics_form, a.statistics_form);
      }
    }
  }
}

TEST_F(ProjectSectionTest, Surface) {
  using Kind = surface::ConstructionAxes::Kind;
  for (const Kind kind : {Kind::kNone, Kind::kRim, Kind::kGiven}) {
    Project p = Sample(false);
    ProjectSurface& s = *p.surface;
    s.analysis.construction_axes.kind = kind;
    s.analysis.construction_axes.given.vertex_m = {0.25, -0.5, 1.75};
    s.analysis.construction_axes.estimate_vertex_height = false;
    s.analysis.published_focal_length =
        surface::PublishedFocalLength{17.70 * kFoot, 0.02 * kFoot, "the 1959 paper"};
    auto& fit = s.analysis.best_fit;
    fit.fixed_focal_length_m = s.analysis.design_focal_length_m;
    fit.fix_tilts = true;
    fit.fix_lateral_shift = true;
    fit.minimise = surface::ParaboloidResidual::kAxial;
    fit.use_point_covariances = false;
    fit.snooping_alpha = 0.002;
    fit.snooping_level = SnoopingLevel::kFamily;
    s.analysis.fit_general_quadric = false;
    s.analysis.figures_taper.edge_taper_db = 12;
    s.analysis.figures_taper.exponent = 1.5;
    s.analysis.focal_lengths.zones = 6;
    s.analysis.ruze_frequencies_hz = {1.42e9, 5e9, 10.5e9};
    s.error_map_interval_m = 0.005;
    s.error_map_on_construction_axes = kind != Kind::kNone;
    const ProjectSurface b = *RoundTrip(p).surface;
    EXPECT_EQ(b.exclude_points, s.exclude_points);
    ASSERT_TRUE(b.analysis.published_focal_length.has_value());
    EXPECT_NEAR(b.analysis.published_focal_length->focal_length_m, 17.70 * kFoot, 1e-12);
    EXPECT_NEAR(b.analysis.published_focal_length->sigma_m, 0.02 * kFoot, 1e-12);
    EXPECT_EQ(b.analysis.published_focal_length->source, "the 1959 paper");
    EXPECT_NEAR(b.analysis.design_focal_length_m, s.analysis.design_focal_length_m, 1e-12);
    const auto& axes = b.analysis.construction_axes;
    EXPECT_EQ(axes.kind, kind);
    if (kind == Kind::kRim) {
      EXPECT_EQ(axes.rim_ids, s.analysis.construction_axes.rim_ids);
    }
    if (kind == Kind::kGiven) {
      for (int k = 0; k < 3; ++k) {
        ExpectClose(axes.given.vertex_m[k], s.analysis.construction_axes.given.vertex_m[k]);
      }
    }
    if (kind != Kind::kNone) {
      EXPECT_FALSE(axes.estimate_vertex_height);
    }
    ASSERT_TRUE(b.analysis.best_fit.fixed_focal_length_m.has_value());
    EXPECT_NEAR(*b.analysis.best_fit.fixed_focal_length_m, *fit.fixed_focal_length_m, 1e-12);
    EXPECT_EQ(b.analysis.best_fit.fix_tilts, true);
    EXPECT_EQ(b.analysis.best_fit.fix_lateral_shift, true);
    EXPECT_EQ(b.analysis.best_fit.minimise, surface::ParaboloidResidual::kAxial);
    EXPECT_EQ(b.analysis.best_fit.use_point_covariances, false);
    EXPECT_EQ(b.analysis.best_fit.snooping_alpha, 0.002);
    EXPECT_EQ(b.analysis.best_fit.snooping_level, SnoopingLevel::kFamily);
    EXPECT_EQ(b.analysis.fit_general_quadric, false);
    EXPECT_EQ(b.analysis.figures_taper.edge_taper_db, 12);
    EXPECT_EQ(b.analysis.figures_taper.exponent, 1.5);
    EXPECT_EQ(b.analysis.focal_lengths.zones, 6);
    ASSERT_EQ(b.analysis.ruze_frequencies_hz.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      ExpectClose(b.analysis.ruze_frequencies_hz[i], s.analysis.ruze_frequencies_hz[i]);
    }
    EXPECT_NEAR(b.error_map_interval_m, 0.005, 1e-15);
    EXPECT_EQ(b.error_map_on_construction_axes, s.error_map_on_construction_axes);
  }
  Project without = Sample(false);
  without.surface.reset();
  EXPECT_FALSE(RoundTrip(without).surface.has_value());
}

TEST_F(ProjectSectionTest, SurfacePanelsReferToTheirLayoutFile) {
  fs::create_directories(dir_ / "layouts");
  const fs::path layout = dir_ / "layouts" / "dish.yaml";
  std::ofstream(layout) << "rtcal_panels: 1\nframe: dish\nunit: m\nrings: {radii: [0, 1, 2], "
                           "sectors: [3, 6]}\n";
  Project p = Sample(false);
  surface::PanelOptions panels;
  panels.layout = ReadPanelLayout(layout);
  panels.layout_source = layout.string();
  panels.thread_pitch_m = 1.25e-3;
  panels.bending = true;
  panels.reference = surface::PanelReference::kDesign;
  p.surface->analysis.panels = panels;
  const Project b = RoundTrip(p);
  ASSERT_TRUE(b.surface->analysis.panels.has_value());
  const surface::PanelOptions& read = *b.surface->analysis.panels;
  EXPECT_EQ(read.layout.panels.size(), 9u);
  EXPECT_EQ(fs::weakly_canonical(read.layout_source), fs::weakly_canonical(layout));
  EXPECT_DOUBLE_EQ(read.thread_pitch_m, 1.25e-3);
  EXPECT_TRUE(read.bending);
  EXPECT_EQ(read.reference, surface::PanelReference::kDesign);
  // A layout made in memory has no file for the project to name.
  p.surface->analysis.panels->layout_source.clear();
  EXPECT_THROW(WriteProject(p, dir_ / "project.yaml"), InvalidArgumentError);
}

TEST_F(ProjectSectionTest, Output) {
  Project p = Sample(false);
  p.output_directory = dir_ / "elsewhere" / "results";
  p.output_unit = LengthUnit::kMicrometres;
  const Project read = RoundTrip(p);
  EXPECT_EQ(fs::weakly_canonical(read.output_directory), fs::weakly_canonical(p.output_directory));
  EXPECT_EQ(read.output_unit, LengthUnit::kMicrometres);
  // The exports: every combination reads back, the default without an `exports` key.
  for (int mask = 0; mask < 8; ++mask) {
    p.exports = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    const Project exports = RoundTrip(p);
    EXPECT_EQ(exports.exports.colmap, p.exports.colmap);
    EXPECT_EQ(exports.exports.ply, p.exports.ply);
    EXPECT_EQ(exports.exports.vstars, p.exports.vstars);
  }
  p.exports = {};
  WriteProject(p, dir_ / "project.yaml");
  std::ifstream in(dir_ / "project.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("exports"), std::string::npos);
}

TEST_F(ProjectSectionTest, HeaderlessControlNamesItsColumnsAndUnit) {
  WriteProject(Sample(false), dir_ / "project.yaml");
  const Project with_header = ReadProject(dir_ / "project.yaml");
  // The same control as a plain list in mm, without a header row: point x y z sx sy sz.
  std::string list;
  for (const ProjectControlPoint& point : with_header.control) {
    const adjust::ControlPoint& c = point.control;
    list += c.point_id;
    const Eigen::Vector3d in_file =
        FromRightHanded(c.point_in_world, with_header.handedness) * 1e3;  // mm
    for (int k = 0; k < 3; ++k) list += " " + FormatNumber(in_file[k]);
    for (int k = 0; k < 3; ++k) {
      list += c.sigma_m[k] == adjust::kFreeAxis ? std::string(" free")
              : c.sigma_m[k] == 0.0             ? std::string(" fixed")
                                                : " " + FormatNumber(c.sigma_m[k] * 1e3);
    }
    list += "\n";
  }
  std::ofstream(dir_ / "list.txt") << list;
  std::ifstream in(dir_ / "project.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string from = "file: control.csv";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "file: list.txt, columns: [point, x, y, z, sx, sy, sz], unit: mm");
  std::ofstream(dir_ / "project.yaml") << text;
  const Project read = ReadProject(dir_ / "project.yaml");
  ASSERT_EQ(read.control.size(), with_header.control.size());
  for (std::size_t i = 0; i < read.control.size(); ++i) {
    const adjust::ControlPoint &a = with_header.control[i].control, &b = read.control[i].control;
    EXPECT_EQ(b.point_id, a.point_id);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b.point_in_world[k], a.point_in_world[k], 1e-12);
      if (std::isinf(a.sigma_m[k])) {
        EXPECT_EQ(b.sigma_m[k], a.sigma_m[k]);
      } else {
        EXPECT_NEAR(b.sigma_m[k], a.sigma_m[k], 1e-15);
      }
    }
    EXPECT_EQ(read.control[i].line, static_cast<int>(i) + 1);
  }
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

// gtest names a parameter by its bytes (pointer values among them) unless told.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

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
    ::testing::Values(
        BadCase{"unknown camera", "project.yaml", "camera: ff", "camera: nikon",
                "names camera 'nikon'", "project.yaml", 0},
        BadCase{"missing measurement file", "project.yaml", "measurements: img1.csv",
                "measurements: nowhere.csv", "cannot open the measurement file", "nowhere.csv", 0},
        BadCase{"malformed row", "img0.csv", "\n2,", "\n2,abc", "not a finite number", "img0.csv",
                4},
        BadCase{"point in one image only", "img2.csv", "\n5,", "\n6,",
                "measured in image 'img2' only", "img2.csv", 7},
        BadCase{"point measured twice", "img1.csv", "\n2,", "\n1,", "measured twice", "img1.csv",
                4},
        BadCase{"unknown key", "project.yaml", "rtcal_project: 1", "rtcal_project: 1\nfocal: 3",
                "not a known field", "project.yaml", 3},
        BadCase{"schema version", "project.yaml", "rtcal_project: 1", "rtcal_project: 2",
                "must be 1", "project.yaml", 2},
        BadCase{"negative control sigma", "control.csv", "fixed,fixed,fixed", "-1,fixed,fixed",
                "sigma must be 0, at least 1e-12 m", "control.csv", 0},
        BadCase{"snooping level too small", "project.yaml", "alpha: 0.0001", "alpha: 1e-300",
                "must be in [1e-12, 0.5)", "project.yaml", 0},
        BadCase{"tiny control sigma", "control.csv", "fixed,fixed,fixed", "1e-300,fixed,fixed",
                "sigma must be 0, at least 1e-12 m", "control.csv", 0},
        BadCase{"distance to nothing", "project.yaml", "to: 5", "to: 99", "names point '99'",
                "project.yaml", 0},
        BadCase{"pixel unit on a plate", "img0.csv", "x_mm", "x_px", "is not a length unit",
                "img0.csv", 2},
        BadCase{"unknown export", "project.yaml", "out, unit: mm}",
                "out, unit: mm, exports: [ply, obj]}", "unknown export 'obj'", "project.yaml", 0},
        BadCase{"repeated column", "project.yaml", "frame: site}",
                "frame: site, columns: [point, x, x]}", "names column 'x' a second time",
                "project.yaml", 0},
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
