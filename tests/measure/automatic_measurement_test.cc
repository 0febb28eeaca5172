// Automatic measurement on synthetic detections: the coded targets orient the images, the
// dots of a regular grid (where epipolar lines pass many dots) are matched, and every match is
// compared with the truth.

#include "rtcal/measure/automatic_measurement.h"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"

#include "dish_scene.h"

namespace rtcal::measure {
namespace {

struct Tally {
  int visible = 0;  // true dots detected in oriented images, seen in ≥ 3 images in all
  int matched = 0;
  int wrong = 0;  // a point name with two true dots, or clutter matched
  int split = 0;  // one true dot under two names
};

Tally Compare(const testing::DishScene& scene, const AutomaticMeasurement& m) {
  Tally tally;
  std::map<int, int> detected_in;  // true dot → images that detected it
  for (const auto& truth : scene.truth)
    for (const int t : truth)
      if (t >= 0) ++detected_in[t];
  std::map<std::string, std::set<int>> truth_of;
  std::map<int, std::set<std::string>> names_of;
  for (std::size_t i = 0; i < scene.images.size(); ++i) {
    for (const int t : scene.truth[i])
      if (t >= 0 && detected_in[t] >= 3) ++tally.visible;
    for (const MatchedDot& p : m.images[i].points) {
      const int t = scene.truth[i][p.dot];
      if (t < 0) {
        ++tally.wrong;
        continue;
      }
      if (detected_in[t] >= 3) ++tally.matched;
      truth_of[p.point_id].insert(t);
      names_of[t].insert(p.point_id);
    }
  }
  for (const auto& [name, truths] : truth_of) tally.wrong += static_cast<int>(truths.size()) - 1;
  for (const auto& [t, names] : names_of) tally.split += static_cast<int>(names.size()) - 1;
  return tally;
}

TEST(MeasureAutomatically, MatchesTheDotsOfARegularGridWithoutAWrongCorrespondence) {
  const testing::DishScene scene = testing::MakeDishScene();
  ASSERT_GT(scene.dots_in_world.size(), 1800u);
  int progress = 0;
  Reporter reporter;
  reporter.OnProgress([&](const Progress& p) {
    EXPECT_EQ(p.stage, "dot matching");
    ++progress;
    return ProgressAction::kContinue;
  });
  const AutomaticMeasurement m = MeasureAutomatically(scene.images, scene.known, {}, reporter);
  EXPECT_FALSE(m.cancelled);
  EXPECT_GT(progress, 0);
  ASSERT_EQ(m.images.size(), scene.images.size());
  for (const auto& image : m.images) EXPECT_TRUE(image.cam_from_world) << image.image_id;
  // The images with three coded targets were oriented by the dots (driveback).
  for (const int i : testing::DishSceneOptions().few_coded_images) {
    EXPECT_EQ(m.images[i].oriented_by, "driveback") << m.images[i].image_id;
    EXPECT_GT(m.images[i].matched, 500) << m.images[i].image_id;
  }
  EXPECT_TRUE(m.warnings.empty());

  const Tally tally = Compare(scene, m);
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_EQ(tally.split, 0);
  EXPECT_GE(tally.matched, 0.99 * tally.visible) << tally.matched << " of " << tally.visible;

  // Blobs inside the tags are left out; twins are held back as ambiguous, never matched.
  int near_tags = 0;
  int ambiguous = 0;
  for (std::size_t i = 0; i < m.images.size(); ++i) {
    const ImageMatches& image = m.images[i];
    near_tags += image.dots_near_tags;
    ambiguous += image.ambiguous;
    EXPECT_EQ(image.dots_found, static_cast<int>(scene.images[i].dots.size()));
    EXPECT_EQ(image.matched + image.ambiguous + image.unmatched + image.dots_near_tags,
              image.dots_found);
    // Every blob inside a tag (and a twin or clutter blob that lands near one).
    EXPECT_GE(image.dots_near_tags, static_cast<int>(scene.images[i].tag_quads_px.size()) *
                                        testing::DishSceneOptions().blobs_per_tag);
  }
  EXPECT_GT(near_tags, 0);
  EXPECT_GT(ambiguous, 0);
  RecordProperty("visible", tally.visible);
  RecordProperty("matched", tally.matched);
  RecordProperty("ambiguous", ambiguous);
  RecordProperty("near_tags", near_tags);
  RecordProperty("points", static_cast<int>(m.points_in_world.size()));

  // The intersected points are where the dots are (the match is right, so is the geometry).
  std::map<std::string, int> truth_of;
  for (std::size_t i = 0; i < scene.images.size(); ++i)
    for (const MatchedDot& p : m.images[i].points) truth_of[p.point_id] = scene.truth[i][p.dot];
  double worst_m = 0.0;
  for (const auto& [name, x] : m.points_in_world)
    worst_m = std::max(worst_m, (x - scene.dots_in_world[truth_of.at(name)]).norm());
  EXPECT_LT(worst_m, 2e-3);  // a few hundredths of a pixel at 2.6 mm/px, from rays alone
}

TEST(MeasureAutomatically, WithoutKnownPointsWorksInTheModelFrame) {
  testing::DishSceneOptions options;
  options.known_coded = 0;
  options.cameras = 20;
  options.few_coded_images = {};
  const testing::DishScene scene = testing::MakeDishScene(options);
  const AutomaticMeasurement m = MeasureAutomatically(scene.images, scene.known);
  EXPECT_TRUE(m.model_frame_only);
  const Tally tally = Compare(scene, m);
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_GE(tally.matched, 0.99 * tally.visible) << tally.matched << " of " << tally.visible;
}

TEST(MeasureAutomatically, AnImageWithTooFewCodedTargetsIsLeftOutWithAWarning) {
  testing::DishSceneOptions options;
  options.cameras = 20;
  options.few_coded_images = {};
  testing::DishScene scene = testing::MakeDishScene(options);
  scene.images[3].coded.resize(2);
  scene.images[4].coded.clear();
  scene.images[4].dots.clear();  // nothing found in it at all
  const AutomaticMeasurement m = MeasureAutomatically(scene.images, scene.known);
  EXPECT_FALSE(m.images[3].cam_from_world);
  EXPECT_TRUE(m.images[3].points.empty());
  EXPECT_FALSE(m.images[4].cam_from_world);
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("image IMG03: not oriented (2 coded points"), std::string::npos)
      << m.warnings[0];
  EXPECT_EQ(Compare(scene, m).wrong, 0);
}

TEST(CorrectEccentricity, TakesTheEllipseCentresToTheImagesOfTheDotCentres) {
  testing::DishSceneOptions options;
  options.cameras = 12;
  options.few_coded_images = {};
  options.noise_px = 0.0;        // so that the correction is all that differs
  options.dot_diameter_m = 0.1;  // large dots: an eccentricity of a few hundredths of a pixel
  const testing::DishScene scene = testing::MakeDishScene(options);
  const AutomaticMeasurement m = MeasureAutomatically(scene.images, scene.known);
  const EccentricityCorrection e = CorrectEccentricity(scene.images, m, options.dot_diameter_m);
  ASSERT_EQ(e.corrected_px.size(), scene.images.size());
  double before = 0.0;
  double after = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < scene.images.size(); ++i) {
    ASSERT_EQ(e.corrected_px[i].size(), m.images[i].points.size());
    for (std::size_t j = 0; j < m.images[i].points.size(); ++j) {
      const MatchedDot& p = m.images[i].points[j];
      const Eigen::Vector2d truth = scene.centre_px[i][p.dot];
      before += (p.pixel - truth).squaredNorm();
      after += (e.corrected_px[i][j] - truth).squaredNorm();
      ++n;
    }
  }
  ASSERT_GT(n, 10000);
  before = std::sqrt(before / n);
  after = std::sqrt(after / n);
  RecordProperty("eccentricity_rms_px", fmt::format("{:.4f}", e.rms_px));
  RecordProperty("residual_before_px", fmt::format("{:.4f}", before));
  RecordProperty("residual_after_px", fmt::format("{:.4f}", after));
  EXPECT_GT(e.rms_px, 0.005);
  EXPECT_GE(e.largest_px, e.rms_px);
  EXPECT_NEAR(e.rms_px, before, 0.2 * before);  // the correction is what the detections carry
  EXPECT_LT(after, 0.2 * before);
  // The normals from the neighbours' planes are the surface's, turned towards the cameras.
  std::map<std::string, int> truth_of;
  for (std::size_t i = 0; i < scene.images.size(); ++i)
    for (const MatchedDot& p : m.images[i].points) truth_of[p.point_id] = scene.truth[i][p.dot];
  for (const auto& [name, normal] : e.normals)
    EXPECT_GT(normal.dot(scene.normals[truth_of.at(name)]), std::cos(5 * kDegree)) << name;
  EXPECT_THROW(CorrectEccentricity(scene.images, m, 0.0), InvalidArgumentError);
}

