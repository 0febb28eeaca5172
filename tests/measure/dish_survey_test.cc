// The photographs of a dish survey measured from their detections (pipeline::MeasureDetections:
// coded targets, dots, scale bars), then adjusted with data snooping: every correspondence is
// compared with the truth, and bad photographs are left out with a warning.

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/pipeline/run_project.h"
#include "rtcal/targets/target_field.h"

#include "adjust_measured.h"
#include "dish_scene.h"

namespace rtcal::pipeline {
namespace {

using measure::testing::DishScene;
using measure::testing::DishSceneOptions;

// The field: tags of 150 mm, the scene's known coded points, dots of 12 mm, one scale bar.
targets::TargetField Field(const DishScene& scene) {
  std::string tags;
  for (const auto& k : scene.known) {
    tags += fmt::format("  - {{id: {}, centre: [{:.17g}, {:.17g}, {:.17g}]}}\n",
                        std::stoi(k.id.substr(1)), k.position_m.x(), k.position_m.y(),
                        k.position_m.z());
  }
  const double bar_m = (scene.tags_in_world[1] - scene.tags_in_world[3]).norm();
  return targets::ParseTargetField(
      fmt::format("rtcal_targets: 1\nname: dish\ntag_size: {{value: 150, unit: mm}}\n"
                  "coordinates: {{unit: m}}\ntags:\n{}"
                  "dots: {{diameter: {{value: 12, unit: mm}}, point_name: \"D{{n}}\"}}\n"
                  "scale_bars:\n"
                  "  - {{from: T1, to: T3, length: {{value: {:.17g}, unit: m}}, "
                  "sigma: {{value: 0.05, unit: mm}}}}\n"
                  "  - {{from: T1, to: T100, length: {{value: 1, unit: m}}, "
                  "sigma: {{value: 0.05, unit: mm}}}}\n",
                  tags, bar_m),
      "dish.yaml");
}

// A project of the scene's photographs (one digital camera, the field `Field` gives, each image a
// photograph in pixels) and the detections each photograph gives (its coded targets, tag
// outlines and dots).
struct Survey {
  io::Project project;
  std::vector<PhotographDetections> detections;
};

io::ProjectCamera SceneCamera(const DishScene& scene) {
  io::ProjectCamera camera;
  camera.id = "cam";
  camera.calibration.kind = camera::CameraKind::kDigital;
  camera.calibration.model = scene.images[0].model;
  camera.calibration.sensor = scene.images[0].sensor;
  return camera;
}

io::ProjectImage Photograph(const std::string& id, const std::string& file) {
  io::ProjectImage image;
  image.id = id;
  image.camera_id = "cam";
  image.frame = io::MeasurementFrame::kPixels;
  image.image_path = "photos/" + file;
  return image;
}

Survey SceneSurvey(const DishScene& scene) {
  Survey survey;
  survey.project.name = "dish survey";
  survey.project.cameras.push_back(SceneCamera(scene));
  survey.project.targets = Field(scene);
  for (const auto& image : scene.images) {
    survey.project.images.push_back(Photograph(image.id, image.id + ".tif"));
    PhotographDetections d;
    d.image_id = image.id;
    for (const auto& c : image.coded)
      d.targets.points.push_back(
          {c.point_id, std::stoi(c.point_id.substr(1)), -1, c.pixel, c.sigma_px});
    d.targets.tags_detected = static_cast<int>(image.coded.size());
    d.targets.tag_quads_px = image.tag_quads_px;
    d.dots.dots = image.dots;
    survey.detections.push_back(std::move(d));
  }
  return survey;
}

TEST(MeasureDetections, DishSurveyMatchedAndAdjustedWithoutAWrongCorrespondence) {
  DishSceneOptions options;
  options.cameras = 24;
  options.few_coded_images = {5};
  const DishScene scene = measure::testing::MakeDishScene(options);
  Survey survey = SceneSurvey(scene);
  io::Project& project = survey.project;
  std::vector<PhotographDetections>& detections = survey.detections;
  // An unreadable photograph (no detections), and one of noise: no tags, random blobs.
  for (const char* id : {"unreadable", "noise"}) {
    io::ProjectImage p = project.images.front();
    p.id = id;
    project.images.push_back(p);
  }
  PhotographDetections noise;
  noise.image_id = "noise";
  std::mt19937 random(3);
  std::uniform_real_distribution<double> u(0.0, 4000.0);
  for (int k = 0; k < 300; ++k) {
    targets::DotObservation blob;
    blob.centre_px = {1.5 * u(random), u(random)};
    blob.sigma_px = 0.05;
    noise.dots.dots.push_back(blob);
  }
  noise.targets.warnings.push_back("no tag36h11 tags found");
  detections.push_back(noise);

  const PhotographMeasurement measured = MeasureDetections(project, detections);
  auto warned = [&](const std::string& fragment) {
    return std::any_of(measured.warnings.begin(), measured.warnings.end(),
                       [&](const std::string& w) { return w.find(fragment) != std::string::npos; });
  };
  EXPECT_TRUE(warned("image unreadable (photos/IMG00.tif): no detections; left out"));
  EXPECT_TRUE(warned("image noise (photos/IMG00.tif): no target points measured; left out"));
  EXPECT_TRUE(warned("scale bar T1–T100"));
  ASSERT_EQ(measured.project.images.size(), scene.images.size());
  ASSERT_EQ(measured.project.distances.size(), 1u);
  EXPECT_EQ(measured.project.distances[0].point_a, "T1");
  ASSERT_TRUE(measured.dots);
  EXPECT_GT(measured.dots->points, 1500);
  EXPECT_GT(measured.dots->eccentricity_corrected, 0);
  EXPECT_GE(measured.dots->eccentricity_largest_px, measured.dots->eccentricity_rms_px);
  EXPECT_EQ(measured.dots->images[5].oriented_by, "driveback");

  // Each named dot is one true dot: the detection nearest to its pixel (the eccentricity
  // correction moves it by far less than kMovedPx here: 12 mm dots from 13 m).
  constexpr double kMovedPx = 0.02;
  RecordProperty("eccentricity_largest_px",
                 fmt::format("{:.5f}", measured.dots->eccentricity_largest_px));
  ASSERT_LT(measured.dots->eccentricity_largest_px, kMovedPx);
  std::map<std::string, std::set<int>> truth_of;
  for (std::size_t i = 0; i < scene.images.size(); ++i) {
    std::vector<std::pair<double, int>> by_u;  // detections by u
    for (std::size_t d = 0; d < scene.images[i].dots.size(); ++d)
      by_u.emplace_back(scene.images[i].dots[d].centre_px.x(), static_cast<int>(d));
    std::sort(by_u.begin(), by_u.end());
    for (const auto& r : measured.project.images[i].points) {
      if (r.point_id[0] != 'D') continue;
      int found = -1;
      for (auto it =
               std::lower_bound(by_u.begin(), by_u.end(), std::make_pair(r.xy.x() - kMovedPx, -1));
           it != by_u.end() && it->first <= r.xy.x() + kMovedPx; ++it) {
        if ((scene.images[i].dots[it->second].centre_px - r.xy).norm() < kMovedPx)
          found = it->second;
      }
      ASSERT_GE(found, 0) << r.point_id;
      truth_of[r.point_id].insert(scene.truth[i][found]);
    }
  }
  for (const auto& [name, truths] : truth_of) {
    EXPECT_EQ(truths.size(), 1u) << name;
    EXPECT_GE(*truths.begin(), 0) << name << " is clutter";
  }

  // The bundle adjustment with data snooping on the measured project.
  const ProjectRun run = measure::testing::AdjustMeasured(measured.project);
  ASSERT_FALSE(run.cancelled);
  RecordProperty("sigma0", fmt::format("{:.3f}", run.adjustment.statistics.sigma0));
  RecordProperty("removed", static_cast<int>(run.adjustment.removed.size()));
  EXPECT_LT(run.adjustment.statistics.sigma0, 1.5);
  EXPECT_LT(run.adjustment.removed.size(), 10u);  // a family-wise α of 0.001: false alarms only
  int compared = 0;
  for (const auto& p : run.adjustment.points) {
    const auto it = truth_of.find(p.id);
    if (it == truth_of.end()) continue;
    EXPECT_LT((p.point_in_world - scene.dots_in_world[*it->second.begin()]).norm(), 1e-3) << p.id;
    ++compared;
  }
  EXPECT_EQ(compared, measured.dots->points);
}

TEST(MeasureDetections, DotsNamedLikeCodedPointsAreRefused) {
  DishSceneOptions options;
  options.cameras = 8;
  const DishScene scene = measure::testing::MakeDishScene(options);
  Survey survey = SceneSurvey(scene);
  survey.project.targets->dots->point_name = "T{n}";  // the coded targets' centres are T<id>
  try {
    MeasureDetections(survey.project, survey.detections);
    FAIL() << "dots named like the coded points were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "dots.point_name") << e.what();
  }
}

TEST(MeasureDetections, DotsThatNothingOrientsAreLeftOutWithAWarning) {
  DishSceneOptions options;
  options.cameras = 4;
  const DishScene scene = measure::testing::MakeDishScene(options);
  io::Project project;
  project.cameras.push_back(SceneCamera(scene));
  // No known coordinates, one photograph: neither a resection nor a relative orientation.
  project.targets = targets::ParseTargetField(
      "rtcal_targets: 1\nname: dish\ntag_size: {value: 150, unit: mm}\n"
      "dots: {diameter: {value: 12, unit: mm}}\n",
      "dish.yaml");
  project.images.push_back(Photograph(scene.images[0].id, "one.tif"));
  PhotographDetections d;
  d.image_id = scene.images[0].id;
  for (const auto& c : scene.images[0].coded)
    d.targets.points.push_back({c.point_id, 0, -1, c.pixel, c.sigma_px});
  d.dots.dots = scene.images[0].dots;
  const PhotographMeasurement measured = MeasureDetections(project, {d});
  EXPECT_FALSE(measured.dots);
  EXPECT_TRUE(
      std::any_of(measured.warnings.begin(), measured.warnings.end(),
                  [](const std::string& w) { return w.rfind("dots not matched: ", 0) == 0; }));
}

}  // namespace
}  // namespace rtcal::pipeline
