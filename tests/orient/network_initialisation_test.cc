#include "rtcal/orient/network_initialisation.h"

#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"

#include "orient_scene.h"

namespace rtcal::orient {
namespace {

using ::testing::HasSubstr;
using testing::kNoiseFreeRelative;

struct Network {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  std::vector<NetworkImage> images;
};

// Four stations around a 8 × 4 × 4 m object, every point seen in every image.
Network MakeNetwork(int count, std::mt19937& rng) {
  Network network;
  const Eigen::Vector3d target(0.0, 0.0, 3.0);
  network.poses = {
      testing::LookAt({-5.0, -15.0, 1.5}, target), testing::LookAt({5.0, -15.0, 2.0}, target),
      testing::LookAt({-12.0, -9.0, 4.0}, target), testing::LookAt({12.0, -10.0, 3.0}, target)};
  network.points = testing::PointCloud(count, target, {4.0, 2.0, 2.0}, rng);
  for (std::size_t k = 0; k < network.poses.size(); ++k) {
    NetworkImage image{"img" + std::to_string(k), testing::TestCamera(), {}};
    for (std::size_t i = 0; i < network.points.size(); ++i) {
      image.measurements.push_back(
          {"p" + std::to_string(i),
           {testing::Project(image.camera, network.poses[k], network.points[i]), 1e-6}});
    }
    network.images.push_back(image);
  }
  return network;
}

TEST(InitialiseNetwork, ControlledNetworkIsDeterminedAndTheRestListed) {
  std::mt19937 rng(51);
  Network network = MakeNetwork(30, rng);
  std::vector<NetworkControlPoint> control;
  for (std::size_t i = 0; i < 6; ++i) {
    control.push_back({"p" + std::to_string(i), network.points[i]});
  }
  // Only image 0 sees the lone point; a fifth image sees only three points.
  network.images[0].measurements.push_back(
      {"lone",
       {testing::Project(network.images[0].camera, network.poses[0], {0.5, 0.5, 3.5}), 1e-6}});
  NetworkImage sparse{"sparse", testing::TestCamera(), {}};
  for (std::size_t i = 10; i < 13; ++i) {
    sparse.measurements.push_back({"p" + std::to_string(i), {{0.001 * i, 0.0}, 1e-6}});
  }
  network.images.push_back(sparse);

  const NetworkInitialisation start = InitialiseNetwork(network.images, control);
  EXPECT_FALSE(start.model_frame_only);
  for (std::size_t k = 0; k < network.poses.size(); ++k) {
    const Rigid3d& pose = start.cam_from_world.at("img" + std::to_string(k));
    EXPECT_LT((pose.OriginOfBInA() - network.poses[k].OriginOfBInA()).norm(),
              kNoiseFreeRelative * network.poses[k].OriginOfBInA().norm());
  }
  for (std::size_t i = 0; i < network.points.size(); ++i) {
    EXPECT_LT((start.points_in_world.at("p" + std::to_string(i)) - network.points[i]).norm(),
              kNoiseFreeRelative * network.points[i].norm());
  }
  ASSERT_EQ(start.undetermined.size(), 2u);
  EXPECT_EQ(start.undetermined[0].id, "sparse");
  EXPECT_THAT(start.undetermined[0].reason, HasSubstr("sees 3 known points, needs 4"));
  EXPECT_EQ(start.undetermined[1].id, "lone");
  EXPECT_THAT(start.undetermined[1].reason, HasSubstr("seen in 1 oriented images, needs 2"));
}

TEST(InitialiseNetwork, WithoutControlTheModelFrameCarriesTheNetwork) {
  std::mt19937 rng(52);
  const Network network = MakeNetwork(25, rng);
  const NetworkInitialisation start = InitialiseNetwork(network.images, {});
  EXPECT_TRUE(start.model_frame_only);
  EXPECT_EQ(start.cam_from_world.size(), network.images.size());
  EXPECT_EQ(start.points_in_world.size(), network.points.size());
  EXPECT_TRUE(start.undetermined.empty());
  // Shape: ratios of distances are those of the truth.
  const double truth_ratio = (network.points[0] - network.points[1]).norm() /
                             (network.points[2] - network.points[3]).norm();
  const double ratio = (start.points_in_world.at("p0") - start.points_in_world.at("p1")).norm() /
                       (start.points_in_world.at("p2") - start.points_in_world.at("p3")).norm();
  EXPECT_NEAR(ratio, truth_ratio, kNoiseFreeRelative * truth_ratio);
}

TEST(InitialiseNetwork, NothingToStartFromIsAnError) {
  std::vector<NetworkImage> images = {{"a", testing::TestCamera(), {}},
                                      {"b", testing::TestCamera(), {}}};
  EXPECT_THAT([&] { InitialiseNetwork(images, {}); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("nothing can be oriented")));
  images[1].id = "a";
  EXPECT_THROW(InitialiseNetwork(images, {}), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::orient
