// The box grid of the panel layouts (src/surface/box_grid.h, private) against testing every box.
#include "surface/box_grid.h"

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rtcal::surface {
namespace {

using Box = Eigen::AlignedBox2d;

std::vector<int> MeetingByScan(const std::vector<Box>& boxes, const Box& box) {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
    if (!boxes[k].isEmpty() && boxes[k].max().allFinite() && boxes[k].min().allFinite() &&
        boxes[k].intersects(box)) {
      out.push_back(k);
    }
  }
  return out;
}

std::vector<int> HoldingByScan(const std::vector<Box>& boxes, const Eigen::Vector2d& p) {
  return MeetingByScan(boxes, Box(p, p));
}

Box RandomBox(std::mt19937& rng, double extent, double size) {
  std::uniform_real_distribution<double> at(-extent, extent);
  std::uniform_real_distribution<double> side(0, size);
  const Eigen::Vector2d low(at(rng), at(rng));
  return Box(low, low + Eigen::Vector2d(side(rng), side(rng)));
}

// Queries of boxes and points, inside and beyond the indexed boxes, against the scan.
void ExpectAsTheScan(const std::vector<Box>& boxes, std::mt19937& rng, double extent, double size) {
  const BoxGrid grid(boxes);
  ASSERT_EQ(grid.size(), static_cast<int>(boxes.size()));
  for (int q = 0; q < 400; ++q) {
    const Box query = RandomBox(rng, 1.5 * extent, q % 10 == 0 ? 3 * extent : size);
    EXPECT_EQ(grid.Meeting(query), MeetingByScan(boxes, query)) << "query " << q;
    const Eigen::Vector2d p = query.min();
    EXPECT_EQ(grid.Holding(p), HoldingByScan(boxes, p)) << "point " << q;
  }
  // Every box finds itself and those it meets; its corner is held by those holding it.
  for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
    if (grid.box(k).isEmpty()) continue;
    EXPECT_EQ(grid.Meeting(boxes[k]), MeetingByScan(boxes, boxes[k])) << "box " << k;
    EXPECT_EQ(grid.Holding(boxes[k].max()), HoldingByScan(boxes, boxes[k].max())) << "box " << k;
  }
}

TEST(BoxGrid, FindsWhatAScanFindsAmongSmallAndLargeBoxes) {
  std::mt19937 rng(20261225);
  std::vector<Box> boxes;
  for (int k = 0; k < 2000; ++k) boxes.push_back(RandomBox(rng, 50, 2));
  // A few that span most of the others, as a full ring around a dish's panels does.
  for (int k = 0; k < 20; ++k) boxes.insert(boxes.begin() + 97 * k, RandomBox(rng, 50, 100));
  ExpectAsTheScan(boxes, rng, 50, 2);
}

TEST(BoxGrid, ConcentricBoxesAreGatheredOnceEach) {
  // Nested boxes, each spanning the ones before: the grid is made coarse, answers stay exact.
  std::vector<Box> boxes;
  for (int k = 1; k <= 500; ++k) boxes.emplace_back(Eigen::Vector2d(-k, -k), Eigen::Vector2d(k, k));
  std::mt19937 rng(3);
  ExpectAsTheScan(boxes, rng, 500, 5);
}

TEST(BoxGrid, LeavesOutEmptyAndNonFiniteBoxesAndCopesWithDegenerateExtents) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Box> boxes{Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), Box(),
                         Box(Eigen::Vector2d(nan, 0), Eigen::Vector2d(1, 1)),
                         Box(Eigen::Vector2d(-inf, 0), Eigen::Vector2d(1, 1)),
                         Box(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(2, 2))};
  const BoxGrid grid(boxes);
  EXPECT_EQ(grid.Meeting(Box(Eigen::Vector2d(0.8, 0.8), Eigen::Vector2d(0.9, 0.9))),
            (std::vector<int>{0, 4}));
  EXPECT_EQ(grid.Holding({1.5, 1.5}), std::vector<int>{4});
  EXPECT_TRUE(grid.Holding({nan, 0}).empty());
  EXPECT_TRUE(grid.Meeting(Box()).empty());
  EXPECT_TRUE(BoxGrid({Box(), Box()}).Holding({0, 0}).empty());

  // All boxes one point; all on one line; an extent beyond what a double's difference holds.
  std::mt19937 rng(11);
  ExpectAsTheScan(std::vector<Box>(50, Box(Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 2))), rng, 2,
                  1);
  std::vector<Box> line;
  for (int k = 0; k < 300; ++k) line.emplace_back(Eigen::Vector2d(k, 0), Eigen::Vector2d(k + 2, 0));
  ExpectAsTheScan(line, rng, 300, 3);
  const double huge = 1e308;
  const std::vector<Box> far{Box(Eigen::Vector2d(-huge, -huge), Eigen::Vector2d(-huge, -huge)),
                             Box(Eigen::Vector2d(huge, huge), Eigen::Vector2d(huge, huge)),
                             Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1))};
  const BoxGrid far_grid(far);
  EXPECT_EQ(far_grid.Holding({huge, huge}), std::vector<int>{1});
  EXPECT_EQ(far_grid.Holding({0.5, 0.5}), std::vector<int>{2});
  EXPECT_EQ(far_grid.Meeting(Box(Eigen::Vector2d(-huge, -huge), Eigen::Vector2d(huge, huge))),
            (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace rtcal::surface
