// Target definitions: names, boards, known coordinates and the errors a user sees.

#include "rtcal/targets/target_field.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/targets/image_targets.h"
#include "rtcal/targets/tag_renderer.h"

#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

TEST(TargetField, BoardGivesCornersInTheBoardFrame) {
  const TargetField field = ParseTargetField(R"(
rtcal_targets: 1
name: board
tag_size: {value: 30, unit: mm}
measure: corners
coordinates: {unit: mm}
board: {columns: 3, rows: 2, first_id: 10, pitch: {value: 45, unit: mm}, origin: [1, 2, 3]}
tags:
  - {id: 12, corner_points: [A, B, C, D]}
)",
                                             "board.yaml");
  EXPECT_EQ(field.family, "tag36h11");
  EXPECT_DOUBLE_EQ(field.tag_size_m, 0.030);
  ASSERT_EQ(field.tags.size(), 6u);
  const FieldTag& t15 = field.tags.at(15);  // row 1, column 2
  EXPECT_TRUE(t15.centre_m->isApprox(Eigen::Vector3d(0.001 + 0.09, 0.002 + 0.045, 0.003)));
  // Corner 0 top-left (−x, −y), 2 bottom-right.
  EXPECT_TRUE((*t15.corners_m)[0].isApprox(*t15.centre_m + Eigen::Vector3d(-0.015, -0.015, 0)));
  EXPECT_TRUE((*t15.corners_m)[2].isApprox(*t15.centre_m + Eigen::Vector3d(0.015, 0.015, 0)));
  EXPECT_EQ(t15.corner_points[3], "T15-3");
  EXPECT_EQ(field.tags.at(12).corner_points[1], "B");
  const auto known = field.KnownPoints();
  EXPECT_EQ(known.size(), 24u);  // corners only
  // A tag not on the board still gets default names (only_listed is false).
  ASSERT_TRUE(field.Tag(99));
  EXPECT_EQ(field.Tag(99)->corner_points[0], "T99-0");
}

TEST(TargetField, ListedTagsNamesAndLeftHandedCoordinates) {
  const TargetField field = ParseTargetField(R"(
rtcal_targets: 1
name: dish
tag_size: {value: 0.2, unit: m}
only_listed: true
coordinates: {unit: m, handedness: left, sigma: {value: 1, unit: mm}}
tags:
  - {id: 0, point: C, centre: [1, 2, 3]}
  - {id: 5, point: G7}
)",
                                             "dish.yaml");
  EXPECT_EQ(field.Tag(0)->centre_point, "C");
  EXPECT_TRUE(field.Tag(0)->centre_m->isApprox(Eigen::Vector3d(1, -2, 3)));
  EXPECT_FALSE(field.Tag(1).has_value());
  EXPECT_DOUBLE_EQ(field.sigma_m, 0.001);
  ASSERT_EQ(field.KnownPoints().size(), 1u);
}

void ExpectError(const std::string& yaml, const std::string& fragment, int line) {
  try {
    ParseTargetField(yaml, "bad.yaml");
    FAIL() << "no error for: " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.location().file, "bad.yaml");
    EXPECT_EQ(e.location().line, line) << e.what();
  }
}

TEST(TargetField, ErrorsNameFileLineAndField) {
  const std::string head = "rtcal_targets: 1\nname: x\n";
  ExpectError(head + "tag_size: {value: 3, unit: cm}\n", "tag_size.unit must be one of", 3);
  ExpectError(head + "tag_size: {value: 3, unit: mm}\nfamily: tag99\n", "family is not an apriltag",
              4);
  ExpectError(head + "tag_size: {value: 3, unit: mm}\ntags:\n  - {id: 587}\n",
              "tags[0].id must be a tag id of tag36h11 (0 … 586), got 587", 5);
  ExpectError(head + "tag_size: {value: 3, unit: mm}\ntags:\n  - {id: 1}\n  - {id: 1}\n",
              "repeats tag id 1", 6);
  ExpectError(head +
                  "tag_size: {value: 3, unit: mm}\ntags:\n  - {id: 1, point: P}\n"
                  "  - {id: 2, point: P}\n",
              "names point 'P' twice (tags 1 and 2)", 1);
  ExpectError(head + "tag_size: {value: 3, unit: mm}\npoint_names: {centre: P}\n",
              "must contain {id}", 4);
  ExpectError(head + "tag_size: {value: 3, unit: mm}\nsize: 3\n", "size is not a known field", 4);
  ExpectError(head +
                  "tag_size: {value: 3, unit: mm}\ncoordinates: {unit: mm}\n"
                  "board: {columns: 2, rows: 2, pitch: {value: 40, unit: mm}}\n"
                  "tags:\n  - {id: 1, centre: [0, 0, 0]}\n",
              "is on the board", 7);
  // 65536 × 65536 wrapped to 0 in an int, passed the family's bound, and set 4·10⁹ tags.
  ExpectError(head +
                  "tag_size: {value: 3, unit: mm}\n"
                  "board: {columns: 65536, rows: 65536, pitch: {value: 40, unit: mm}}\n",
              "needs ids 0 … 4294967295, beyond the family's 586", 4);
}

