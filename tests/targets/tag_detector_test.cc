// The detector's contract: corner numbering, families, image files of every depth, bad input.

#include "rtcal/targets/tag_detector.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/error.h"
#include "rtcal/targets/grey_image.h"
#include "rtcal/targets/tag_renderer.h"

#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

namespace fs = std::filesystem;

// One upright tag straight in front of the camera (x right, y down in the image as printed).
RenderedTags UprightTag(const std::string& family, int id, double roll_rad = 0.0) {
  SceneTag tag;
  tag.id = id;
  tag.size_m = 0.05;
  TagRenderCamera camera{
      camera::CollinearityModel::Ideal(8e-3), testing::TestSensor(),
      testing::LookAt({0.01, 0.0, -0.5}, {0, 0, 0}, -Eigen::Vector3d::UnitY(), roll_rad)};
  TagRenderOptions options;
  options.family = family;
  options.blur_sigma_px = 0.5;
  return RenderTags({tag}, camera, options);
}

TEST(TagDetector, CornersAreNumberedAsPrintedFromTopLeftClockwise) {
  const RenderedTags rendered = UprightTag("tag36h11", 7);
  const TagTruth& truth = rendered.tags[0];
  ASSERT_TRUE(truth.visible);
  // Upright and unrolled: corner 0 top-left, 1 top-right, 2 bottom-right, 3 bottom-left.
  EXPECT_LT(truth.corners_px[0].x(), truth.corners_px[1].x());
  EXPECT_LT(truth.corners_px[1].y(), truth.corners_px[2].y());
  EXPECT_GT(truth.corners_px[2].x(), truth.corners_px[3].x());
  for (CornerRefinement refinement :
       {CornerRefinement::kNone, CornerRefinement::kCornerSubPix, CornerRefinement::kEdgeLines}) {
    TagDetectorOptions options;
    options.refinement = refinement;
    const auto found = TagDetector(options).Detect(rendered.image);
    ASSERT_EQ(found.size(), 1u) << CornerRefinementName(refinement);
    EXPECT_EQ(found[0].id, 7);
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT((found[0].corners_px[k] - truth.corners_px[k]).norm(), 0.5)
          << CornerRefinementName(refinement) << " corner " << k;
    }
    EXPECT_LT((found[0].centre_px - truth.centre_px).norm(), 0.5);
  }
}

TEST(TagDetector, NumberingFollowsTheTagWhenTheCameraRolls) {
  const RenderedTags rendered = UprightTag("tag36h11", 3, 2.0);  // about 115° of roll
  const auto found = TagDetector().Detect(rendered.image);
  ASSERT_EQ(found.size(), 1u);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((found[0].corners_px[k] - rendered.tags[0].corners_px[k]).norm(), 0.1) << k;
}

TEST(TagDetector, OtherFamiliesBySelection) {
  for (const char* family : {"tag25h9", "tag16h5", "tagStandard41h12"}) {
    const RenderedTags rendered = UprightTag(family, 2);
    TagDetectorOptions options;
    options.family = family;
    const auto found = TagDetector(options).Detect(rendered.image);
    ASSERT_EQ(found.size(), 1u) << family;
    EXPECT_EQ(found[0].id, 2) << family;
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((found[0].corners_px[k] - rendered.tags[0].corners_px[k]).norm(), 0.1)
          << family << " corner " << k;
    // tag36h11 does not read another family's tags.
    EXPECT_TRUE(TagDetector().Detect(rendered.image).empty()) << family;
  }
}

TEST(TagDetector, RejectsUnknownFamiliesAndOptions) {
  TagDetectorOptions options;
  options.family = "tag99h1";
  EXPECT_THROW(TagDetector{options}, InvalidArgumentError);
  options = {};
  options.decimate = 0.5;
  EXPECT_THROW(TagDetector{options}, InvalidArgumentError);
  options = {};
  options.max_bit_errors = 4;
  EXPECT_THROW(TagDetector{options}, InvalidArgumentError);
  EXPECT_THROW(TagDetector().Detect(GreyImage()), InvalidArgumentError);
}

TEST(TagDetector, ReadsEightAndSixteenBitGreyAndColourFiles) {
  const RenderedTags rendered = UprightTag("tag36h11", 11);
  const fs::path dir = fs::temp_directory_path() / "rtcal_targets_files";
  fs::create_directories(dir);
  WriteGreyImage(dir / "grey8.png", rendered.image, 8);
  // A dim 16-bit image (12 bits used, as raw files from many cameras).
  GreyImage dim = rendered.image;
  for (float& v : dim.values) v *= 4095.0f / 65535.0f;
  WriteGreyImage(dir / "grey16.tif", dim, 16);
  cv::Mat colour;
  cv::Mat grey8 = cv::imread((dir / "grey8.png").string(), cv::IMREAD_GRAYSCALE);
  cv::cvtColor(grey8, colour, cv::COLOR_GRAY2BGR);
  cv::imwrite((dir / "colour.png").string(), colour);
  for (const char* name : {"grey8.png", "grey16.tif", "colour.png"}) {
    const GreyImage image = ReadGreyImage(dir / name);
    EXPECT_EQ(image.width_px, 1280) << name;
    const auto found = TagDetector().Detect(image);
    ASSERT_EQ(found.size(), 1u) << name;
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((found[0].corners_px[k] - rendered.tags[0].corners_px[k]).norm(), 0.1) << name;
  }
  std::ofstream(dir / "not-an-image.png") << "hello";
  EXPECT_THROW(ReadGreyImage(dir / "not-an-image.png"), InputError);
  try {
    ReadGreyImage(dir / "missing.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
    EXPECT_EQ(e.location().file, (dir / "missing.png").string());
  }
  fs::remove_all(dir);
}

TEST(TagRenderer, TruthIsTheModelsProjection) {
  // The truth is the projection; going back through the model finds the corner's ray again to
  // rounding, which is what "known to 1e-6 px" rests on.
  const auto model = testing::TestModel();
  const auto sensor = testing::TestSensor();
  TagRenderCamera camera{model, sensor,
                         testing::LookAt({0.3, -0.1, -0.8}, testing::AccuracyBoardCentre(),
                                         -Eigen::Vector3d::UnitY(), 0.3)};
  TagRenderOptions options;
  options.supersampling = 1;
  const auto tags = testing::AccuracyBoard();
  const RenderedTags rendered = RenderTags(tags, camera, options);
  for (std::size_t i = 0; i < tags.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const auto ray = model.CamFromImage(sensor.ImageFromPixel(rendered.tags[i].corners_px[k]));
      ASSERT_TRUE(ray.ok());
      const Eigen::Vector3d in_cam = camera.cam_from_world * tags[i].CornerInWorld(k);
      const Eigen::Vector3d back = ray.ray_in_cam * in_cam.z();
      EXPECT_LT((back - in_cam).norm() / in_cam.z() * model.c_m() / sensor.pitch_x_m(), 1e-6);
    }
  }
}

}  // namespace
}  // namespace rtcal::targets