TEST(MeasureAutomatically, CancelStopsAndSaysSo) {
  testing::DishSceneOptions options;
  options.cameras = 12;
  const testing::DishScene scene = testing::MakeDishScene(options);
  Reporter reporter;
  reporter.OnProgress([](const Progress&) { return ProgressAction::kCancel; });
  EXPECT_TRUE(MeasureAutomatically(scene.images, scene.known, {}, reporter).cancelled);
}

TEST(MeasureAutomatically, RefusesBadOptionsAndDuplicateImages) {
  testing::DishSceneOptions options;
  options.cameras = 12;
  testing::DishScene scene = testing::MakeDishScene(options);
  MatchingOptions bad;
  bad.min_rays = 2;
  EXPECT_THROW(MeasureAutomatically(scene.images, scene.known, bad), InvalidArgumentError);
  bad = {};
  bad.tolerance_px = 0;
  EXPECT_THROW(MeasureAutomatically(scene.images, scene.known, bad), InvalidArgumentError);
  bad = {};
  bad.point_name = "D";
  EXPECT_THROW(MeasureAutomatically(scene.images, scene.known, bad), InvalidArgumentError);
  scene.images[1].id = scene.images[0].id;
  EXPECT_THROW(MeasureAutomatically(scene.images, scene.known), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::measure