TEST(TargetField, DotsAndScaleBarsRead) {
  const TargetField field =
      ReadTargetField(std::string(RTCAL_SOURCE_DIR) +
                      "/tests/fuzz/seeds/target_field/dish-dots-and-scale-bars.yaml");
  ASSERT_TRUE(field.dots);
  EXPECT_DOUBLE_EQ(field.dots->diameter_m, 0.012);
  EXPECT_EQ(field.dots->detector.method, DotCentreMethod::kEllipseFit);
  EXPECT_DOUBLE_EQ(field.dots->detector.min_diameter_px, 4.0);
  EXPECT_DOUBLE_EQ(field.dots->detector.max_ellipse_rms_px, 0.3);
  EXPECT_EQ(field.dots->PointName(17), "D17");
  ASSERT_EQ(field.scale_bars.size(), 2u);
  EXPECT_EQ(field.scale_bars[0].from, "BAR1A");
  EXPECT_DOUBLE_EQ(field.scale_bars[0].length_m, 1.50012);
  EXPECT_DOUBLE_EQ(field.scale_bars[0].sigma_m, 5e-5);
  EXPECT_EQ(field.scale_bars[1].to, "C6");  // a tag not listed, by the default pattern

  // Without the optional sections a field has no dots and no bars.
  const TargetField plain =
      ParseTargetField("rtcal_targets: 1\nname: x\ntag_size: {value: 3, unit: mm}\n", "x.yaml");
  EXPECT_FALSE(plain.dots);
  EXPECT_TRUE(plain.scale_bars.empty());
}

TEST(TargetField, DotAndScaleBarErrorsNameFileLineAndField) {
  const std::string head = "rtcal_targets: 1\nname: x\ntag_size: {value: 3, unit: mm}\n";
  ExpectError(head + "dots: {centre: ellipse-fit}\n", "dots.diameter", 4);
  ExpectError(head + "dots: {diameter: {value: 0, unit: mm}}\n", "dots.diameter.value must be > 0",
              4);
  ExpectError(head + "dots: {diameter: {value: 5, unit: mm}, centre: blob}\n",
              "dots.centre must be one of", 4);
  ExpectError(head + "dots: {diameter: {value: 5, unit: mm}, point_name: D}\n",
              "dots.point_name must contain {n}", 4);
  ExpectError(head +
                  "dots:\n  diameter: {value: 5, unit: mm}\n"
                  "  detector: {min_diameter_px: 10, max_diameter_px: 8}\n",
              "dots.detector.max_diameter_px must be > min_diameter_px", 6);
  ExpectError(head + "dots:\n  diameter: {value: 5, unit: mm}\n  detector: {min_contrast: 2}\n",
              "min_contrast must be < 1", 6);
  ExpectError(head + "dots:\n  diameter: {value: 5, unit: mm}\n  detector: {speed: 2}\n",
              "speed is not a known field", 6);
  const std::string bar = "length: {value: 1, unit: m}, sigma: {value: 1, unit: mm}}\n";
  ExpectError(head + "scale_bars:\n  - {from: T1, to: Q, " + bar,
              "scale_bars[0].to must name a measured point of the field's tags, got 'Q'", 5);
  ExpectError(head + "scale_bars:\n  - {from: T1, to: T1, " + bar, "must differ", 5);
  ExpectError(head + "scale_bars:\n  - {from: T1, to: T1-0, " + bar, "got 'T1-0'", 5);
  ExpectError(head +
                  "scale_bars:\n  - {from: T1, to: T2, length: {value: -1, unit: m}, "
                  "sigma: {value: 1, unit: mm}}\n",
              "scale_bars[0].length.value must be > 0", 5);
  ExpectError(head + "scale_bars:\n  - {from: T1, to: T2, length: {value: 1, unit: m}}\n",
              "scale_bars[0].sigma", 5);
  ExpectError(head + "scale_bars: {from: T1}\n", "must be a list of scale bars", 4);
  ExpectError(head + "only_listed: true\nscale_bars:\n  - {from: T1, to: T2, " + bar, "got 'T1'",
              6);
}

