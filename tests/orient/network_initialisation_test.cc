#include "rtcal/orient/network_initialisation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/units.h"
#include "rtcal/orient/absolute_orientation.h"

#include "orient_scene.h"

namespace rtcal::orient {
namespace {

using ::testing::AllOf;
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

// The similarity taking the start's points [first, n) onto the truth, each of which it must put
// within the noise-free tolerance of a 15 m network.
Similarity3d ExpectTruthUpToASimilarity(const NetworkInitialisation& start, const Network& network,
                                        std::size_t first = 0) {
  std::vector<Eigen::Vector3d> in_model;
  std::vector<Eigen::Vector3d> truth;
  for (std::size_t i = first; i < network.points.size(); ++i) {
    in_model.push_back(start.points_in_world.at("p" + std::to_string(i)));
    truth.push_back(network.points[i]);
  }
  const Similarity3d world_from_model = SimilarityClosedForm(in_model, truth);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT((world_from_model * in_model[i] - truth[i]).norm(), kNoiseFreeRelative * 15.0);
  }
  return world_from_model;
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

// `count` images on a horizontal ring round a shallow dish of points, each looking at its centre
// from 55° elevation: every image sees every point, so every pair has the same common points.
Network MakeRing(int count, int points, std::mt19937& rng) {
  Network network;
  network.points = testing::PointCloud(points, Eigen::Vector3d::Zero(), {4.0, 4.0, 0.5}, rng);
  const double radius = 15.0 * std::cos(55.0 * kDegree);
  const double height = 15.0 * std::sin(55.0 * kDegree);
  for (int k = 0; k < count; ++k) {
    const double azimuth = 2.0 * kPi * k / count;
    network.poses.push_back(testing::LookAt(
        {radius * std::cos(azimuth), radius * std::sin(azimuth), height}, Eigen::Vector3d::Zero()));
    NetworkImage image{"img" + std::to_string(k), testing::TestCamera(), {}};
    for (std::size_t i = 0; i < network.points.size(); ++i) {
      image.measurements.push_back(
          {"p" + std::to_string(i),
           {testing::Project(image.camera, network.poses.back(), network.points[i]), 1e-6}});
    }
    network.images.push_back(image);
  }
  return network;
}

// Neighbours on a ring of 300 are 0.19 m apart at 15 m: their rays meet at 0.7°, under the
// intersection's 1°, so a start from the first pair with the most common points (img0, img1)
// intersected nothing and left 298 images undetermined.
TEST(InitialiseNetwork, ARingWhoseImagesAllSeeEveryPointStartsFromAWidePair) {
  std::mt19937 rng(53);
  const Network network = MakeRing(300, 30, rng);
  std::int64_t last_done = -1;
  Reporter reporter;
  reporter.OnProgress([&](const Progress& progress) {
    EXPECT_EQ(progress.stage, "network initialisation");
    EXPECT_GE(progress.done, last_done);
    last_done = progress.done;
    return ProgressAction::kContinue;
  });
  const NetworkInitialisation start = InitialiseNetwork(network.images, {}, reporter);
  ASSERT_TRUE(start.undetermined.empty()) << start.undetermined.front().reason;
  EXPECT_TRUE(start.model_frame_only);
  EXPECT_EQ(last_done, 300);
  // The model frame is the start pair's first camera, base 1: the pair is wide (trying the
  // pairs by common points alone reaches img0–img6, 4° apart, within its six attempts).
  // (The ring's symmetry puts two images at that distance from the first.)
  int first = -1;
  std::vector<int> at_unit_distance;
  for (int k = 0; k < 300; ++k) {
    const Rigid3d& pose = start.cam_from_world.at("img" + std::to_string(k));
    if (pose.translation.norm() == 0.0) first = k;
    if (std::abs(pose.OriginOfBInA().norm() - 1.0) < 1e-9) at_unit_distance.push_back(k);
  }
  ASSERT_GE(first, 0);
  ASSERT_FALSE(at_unit_distance.empty());
  for (const int k : at_unit_distance) {
    const Eigen::Vector3d a = network.poses[first].OriginOfBInA();
    const Eigen::Vector3d b = network.poses[k].OriginOfBInA();
    EXPECT_GT(std::acos(a.normalized().dot(b.normalized())), 30.0 * kDegree) << first << " " << k;
  }
  // Up to a similarity, the start is the truth.
  const Similarity3d world_from_model = ExpectTruthUpToASimilarity(start, network);
  for (int k = 0; k < 300; k += 37) {
    const Rigid3d pose =
        world_from_model.MapPose(start.cam_from_world.at("img" + std::to_string(k)));
    EXPECT_LT((pose.OriginOfBInA() - network.poses[k].OriginOfBInA()).norm(),
              kNoiseFreeRelative * 15.0);
  }
}

// A densely targeted network starts from samples (at most 300 points per resection, about 1,000
// per start pair): noise-free, the start is the truth up to a similarity. A 10 mm blunder in an
// image's first measurement (10⁴ σ) is in every sample its resection takes, whose σ0 then exceeds
// the start's limit; the resection on all 2,500 points dilutes it below, so the image is still
// oriented (without that fall-back it stays undetermined).
TEST(InitialiseNetwork, ADenseNetworkStartsFromSamplesAndFallsBackToAllPoints) {
  std::mt19937 rng(54);
  Network network = MakeNetwork(2500, rng);
  // Images 2 and 3 are the widest pair (the start pair); image 0 is resected.
  ASSERT_EQ(network.images[0].measurements[0].point_id, "p0");
  network.images[0].measurements[0].image.point_in_image_m.x() += 0.01;
  const NetworkInitialisation start = InitialiseNetwork(network.images, {});
  ASSERT_TRUE(start.undetermined.empty())
      << start.undetermined.front().id << ": " << start.undetermined.front().reason;
  EXPECT_EQ(start.cam_from_world.size(), network.images.size());
  ASSERT_EQ(start.points_in_world.size(), network.points.size());
  const Similarity3d world_from_model = ExpectTruthUpToASimilarity(start, network, 1);
  // The points come from the start pair. The blunder moves image 0's centre by what one
  // observation in 2,500 can: millimetres at 15 m, a start value for the adjustment to refine.
  for (std::size_t k = 0; k < network.poses.size(); ++k) {
    const Rigid3d pose =
        world_from_model.MapPose(start.cam_from_world.at("img" + std::to_string(k)));
    const double error = (pose.OriginOfBInA() - network.poses[k].OriginOfBInA()).norm();
    if (k == 0) {
      EXPECT_GT(error, kNoiseFreeRelative * 15.0);
      EXPECT_LT(error, 0.02);
    } else {
      EXPECT_LT(error, kNoiseFreeRelative * 15.0) << k;
    }
  }
}

TEST(InitialiseNetwork, ACancelStopsTheGrowth) {
  std::mt19937 rng(54);
  const Network network = MakeRing(40, 12, rng);
  Reporter reporter;
  reporter.OnProgress([](const Progress&) { return ProgressAction::kCancel; });
  const NetworkInitialisation start = InitialiseNetwork(network.images, {}, reporter);
  EXPECT_TRUE(start.cancelled);
  EXPECT_EQ(start.cam_from_world.size(), 3u);  // the start pair and the first image resected
}

// Images taken from one centre share their points but have no base: every pair tried fails,
// and the error names them.
TEST(InitialiseNetwork, PairsWithoutABaseAreNamedWhenNoneCanBeOriented) {
  std::mt19937 rng(55);
  Network network = MakeNetwork(20, rng);
  for (std::size_t k = 1; k < network.images.size(); ++k) {
    const Rigid3d turned = Rigid3d::FromRotationAndCentre(
        Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * k, Eigen::Vector3d::UnitY())) *
            network.poses[0].rotation,
        network.poses[0].OriginOfBInA());
    for (std::size_t i = 0; i < network.points.size(); ++i) {
      network.images[k].measurements[i].image.point_in_image_m =
          testing::Project(network.images[k].camera, turned, network.points[i]);
    }
  }
  EXPECT_THAT([&] { InitialiseNetwork(network.images, {}); },
              ::testing::ThrowsMessage<GeometryError>(
                  AllOf(HasSubstr("none of the"), HasSubstr("images img0 and img1"))));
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
