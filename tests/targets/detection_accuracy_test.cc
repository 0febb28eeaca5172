// Detection rate and corner/centre accuracy of the tag detector on rendered images with known
// truth, across blur and noise, for the three corner refinements. Prints the table that
// docs/targets.md quotes; asserts the accuracy the issue asks for in good conditions and that
// the edge refinement is the best of the three there.

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/targets/tag_detector.h"
#include "rtcal/targets/tag_renderer.h"

#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

using testing::AccuracyBoard;
using testing::AccuracyBoardCentre;
using testing::LookAt;

struct Errors {
  std::vector<double> corner_px;
  std::vector<double> centre_px;
  int visible = 0;
  int detected = 0;
  int false_ids = 0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

void Score(const RenderedTags& truth, const GreyImage& image, const TagDetector& detector,
           Errors* errors) {
  std::map<int, const TagTruth*> by_id;
  for (const auto& t : truth.tags) by_id[t.id] = &t;
  for (const auto& t : truth.tags) errors->visible += t.visible;
  for (const TagDetection& d : detector.Detect(image)) {
    const auto it = by_id.find(d.id);
    if (it == by_id.end() || !it->second->visible) {
      ++errors->false_ids;
      continue;
    }
    ++errors->detected;
    for (int k = 0; k < 4; ++k)
      errors->corner_px.push_back((d.corners_px[k] - it->second->corners_px[k]).norm());
    errors->centre_px.push_back((d.centre_px - it->second->centre_px).norm());
  }
}

// Three views of the board (about 45 px tags, 6 px cells), distortion included.
std::vector<RenderedTags> CleanViews() {
  TagRenderCamera camera{testing::TestModel(), testing::TestSensor(), {}};
  TagRenderOptions clean;
  clean.bit_depth = 0;  // the conditions quantise
  std::vector<RenderedTags> views;
  const Eigen::Vector3d target = AccuracyBoardCentre();
  camera.cam_from_world =
      LookAt(target + Eigen::Vector3d(0.35, -0.15, -0.95), target, -Eigen::Vector3d::UnitY(), 0.2);
  views.push_back(RenderTags(AccuracyBoard(), camera, clean));
  camera.cam_from_world =
      LookAt(target + Eigen::Vector3d(-0.3, 0.3, -0.9), target, -Eigen::Vector3d::UnitY(), -0.5);
  views.push_back(RenderTags(AccuracyBoard(), camera, clean));
  // Unrolled, nearly frontal: edges along the pixel rows and columns, the hard case for any
  // estimator that samples the edge at one phase to the pixel grid.
  camera.cam_from_world =
      LookAt(target + Eigen::Vector3d(0.0, 0.05, -1.0), target, -Eigen::Vector3d::UnitY(), 0.0);
  views.push_back(RenderTags(AccuracyBoard(), camera, clean));
  return views;
}

struct Condition {
  std::string name;
  double blur_px;
  double noise;
  double gradient = 0.0;
  double vignetting = 0.0;
  int bit_depth = 8;
};

TEST(TagDetector, AccuracyAcrossBlurAndNoise) {
  const std::vector<RenderedTags> views = CleanViews();
  std::vector<Condition> conditions;
  for (double blur : {0.0, 0.8, 1.5}) {
    for (double noise : {0.0, 0.01, 0.03}) {
      conditions.push_back(
          {fmt::format("blur {:.1f} px, noise {:.0f} %", blur, 100 * noise), blur, noise});
    }
  }
  conditions.push_back({"blur 0.8, noise 1 %, uneven light", 0.8, 0.01, 0.4, 0.3});
  conditions.push_back({"blur 0.8, noise 1 %, 16-bit", 0.8, 0.01, 0.0, 0.0, 16});

  const CornerRefinement methods[] = {CornerRefinement::kNone, CornerRefinement::kCornerSubPix,
                                      CornerRefinement::kEdgeLines};
  std::vector<TagDetector> detectors;
  for (CornerRefinement m : methods) {
    TagDetectorOptions options;
    options.refinement = m;
    detectors.emplace_back(options);
  }
  std::printf(
      "| condition | refinement | detected | corner median px | corner p95 px | centre "
      "median px | centre p95 px |\n|---|---|---|---|---|---|---|\n");
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    const Condition& condition = conditions[c];
    std::vector<GreyImage> images;
    for (std::size_t v = 0; v < views.size(); ++v) {
      GreyImage image = views[v].image;
      TagRenderOptions o;
      o.blur_sigma_px = condition.blur_px;
      o.noise_sigma = condition.noise;
      o.illumination_gradient = condition.gradient;
      o.vignetting = condition.vignetting;
      o.bit_depth = condition.bit_depth;
      o.seed = 100 * c + v;
      DegradeImage(image, o);
      images.push_back(std::move(image));
    }
    std::map<CornerRefinement, Errors> results;
    for (std::size_t m = 0; m < detectors.size(); ++m) {
      Errors& e = results[methods[m]];
      for (std::size_t v = 0; v < views.size(); ++v) Score(views[v], images[v], detectors[m], &e);
      std::printf("| %s | %s | %d/%d | %.4f | %.4f | %.4f | %.4f |\n", condition.name.c_str(),
                  CornerRefinementName(methods[m]), e.detected, e.visible,
                  Quantile(e.corner_px, 0.5), Quantile(e.corner_px, 0.95),
                  Quantile(e.centre_px, 0.5), Quantile(e.centre_px, 0.95));
      EXPECT_EQ(e.false_ids, 0) << condition.name;
    }
    const Errors& edge = results[CornerRefinement::kEdgeLines];
    SCOPED_TRACE(condition.name);
    // Every tag of these views is large and sharp enough to be found in every condition.
    EXPECT_GE(edge.detected, 0.95 * edge.visible);
    const double median = Quantile(edge.corner_px, 0.5);
    const double p95 = Quantile(edge.corner_px, 0.95);
    if (condition.blur_px <= 0.8 && condition.noise <= 0.01) {
      // The requirement for good conditions.
      EXPECT_LT(median, 0.05);
      EXPECT_LT(Quantile(edge.centre_px, 0.5), 0.05);
      EXPECT_LT(p95, 0.12);
      // Measurably better than apriltag alone and than cornerSubPix: why it is the default.
      EXPECT_LT(median, Quantile(results[CornerRefinement::kNone].corner_px, 0.5));
      EXPECT_LT(median, Quantile(results[CornerRefinement::kCornerSubPix].corner_px, 0.5));
    } else {
      EXPECT_LT(median, 0.12);
      EXPECT_LT(p95, 0.35);
    }
  }
}

}  // namespace
}  // namespace rtcal::targets