TEST(MeasureTargets, DuplicatesUnknownTagsAndEmptyImagesAreLeftOutWithWarnings) {
  // Tags 1 (twice), 2 and 3 on a plane; the field lists 1 and 2 only.
  std::vector<SceneTag> tags = TagsOnPlane(4, 1, 0, 0.045, 0.030);
  tags[0].id = 1;
  tags[3].id = 3;
  tags[2].id = 2;
  tags[1].id = 1;
  TagRenderCamera camera{
      testing::TestModel(), testing::TestSensor(),
      testing::LookAt({0.07, 0.0, -0.5}, {0.07, 0, 0}, -Eigen::Vector3d::UnitY())};
  const RenderedTags rendered = RenderTags(tags, camera);
  const TargetField field = ParseTargetField(R"(
rtcal_targets: 1
name: three
tag_size: {value: 30, unit: mm}
measure: centre_and_corners
only_listed: true
tags: [{id: 1, point: ONE}, {id: 2, point: TWO}]
)",
                                             "three.yaml");
  const TagDetector detector;
  const ImageTargets found = MeasureTargets(rendered.image, field, detector);
  EXPECT_EQ(found.tags_detected, 4);
  ASSERT_EQ(found.tag_quads_px.size(), 4u);  // every tag decoded, the left-out ones too
  for (const auto& quad : found.tag_quads_px) {
    const auto it = std::find_if(rendered.tags.begin(), rendered.tags.end(), [&](const auto& t) {
      return (t.corners_px[0] - quad[0]).norm() < 0.5;
    });
    EXPECT_NE(it, rendered.tags.end());
  }
  ASSERT_EQ(found.points.size(), 5u);  // tag 2: centre and four corners
  EXPECT_EQ(found.points[0].point_id, "TWO");
  EXPECT_EQ(found.points[1].point_id, "T2-0");
  EXPECT_LT((found.points[0].pixel - rendered.tags[2].centre_px).norm(), 0.1);
  EXPECT_GT(found.points[0].sigma_px, 0.0);
  ASSERT_EQ(found.warnings.size(), 2u);
  EXPECT_NE(found.warnings[0].find("tag 1 is seen 2 times"), std::string::npos);
  EXPECT_NE(found.warnings[1].find("tag 3 is not in the target field"), std::string::npos);

  const ImageTargets none = MeasureTargets(GreyImage(200, 100, 0.5f), field, detector);
  EXPECT_TRUE(none.points.empty());
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_EQ(none.warnings[0], "no tag36h11 tags found");

  TagDetectorOptions other;
  other.family = "tag25h9";
  EXPECT_THROW(MeasureTargets(rendered.image, field, TagDetector(other)), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::targets

namespace rtcal::targets {
namespace {

TEST(TargetField, BundledBoardReads) {
  const TargetField field =
      ReadTargetField(std::string(RTCAL_SOURCE_DIR) + "/calib/targets/board-10x7-30mm.yaml");
  EXPECT_EQ(field.tags.size(), 70u);
  EXPECT_EQ(field.KnownPoints().size(), 280u);
  EXPECT_TRUE(field.tags.at(69).centre_m->isApprox(Eigen::Vector3d(0.36, 0.24, 0.0)));
}

}  // namespace
}  // namespace rtcal::targets
