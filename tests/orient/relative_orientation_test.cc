#include "rtcal/orient/relative_orientation.h"

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"
#include "rtcal/orient/absolute_orientation.h"

#include "orient_scene.h"

namespace rtcal::orient {
namespace {

using ::testing::HasSubstr;
using testing::kNoiseFreeRelative;
using testing::LookAt;
using testing::Project;
using testing::TestCamera;

struct Pair {
  Rigid3d left_from_world;
  Rigid3d right_from_world;
  std::vector<Eigen::Vector3d> world;
  std::vector<PointPair> pairs;
};

Pair MakePair(const Rigid3d& left, const Rigid3d& right, const std::vector<Eigen::Vector3d>& world,
              const std::vector<std::string>& ids, double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  Pair pair{left, right, world, {}};
  for (std::size_t i = 0; i < world.size(); ++i) {
    Eigen::Vector2d xl = Project(TestCamera(), left, world[i]);
    Eigen::Vector2d xr = Project(TestCamera(), right, world[i]);
    if (sigma_m > 0.0) {
      xl += Eigen::Vector2d(noise(rng), noise(rng));
      xr += Eigen::Vector2d(noise(rng), noise(rng));
    }
    const double sigma = sigma_m > 0.0 ? sigma_m : 1e-6;
    pair.pairs.push_back({ids[i], {xl, sigma}, {xr, sigma}});
  }
  return pair;
}

std::vector<std::string> Ids(std::size_t count) {
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < count; ++i) ids.push_back("p" + std::to_string(i));
  return ids;
}

Pair ConvergentPair(int count, double sigma_m, std::mt19937& rng) {
  const Eigen::Vector3d target(0.0, 0.0, 3.0);
  const std::vector<Eigen::Vector3d> world =
      testing::PointCloud(count, target, {4.0, 2.0, 2.0}, rng);
  return MakePair(LookAt({-4.0, -15.0, 1.5}, target), LookAt({4.5, -14.0, 2.0}, target), world,
                  Ids(world.size()), sigma_m, rng);
}

// The truth in the model frame: left camera frame, base length 1.
Rigid3d TrueRightFromLeft(const Pair& pair) {
  const Rigid3d world_from_left = pair.left_from_world.Inverse();
  return {pair.right_from_world.rotation * world_from_left.rotation,
          pair.right_from_world * world_from_left.translation};
}

TEST(OrientRelatively, NoiseFreePairRecoversTheTruth) {
  std::mt19937 rng(41);
  const Pair pair = ConvergentPair(30, 0.0, rng);
  const RelativeOrientationResult result = OrientRelatively(TestCamera(), TestCamera(), pair.pairs);
  const Rigid3d truth = TrueRightFromLeft(pair);
  const double base = truth.OriginOfBInA().norm();
  EXPECT_LT(result.right_from_left.rotation.angularDistance(truth.rotation), kNoiseFreeRelative);
  EXPECT_LT((result.right_centre_in_model - truth.OriginOfBInA() / base).norm(),
            kNoiseFreeRelative);
  ASSERT_EQ(result.model_points.size(), pair.world.size());
  for (std::size_t i = 0; i < pair.world.size(); ++i) {
    const Eigen::Vector3d truth_in_model = pair.left_from_world * pair.world[i] / base;
    EXPECT_LT((result.model_points[i].point_in_model - truth_in_model).norm(),
              kNoiseFreeRelative * truth_in_model.norm());
    EXPECT_LT(std::abs(result.y_parallax_m[i]), 1e-12);
  }
  EXPECT_EQ(result.summary.redundancy, 30 - 5);
}

TEST(OrientRelatively, NoisyPairsGiveAConsistentVarianceFactor) {
  std::mt19937 rng(42);
  double weighted_square_sum = 0.0;
  int redundancy = 0;
  RelativeOrientationOptions options;
  // 5 σ of the epipolar distance (σ·√2: both images contribute): no good pair is lost.
  options.ransac_threshold_m = 5.0 * std::sqrt(2.0) * 3e-6;
  for (int trial = 0; trial < 40; ++trial) {
    const RelativeOrientationResult result =
        OrientRelatively(TestCamera(), TestCamera(), ConvergentPair(25, 3e-6, rng).pairs, options);
    EXPECT_EQ(result.model_points.size(), 25u);
    weighted_square_sum += std::pow(result.summary.sigma0, 2) * result.summary.redundancy;
    redundancy += result.summary.redundancy;
  }
  EXPECT_GT(weighted_square_sum, ChiSquareQuantile(0.005, redundancy));
  EXPECT_LT(weighted_square_sum, ChiSquareQuantile(0.995, redundancy));
}

TEST(OrientRelatively, RansacRejectsThirtyPercentOutliers) {
  std::mt19937 rng(43);
  const double sigma_m = 2e-6;
  Pair pair = ConvergentPair(50, sigma_m, rng);
  std::uniform_real_distribution<double> wrong(-0.02, 0.02);
  std::vector<bool> is_outlier(pair.pairs.size(), false);
  for (std::size_t i = 0; i < pair.pairs.size(); i += 10) {
    for (std::size_t j = i; j < i + 3; ++j) {
      pair.pairs[j].right.point_in_image_m +=
          Eigen::Vector2d(wrong(rng), wrong(rng)) + Eigen::Vector2d::Constant(1e-3);
      is_outlier[j] = true;
    }
  }
  RelativeOrientationOptions options;
  options.ransac_threshold_m = 5.0 * std::sqrt(2.0) * sigma_m;
  const RelativeOrientationResult result =
      OrientRelatively(TestCamera(), TestCamera(), pair.pairs, options);
  for (std::size_t i = 0; i < pair.pairs.size(); ++i) {
    if (is_outlier[i]) {
      EXPECT_FALSE(result.inliers[i]) << pair.pairs[i].id;
    }
  }
  const Rigid3d truth = TrueRightFromLeft(pair);
  // Within 5 of its own standard errors (largest axis) of the truth.
  EXPECT_LT(result.right_from_left.rotation.angularDistance(truth.rotation),
            5.0 * result.rotation_sigma_rad.norm());
  EXPECT_TRUE(result.summary.chi_square_passed);
}

TEST(OrientRelatively, TooFewPairsAreAnError) {
  std::mt19937 rng(44);
  EXPECT_THAT(
      [&] { OrientRelatively(TestCamera(), TestCamera(), ConvergentPair(5, 0.0, rng).pairs); },
      ::testing::ThrowsMessage<GeometryError>(HasSubstr("at least 6 point pairs")));
}

// The 1959 normal case at 12 m: two plates of a paraboloid (x² + y² = 4·f·z, f = 5.4 m, so f/D =
// 0.45 as at Ohio State), taken from 24 m above the rim along the axis with an 8 m base; relative
// orientation, then absolute orientation by levelling the rim and one taped distance between two
// pins. The frame is the dish's construction frame (axes A of the paper).
TEST(OrientRelatively, NormalCaseParaboloidThroughAbsoluteOrientation) {
  constexpr double kFocal_m = 5.4;
  constexpr double kRadius_m = 6.0;
  const double rim_height_m = kRadius_m * kRadius_m / (4.0 * kFocal_m);
  std::vector<Eigen::Vector3d> world;
  std::vector<std::string> ids;
  std::vector<std::string> rim_ids;
  for (int ring = 1; ring <= 5; ++ring) {
    const double r = kRadius_m * ring / 5.0;
    const int count = 6 * ring;
    for (int k = 0; k < count; ++k) {
      const double angle = 2.0 * kPi * (k + 0.5 * ring) / count;
      world.emplace_back(r * std::cos(angle), r * std::sin(angle), r * r / (4.0 * kFocal_m));
      ids.push_back("r" + std::to_string(ring) + "_" + std::to_string(k));
      if (ring == 5) rim_ids.push_back(ids.back());
    }
  }
  // The two chaining pins stuck in the mesh, about 8 m apart.
  world.emplace_back(-4.0, 0.5, (16.0 + 0.25) / (4.0 * kFocal_m));
  ids.push_back("pin1");
  world.emplace_back(4.0, -0.5, (16.0 + 0.25) / (4.0 * kFocal_m));
  ids.push_back("pin2");

  // Plates roughly perpendicular to the base: both looking down the axis, the right one turned
  // by a fraction of a degree as a real set-up would be.
  Eigen::Matrix3d down_the_axis;
  down_the_axis << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Eigen::Quaterniond left_rotation(down_the_axis);
  const Eigen::Quaterniond right_rotation =
      Eigen::AngleAxisd(0.4 * kDegree, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()) *
      left_rotation;
  const double distance_m = 24.0;
  const double base_m = 8.0;
  const Rigid3d left =
      Rigid3d::FromRotationAndCentre(left_rotation, {-base_m / 2, 0.0, rim_height_m + distance_m});
  const Rigid3d right =
      Rigid3d::FromRotationAndCentre(right_rotation, {base_m / 2, 0.0, rim_height_m + distance_m});

  const double sigma_image_m = 3e-6;  // plate measuring error
  const double sigma_tape_m = 0.002;  // taped distance
  std::mt19937 rng(1959);
  constexpr int kTrials = 20;
  double height_error_squares = 0.0;
  double plan_error_squares = 0.0;
  int samples = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pair pair = MakePair(left, right, world, ids, sigma_image_m, rng);
    RelativeOrientationOptions relative_options;
    relative_options.ransac_threshold_m = 5.0 * std::sqrt(2.0) * sigma_image_m;
    const RelativeOrientationResult model =
        OrientRelatively(TestCamera(), TestCamera(), pair.pairs, relative_options);
    ASSERT_EQ(model.model_points.size(), world.size());
    EXPECT_TRUE(model.summary.converged);

    AbsoluteOrientationProblem problem;
    problem.model_points = model.model_points;
    // Each rim point's height about the plane is known to its intersection precision.
    const double sigma_depth_m =
        (distance_m / 0.165) * (distance_m / base_m) * sigma_image_m * std::sqrt(2.0);
    problem.levelling.push_back({rim_ids, sigma_depth_m, std::nullopt});
    std::normal_distribution<double> tape(0.0, sigma_tape_m);
    problem.distances.push_back({"pin1", "pin2",
                                 (world[world.size() - 2] - world.back()).norm() + tape(rng),
                                 sigma_tape_m});
    AbsoluteOrientationOptions options;
    options.up_hint_in_model = -Eigen::Vector3d::UnitZ();  // the cameras look down
    const AbsoluteOrientationResult oriented = OrientAbsolutely(problem, options);

    // Datum: azimuth and position are a definition; align them (rotation about z, shift) to the
    // truth before comparing, as the paper compared shapes.
    const std::vector<ModelPoint> estimated =
        TransformModel(oriented.world_from_model, model.model_points);
    Eigen::MatrixXd source(2, static_cast<Eigen::Index>(world.size()));
    Eigen::MatrixXd target(2, static_cast<Eigen::Index>(world.size()));
    double dz = 0.0;
    for (std::size_t i = 0; i < world.size(); ++i) {
      source.col(static_cast<Eigen::Index>(i)) = estimated[i].point_in_model.head<2>();
      target.col(static_cast<Eigen::Index>(i)) = world[i].head<2>();
      dz += world[i].z() - estimated[i].point_in_model.z();
    }
    dz /= static_cast<double>(world.size());
    const Eigen::MatrixXd plan = Eigen::umeyama(source, target, false);
    for (std::size_t i = 0; i < world.size(); ++i) {
      const Eigen::Vector2d xy = plan.topLeftCorner(2, 2) * estimated[i].point_in_model.head<2>() +
                                 plan.topRightCorner(2, 1);
      plan_error_squares += (xy - world[i].head<2>()).squaredNorm() / 2.0;
      height_error_squares += std::pow(estimated[i].point_in_model.z() + dz - world[i].z(), 2);
      ++samples;
    }
  }
  const double height_rms_m = std::sqrt(height_error_squares / samples);
  const double plan_rms_m = std::sqrt(plan_error_squares / samples);
  // Normal-case precision of one point (Kraus): σ_Z = (Z/c)·(Z/B)·√2·σ, σ_XY ≈ (Z/c)·σ.
  const double predicted_height_m =
      (distance_m / 0.165) * (distance_m / base_m) * std::sqrt(2.0) * sigma_image_m;
  const double predicted_plan_m = (distance_m / 0.165) * sigma_image_m;
  RecordProperty("height_rms_mm", std::to_string(height_rms_m * 1e3));
  RecordProperty("plan_rms_mm", std::to_string(plan_rms_m * 1e3));
  std::cout << "height RMS " << height_rms_m * 1e3 << " mm (predicted " << predicted_height_m * 1e3
            << "), plan RMS " << plan_rms_m * 1e3 << " mm (predicted " << predicted_plan_m * 1e3
            << ")\n";
  EXPECT_GT(height_rms_m, 0.5 * predicted_height_m);
  EXPECT_LT(height_rms_m, 2.0 * predicted_height_m);
  EXPECT_LT(plan_rms_m, 2.0 * predicted_plan_m);
}