namespace rtcal::targets {
namespace {

// Where the edges are straight: with the camera known, the edge lines are fitted in the
// undistorted image. Lines fitted to the edges as the lens curves them put the corners out along
// the tag's diagonals (a bias that the views' noise-free, blurred rendering shows alone); with
// the camera the bias goes and the corners and centres come closer to the truth.
TEST(TagDetector, WithTheCameraKnownTheLensCurvatureOfTheEdgesBiasesNoCorner) {
  // Closer than CleanViews' (tags of about 100 px: the curvature across a tag grows as its
  // square), noise-free so that only the model's errors remain.
  std::vector<RenderedTags> views;
  for (int v = 0; v < 3; ++v) {
    TagRenderCamera camera{
        testing::TestModel(), testing::TestSensor(),
        LookAt(AccuracyBoardCentre() + Eigen::Vector3d(0.05 * v, -0.03 * v, -0.45),
               AccuracyBoardCentre(), -Eigen::Vector3d::UnitY(), 0.2 * v)};
    TagRenderOptions clean;
    clean.supersampling = 4;
    clean.bit_depth = 0;
    views.push_back(RenderTags(AccuracyBoard(), camera, clean));
  }
  struct Scores {
    double mean_outward_px = 0.0;
    double corner_rms_px = 0.0;
    double centre_rms_px = 0.0;
    int tags = 0;
  };
  const auto score = [&](const TagDetector& detector) {
    Scores s;
    double outward = 0.0, corner2 = 0.0, centre2 = 0.0;
    for (const RenderedTags& view : views) {
      GreyImage image = view.image;
      TagRenderOptions degrade;
      degrade.blur_sigma_px = 0.7;
      degrade.bit_depth = 0;
      DegradeImage(image, degrade);
      std::map<int, const TagTruth*> by_id;
      for (const TagTruth& t : view.tags) by_id[t.id] = &t;
      for (const TagDetection& d : detector.Detect(image)) {
        const TagTruth& t = *by_id.at(d.id);
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d error = d.corners_px[k] - t.corners_px[k];
          outward += error.dot((t.corners_px[k] - t.centre_px).normalized());
          corner2 += error.squaredNorm();
        }
        centre2 += (d.centre_px - t.centre_px).squaredNorm();
        ++s.tags;
      }
    }
    s.mean_outward_px = outward / (4 * s.tags);
    s.corner_rms_px = std::sqrt(corner2 / (4 * s.tags));
    s.centre_rms_px = std::sqrt(centre2 / s.tags);
    return s;
  };
  const Scores without = score(TagDetector{});
  TagDetectorOptions options;
  options.camera = DetectorCamera{testing::TestModel(), testing::TestSensor()};
  const Scores with = score(TagDetector{options});
  std::printf(
      "| camera | tags | mean outward px | corner rms px | centre rms px |\n|---|---|---|---|---|\n"
      "| unknown | %d | %+.4f | %.4f | %.4f |\n| known | %d | %+.4f | %.4f | %.4f |\n",
      without.tags, without.mean_outward_px, without.corner_rms_px, without.centre_rms_px,
      with.tags, with.mean_outward_px, with.corner_rms_px, with.centre_rms_px);
  ASSERT_EQ(with.tags, without.tags);
  ASSERT_GT(with.tags, 100);
  // The effect is there without the camera (a quarter of the edge fit's noise at 1 % noise)…
  EXPECT_GT(without.mean_outward_px, 0.004);
  // …and gone with it.
  EXPECT_LT(std::abs(with.mean_outward_px), 0.0015);
  EXPECT_LT(with.corner_rms_px, 0.5 * without.corner_rms_px);
  EXPECT_LT(with.centre_rms_px, 0.5 * without.centre_rms_px);
}

}  // namespace
}  // namespace rtcal::targets
