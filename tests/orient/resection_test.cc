#include "rtcal/orient/resection.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"

#include "orient_scene.h"

namespace rtcal::orient {
namespace {

using ::testing::HasSubstr;
using testing::kNoiseFreeRelative;
using testing::LookAt;
using testing::Project;
using testing::TestCamera;

const Rigid3d& TruePose() {
  static const Rigid3d pose = LookAt({2.0, -14.0, 2.5}, {0.3, 0.2, 3.0});
  return pose;
}

std::vector<ResectionPoint> Control(int count, double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<ResectionPoint> points;
  int id = 0;
  for (const Eigen::Vector3d& point :
       testing::PointCloud(count, {0.0, 0.0, 3.0}, {4.0, 2.0, 2.0}, rng)) {
    Eigen::Vector2d xy = Project(TestCamera(), TruePose(), point);
    if (sigma_m > 0.0) xy += Eigen::Vector2d(noise(rng), noise(rng));
    points.push_back({"p" + std::to_string(id++), point, {xy, sigma_m > 0.0 ? sigma_m : 1e-6}});
  }
  return points;
}

void ExpectPose(const ResectionResult& result, double centre_tolerance_m,
                double angle_tolerance_rad) {
  EXPECT_LT((result.centre_in_world - TruePose().OriginOfBInA()).norm(), centre_tolerance_m);
  EXPECT_LT(testing::RotationAngle(result.cam_from_world.rotation, TruePose().rotation),
            angle_tolerance_rad);
}

// 3,000 points too: the start's three-point candidates are drawn, not chosen from a list of every
// triple, which held n³/6 entries (4.5e9, 54 GB, for 3,000; minutes for a network image of 2,000
// targets).
TEST(Resect, NoiseFreeControlRecoversThePose) {
  for (const int count : {12, 3000}) {
    std::mt19937 rng(21);
    const ResectionResult result = Resect(TestCamera(), Control(count, 0.0, rng));
    const double distance = TruePose().OriginOfBInA().norm();
    ExpectPose(result, kNoiseFreeRelative * distance, kNoiseFreeRelative);
    EXPECT_EQ(result.summary.redundancy, 2 * count - 6);
  }
}

TEST(Resect, CoplanarControlIsEnough) {
  std::mt19937 rng(22);
  std::vector<ResectionPoint> points = Control(8, 0.0, rng);
  for (ResectionPoint& point : points) {
    point.point_in_world.y() = 0.0;  // all on the plane y = 0, facing the camera
    point.image.point_in_image_m = Project(TestCamera(), TruePose(), point.point_in_world);
  }
  ExpectPose(Resect(TestCamera(), points), kNoiseFreeRelative * 15.0, kNoiseFreeRelative);
}

TEST(Resect, NoisyControlGivesConsistentSigma0AndStandardErrors) {
  std::mt19937 rng(23);
  const double sigma_m = 3e-6;  // 3 µm on the plate
  double weighted_square_sum = 0.0;
  int redundancy = 0;
  double normalised_centre_error_squares = 0.0;
  constexpr int kTrials = 100;
  for (int trial = 0; trial < kTrials; ++trial) {
    const ResectionResult result = Resect(TestCamera(), Control(15, sigma_m, rng));
    weighted_square_sum += std::pow(result.summary.sigma0, 2) * result.summary.redundancy;
    redundancy += result.summary.redundancy;
    const Eigen::Vector3d error = result.centre_in_world - TruePose().OriginOfBInA();
    normalised_centre_error_squares += error.cwiseQuotient(result.centre_sigma_m).squaredNorm();
  }
  EXPECT_GT(weighted_square_sum, ChiSquareQuantile(0.005, redundancy));
  EXPECT_LT(weighted_square_sum, ChiSquareQuantile(0.995, redundancy));
  // Each normalised centre coordinate is N(0, 1) when the standard errors are right: the sum of
  // 300 squares is χ²(300) (marginals, so the test is on each axis's sigma, not their correlation).
  EXPECT_GT(normalised_centre_error_squares, ChiSquareQuantile(0.005, 3 * kTrials));
  EXPECT_LT(normalised_centre_error_squares, ChiSquareQuantile(0.995, 3 * kTrials));
}

TEST(Resect, RansacRejectsThirtyPercentOutliers) {
  std::mt19937 rng(24);
  const double sigma_m = 2e-6;
  std::vector<ResectionPoint> points = Control(40, sigma_m, rng);
  std::uniform_real_distribution<double> wrong(-0.03, 0.03);
  std::vector<bool> is_outlier(points.size(), false);
  for (std::size_t i = 0; i < points.size(); i += 10) {
    for (std::size_t j = i; j < i + 3; ++j) {  // 3 of every 10
      points[j].image.point_in_image_m +=
          Eigen::Vector2d(wrong(rng), wrong(rng)) + Eigen::Vector2d::Constant(1e-3);
      is_outlier[j] = true;
    }
  }
  ResectionOptions options;
  options.use_ransac = true;
  options.ransac_threshold_m = 4.0 * sigma_m;
  const ResectionResult result = Resect(TestCamera(), points, options);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (is_outlier[i]) {
      EXPECT_FALSE(result.inliers[i]) << points[i].id;
    }
  }
  // Within 4 of its own standard errors of the truth (noise-limited, not outlier-limited).
  const Eigen::Vector3d error = result.centre_in_world - TruePose().OriginOfBInA();
  EXPECT_LT(error.cwiseQuotient(result.centre_sigma_m).cwiseAbs().maxCoeff(), 4.0);
  EXPECT_TRUE(result.summary.chi_square_passed);
  // Without RANSAC the outliers ruin the variance factor, and a start held to a σ0 limit refuses
  // itself.
  EXPECT_FALSE(Resect(TestCamera(), points).summary.chi_square_passed);
  ResectionOptions strict;
  strict.max_sigma0 = kNetworkStartMaxSigma0;
  EXPECT_THAT([&] { Resect(TestCamera(), points, strict); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("the best start leaves σ0 = ")));
}

TEST(Resect, FourPointsGiveThePoseInEveryOrder) {
  // The minimal case, where one PnP solver's answer depends on the points' order: every one of
  // the 24 orders of four control points gives the true pose.
  std::mt19937 rng(26);
  std::vector<ResectionPoint> points = Control(4, 0.0, rng);
  std::vector<int> order{0, 1, 2, 3};
  const double distance = TruePose().OriginOfBInA().norm();
  do {
    std::vector<ResectionPoint> ordered;
    for (const int i : order) ordered.push_back(points[static_cast<std::size_t>(i)]);
    SCOPED_TRACE(::testing::PrintToString(order));
    ExpectPose(Resect(TestCamera(), ordered), 1e-6 * distance, 1e-6);
  } while (std::next_permutation(order.begin(), order.end()));
}

TEST(Resect, AGrossBlunderAmongFewPointsRefusesTheStart) {
  std::mt19937 rng(27);
  const double sigma_m = 2e-6;
  std::vector<ResectionPoint> points = Control(6, sigma_m, rng);
  points[2].image.point_in_image_m += Eigen::Vector2d(4e-3, -3e-3);  // 2000 sigmas
  ResectionOptions options;
  options.max_sigma0 = kNetworkStartMaxSigma0;
  EXPECT_THAT([&] { Resect(TestCamera(), points, options); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("on the 6 points")));
}

TEST(Resect, TooFewPointsAreAnError) {
  std::mt19937 rng(25);
  EXPECT_THAT([&] { Resect(TestCamera(), Control(3, 0.0, rng)); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("at least 4 control points")));
}

TEST(Resect, CollinearControlIsAnError) {
  std::vector<ResectionPoint> points;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d point(-2.0 + 0.8 * i, 0.1 * i, 3.0 + 0.2 * i);
    points.push_back(
        {"c" + std::to_string(i), point, {Project(TestCamera(), TruePose(), point), 1e-6}});
  }
  EXPECT_THAT([&] { Resect(TestCamera(), points); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("collinear")));
}

}  // namespace
}  // namespace rtcal::orient