// The scatter of the relative rotation over seeded noisy pairs against its predicted covariance —
// in radians of rotation, as the header states (it was Ceres' half-angle quaternion tangent, a
// quarter of the variance: this test fails by a factor 4 on that).
TEST(RelativeOrientationMonteCarlo, RotationScatterMatchesItsCovariance) {
  std::mt19937 rng(43);
  RelativeOrientationOptions options;
  options.ransac_threshold_m = 5.0 * std::sqrt(2.0) * 3e-6;
  constexpr int kTrials = 150;
  Eigen::Vector3d normalised_square_sum = Eigen::Vector3d::Zero();
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pair pair = ConvergentPair(25, 3e-6, rng);
    const RelativeOrientationResult result =
        OrientRelatively(TestCamera(), TestCamera(), pair.pairs, options);
    // The error as the header defines it: R̂ = exp([δ]×)·R, about the right camera's axes.
    const Eigen::AngleAxisd error(result.right_from_left.rotation.toRotationMatrix() *
                                  TrueRightFromLeft(pair).rotation.toRotationMatrix().transpose());
    const Eigen::Vector3d delta = error.angle() * error.axis();
    normalised_square_sum += delta.cwiseAbs2().cwiseQuotient(result.rotation_sigma_rad.cwiseAbs2());
  }
  // Each axis's mean normalised square (χ²(1) per trial) against its interval, 0.1 % each side.
  const double low = ChiSquareQuantile(0.001, kTrials) / kTrials;
  const double high = ChiSquareQuantile(0.999, kTrials) / kTrials;
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(normalised_square_sum(k) / kTrials, low) << "axis " << k;
    EXPECT_LT(normalised_square_sum(k) / kTrials, high) << "axis " << k;
  }
}

}  // namespace
}  // namespace rtcal::orient
