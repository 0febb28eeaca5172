#include "rtcal/orient/intersection.h"

#include <cmath>
#include <random>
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

std::vector<IntersectionRay> Rays(const std::vector<Rigid3d>& cameras, const Eigen::Vector3d& point,
                                  double sigma_m, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<IntersectionRay> rays;
  for (const Rigid3d& cam_from_world : cameras) {
    Eigen::Vector2d xy = Project(TestCamera(), cam_from_world, point);
    if (rng != nullptr) xy += Eigen::Vector2d(noise(*rng), noise(*rng));
    rays.push_back({TestCamera(), cam_from_world, {xy, sigma_m}, ""});
  }
  return rays;
}

std::vector<Rigid3d> ThreeStations() {
  const Eigen::Vector3d target(0.0, 0.0, 3.0);
  return {LookAt({-6.0, -15.0, 1.5}, target), LookAt({6.0, -15.0, 1.6}, target),
          LookAt({0.0, -14.0, 6.0}, target)};
}

TEST(IntersectPoint, NoiseFreeRaysRecoverThePoint) {
  std::mt19937 rng(11);
  for (const Eigen::Vector3d& point :
       testing::PointCloud(20, {0.0, 0.0, 3.0}, {4.0, 2.0, 2.0}, rng)) {
    const IntersectionResult result = IntersectPoint(Rays(ThreeStations(), point, 1e-6, nullptr));
    EXPECT_LT((result.point_in_world - point).norm(), kNoiseFreeRelative * point.norm());
    EXPECT_LT(result.summary.sigma0, 1e-6);
    EXPECT_EQ(result.summary.redundancy, 3);
  }
}

TEST(IntersectPoint, NoisyRaysGiveAConsistentVarianceFactor) {
  // 300 points seen in 3 images each: Σ vᵀPv ~ χ²(300 · 3) when the sigmas are right.
  std::mt19937 rng(12);
  const double sigma_m = 2e-6;
  double weighted_square_sum = 0.0;
  int redundancy = 0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  const Eigen::Vector3d point(0.5, 0.3, 3.2);
  for (int trial = 0; trial < 300; ++trial) {
    const IntersectionResult result = IntersectPoint(Rays(ThreeStations(), point, sigma_m, &rng));
    weighted_square_sum += std::pow(result.summary.sigma0, 2) * result.summary.redundancy;
    redundancy += result.summary.redundancy;
    const Eigen::Vector3d error = result.point_in_world - point;
    scatter += error * error.transpose();
    predicted += result.covariance_m2;
  }
  EXPECT_GT(weighted_square_sum, ChiSquareQuantile(0.005, redundancy));
  EXPECT_LT(weighted_square_sum, ChiSquareQuantile(0.995, redundancy));
  // The covariance predicts the scatter: trace ratio near 1 (300 samples: ±15 % is > 3σ).
  EXPECT_NEAR(scatter.trace() / predicted.trace(), 1.0, 0.15);
}

TEST(IntersectPoint, NearParallelRaysAreAnError) {
  const Eigen::Vector3d point(0.0, 40.0, 3.0);
  const std::vector<Rigid3d> cameras = {LookAt({-0.1, -15.0, 1.5}, point),
                                        LookAt({0.1, -15.0, 1.5}, point)};
  EXPECT_THAT([&] { IntersectPoint(Rays(cameras, point, 1e-6, nullptr)); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("intersection angle")));
}

TEST(IntersectPoint, OneRayIsAnError) {
  const std::vector<Rigid3d> cameras = {ThreeStations()[0]};
  EXPECT_THAT(
      [&] {
        IntersectPoint(Rays(cameras, {0.0, 0.0, 3.0}, 1e-6, nullptr));
      },
      ::testing::ThrowsMessage<GeometryError>(HasSubstr("at least 2 rays")));
}

// A camera turned away from the point: the message names its ray by label, as the network
// initialisation labels them (the image), not by its place in the list.
TEST(IntersectPoint, APointBehindACameraNamesItsRay) {
  std::vector<IntersectionRay> rays = Rays(ThreeStations(), {0.0, 0.0, 3.0}, 1e-6, nullptr);
  const char* labels[] = {"image A", "image B", "image C"};
  for (std::size_t i = 0; i < rays.size(); ++i) rays[i].label = labels[i];
  rays[2].cam_from_world.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())) *
      rays[2].cam_from_world.rotation;
  rays[2].cam_from_world.translation =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()) * rays[2].cam_from_world.translation;
  EXPECT_THAT([&] { IntersectPoint(rays); },
              ::testing::ThrowsMessage<GeometryError>(
                  ::testing::ContainsRegex("behind the camera of image [ABC]")));
}

TEST(IntersectPoint, NonPositiveSigmaIsAnError) {
  std::vector<IntersectionRay> rays = Rays(ThreeStations(), {0.0, 0.0, 3.0}, 1e-6, nullptr);
  rays[1].image.sigma_m = 0.0;
  EXPECT_THROW(IntersectPoint(rays), InvalidArgumentError);
  // Positive but below a picometre: its weight would overflow the normal equations.
  rays[1].image.sigma_m = 1e-300;
  EXPECT_THAT([&] { IntersectPoint(rays); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("at least 1e-12")));
}

}  // namespace
}  // namespace rtcal::orient
