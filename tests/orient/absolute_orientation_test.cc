#include "rtcal/orient/absolute_orientation.h"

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

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::kNoiseFreeRelative;

// A model at model scale (≈ 1:60, millimetre-ish numbers in metres), tilted and turned.
Similarity3d TrueWorldFromModel() {
  Similarity3d truth;
  truth.scale = 60.0;
  truth.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY());
  truth.translation = Eigen::Vector3d(120.0, -40.0, 230.0);
  return truth;
}

struct Scene {
  std::vector<ModelPoint> model;
  std::vector<Eigen::Vector3d> world;
};

// `count` points in the world (a 12 m box), their model coordinates exact.
Scene MakeScene(int count, std::mt19937& rng) {
  Scene scene;
  const Similarity3d model_from_world = TrueWorldFromModel().Inverse();
  scene.world = testing::PointCloud(count, {120.0, -40.0, 230.0}, {6.0, 6.0, 2.0}, rng);
  for (std::size_t i = 0; i < scene.world.size(); ++i) {
    scene.model.push_back({"p" + std::to_string(i), model_from_world * scene.world[i]});
  }
  return scene;
}

void ExpectTruth(const Similarity3d& estimate, double relative) {
  const Similarity3d truth = TrueWorldFromModel();
  EXPECT_NEAR(estimate.scale, truth.scale, relative * truth.scale);
  EXPECT_LT(estimate.rotation.angularDistance(truth.rotation), relative);
  EXPECT_LT((estimate.translation - truth.translation).norm(), relative * truth.translation.norm());
}

TEST(SimilarityClosedForm, NoiseFreePairsRecoverTheTruth) {
  std::mt19937 rng(31);
  const Scene scene = MakeScene(6, rng);
  std::vector<Eigen::Vector3d> model;
  for (const ModelPoint& point : scene.model) model.push_back(point.point_in_model);
  ExpectTruth(SimilarityClosedForm(model, scene.world), kNoiseFreeRelative);
}

TEST(SimilarityClosedForm, DegenerateInputIsAnError) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_THAT([&] { SimilarityClosedForm(line, line); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("collinear")));
  EXPECT_THAT(
      [&] {
        SimilarityClosedForm({line[0], line[1]}, {line[0], line[1]});
      },
      ::testing::ThrowsMessage<GeometryError>(HasSubstr("at least 3")));
}

TEST(OrientAbsolutely, NoiseFreeFullControlRecoversTheTruth) {
  std::mt19937 rng(32);
  const Scene scene = MakeScene(8, rng);
  AbsoluteOrientationProblem problem;
  problem.model_points = scene.model;
  for (std::size_t i = 0; i < 5; ++i)
    problem.control.push_back({scene.model[i].id, scene.world[i]});
  const AbsoluteOrientationResult result = OrientAbsolutely(problem);
  ExpectTruth(result.world_from_model, kNoiseFreeRelative);
  EXPECT_TRUE(result.datum_defined.empty());
  EXPECT_EQ(result.summary.redundancy, 15 - 7);
}

TEST(OrientAbsolutely, NoisyControlGivesConsistentSigma0AndStandardErrors) {
  std::mt19937 rng(33);
  const Eigen::Vector3d sigma_m(0.004, 0.004, 0.008);  // per-axis: heights worse than plan
  double weighted_square_sum = 0.0;
  int redundancy = 0;
  double normalised_scale_error_squares = 0.0;
  constexpr int kTrials = 100;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Scene scene = MakeScene(10, rng);
    AbsoluteOrientationProblem problem;
    problem.model_points = scene.model;
    for (std::size_t i = 0; i < scene.model.size(); ++i) {
      std::normal_distribution<double> noise(0.0, 1.0);
      const Eigen::Vector3d measured =
          scene.world[i] +
          Eigen::Vector3d(noise(rng), noise(rng), noise(rng)).cwiseProduct(sigma_m);
      problem.control.push_back({scene.model[i].id, measured, sigma_m});
    }
    const AbsoluteOrientationResult result = OrientAbsolutely(problem);
    weighted_square_sum += std::pow(result.summary.sigma0, 2) * result.summary.redundancy;
    redundancy += result.summary.redundancy;
    normalised_scale_error_squares += std::pow(
        (result.world_from_model.scale - TrueWorldFromModel().scale) / result.scale_sigma, 2);
  }
  EXPECT_GT(weighted_square_sum, ChiSquareQuantile(0.005, redundancy));
  EXPECT_LT(weighted_square_sum, ChiSquareQuantile(0.995, redundancy));
  EXPECT_GT(normalised_scale_error_squares, ChiSquareQuantile(0.005, kTrials));
  EXPECT_LT(normalised_scale_error_squares, ChiSquareQuantile(0.995, kTrials));
}

TEST(OrientAbsolutely, PlanAndHeightOnlyControlRecoversTheTruth) {
  std::mt19937 rng(34);
  const Scene scene = MakeScene(10, rng);
  AbsoluteOrientationProblem problem;
  problem.model_points = scene.model;
  for (std::size_t i = 0; i < 3; ++i) {
    problem.control.push_back(
        {scene.model[i].id, scene.world[i], {0.01, 0.01, 0.01}, ControlKind::kPlan});
  }
  for (std::size_t i = 3; i < 8; ++i) {
    problem.control.push_back(
        {scene.model[i].id, scene.world[i], {0.01, 0.01, 0.01}, ControlKind::kHeight});
  }
  const AbsoluteOrientationResult result = OrientAbsolutely(problem);
  ExpectTruth(result.world_from_model, kNoiseFreeRelative);
  EXPECT_TRUE(result.datum_defined.empty());
  EXPECT_EQ(result.summary.observations, 3 * 2 + 5);
}

TEST(OrientAbsolutely, LevellingAndOneDistanceFixScaleAndTiltOnly) {
  // The 1959 case: the rim is levelled, one taped distance scales; azimuth and position are a
  // definition.
  std::mt19937 rng(35);
  Scene scene = MakeScene(12, rng);
  AbsoluteOrientationProblem problem;
  problem.model_points = scene.model;
  LevellingPlane rim;
  const Similarity3d model_from_world = TrueWorldFromModel().Inverse();
  for (int i = 0; i < 8; ++i) {
    const double angle = 2.0 * kPi * i / 8.0;
    const Eigen::Vector3d on_rim(120.0 + 6.0 * std::cos(angle), -40.0 + 6.0 * std::sin(angle),
                                 232.0);
    problem.model_points.push_back({"rim" + std::to_string(i), model_from_world * on_rim});
    rim.ids.push_back("rim" + std::to_string(i));
  }
  problem.levelling.push_back(rim);
  problem.distances.push_back(
      {scene.model[0].id, scene.model[1].id, (scene.world[0] - scene.world[1]).norm(), 0.002});
  AbsoluteOrientationOptions options;
  options.up_hint_in_model = model_from_world.rotation * Eigen::Vector3d::UnitZ();
  const AbsoluteOrientationResult result = OrientAbsolutely(problem, options);
  EXPECT_THAT(result.datum_defined, ElementsAre("azimuth", "x", "y", "z"));
  EXPECT_NEAR(result.world_from_model.scale, TrueWorldFromModel().scale,
              kNoiseFreeRelative * TrueWorldFromModel().scale);
  // Levelled: the model's true up maps to world up, and the rim centroid to the datum origin.
  const Eigen::Vector3d up =
      result.world_from_model.rotation * (model_from_world.rotation * Eigen::Vector3d::UnitZ());
  EXPECT_LT((up - Eigen::Vector3d::UnitZ()).norm(), kNoiseFreeRelative);
  EXPECT_LT((result.world_from_model * result.reference_point_in_model).norm(), 1e-9);
  EXPECT_NEAR(result.plane_heights_m[0], 0.0, 1e-9);
  EXPECT_GT(result.scale_sigma, 0.0);
  EXPECT_EQ(result.covariance(3, 3), 0.0);  // azimuth held
}

// A reflector's control as the main job has it: rim targets with a height each (not a levelling
// plane), the centre's plan position, one plan coordinate for the azimuth, a taped distance. The
// rim is a plane in the model; `tilt` turns it in the world about x (0: level).
AbsoluteOrientationProblem RimHeightControl(double tilt) {
  AbsoluteOrientationProblem problem;
  const Similarity3d model_from_world = TrueWorldFromModel().Inverse();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d centre(120.0, -40.0, 230.0);
  auto add = [&](const std::string& id, const Eigen::Vector3d& world, ControlKind kind) {
    problem.model_points.push_back({id, model_from_world * world});
    problem.control.push_back({id, world, Eigen::Vector3d::Constant(1e-3), kind});
  };
  add("centre", centre, ControlKind::kPlan);
  for (int i = 0; i < 12; ++i) {
    const double angle = 2.0 * kPi * i / 12.0;
    const Eigen::Vector3d on_rim =
        centre + turn * Eigen::Vector3d(6.0 * std::cos(angle), 6.0 * std::sin(angle), 1.64);
    add("rim" + std::to_string(i), on_rim, i == 3 ? ControlKind::kFull : ControlKind::kHeight);
  }
  const Eigen::Vector3d a = problem.control[1].point_in_world;
  const Eigen::Vector3d b = problem.control[7].point_in_world;
  problem.distances.push_back({"rim0", "rim6", (a - b).norm(), 0.002});
  return problem;
}

TEST(OrientAbsolutely, ALevelRimsHeightsTakeTheUpSideFromTheHint) {
  // Equal heights on a plane leave a height regression nothing but noise (here: nothing) along
  // the plane's normal; the side the hint points to is up.
  const Similarity3d model_from_world = TrueWorldFromModel().Inverse();
  const Eigen::Vector3d model_up = model_from_world.rotation * Eigen::Vector3d::UnitZ();
  for (const double hint_sign : {1.0, -1.0}) {
    SCOPED_TRACE(hint_sign);
    AbsoluteOrientationOptions options;
    // A rough hint (as the cameras' side gives it): 30° off the true up.
    options.up_hint_in_model =
        hint_sign * (model_up + 0.6 * model_up.unitOrthogonal()).normalized();
    const AbsoluteOrientationResult result = OrientAbsolutely(RimHeightControl(0.0), options);
    const Eigen::Vector3d up = result.world_from_model.rotation * model_up;
    EXPECT_NEAR(up.z(), hint_sign, 1e-9);
    if (hint_sign > 0) ExpectTruth(result.world_from_model, 1e-9);
  }
}

TEST(OrientAbsolutely, ATiltedPlanarRimIsTiltedByItsHeightsWithTheDistancesScale) {
  AbsoluteOrientationOptions options;
  options.up_hint_in_model = TrueWorldFromModel().Inverse().rotation * Eigen::Vector3d::UnitZ();
  ExpectTruth(OrientAbsolutely(RimHeightControl(0.4), options).world_from_model, 1e-9);
}

TEST(OrientAbsolutely, UnknownScaleIsAnError) {
  std::mt19937 rng(36);
  const Scene scene = MakeScene(6, rng);
  AbsoluteOrientationProblem problem;
  problem.model_points = scene.model;
  problem.levelling.push_back({{"p0", "p1", "p2", "p3"}, 0.001, std::nullopt});
  EXPECT_THAT([&] { OrientAbsolutely(problem); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("zero or unknown scale")));
  problem.distances.push_back({"p0", "p1", 0.0, 0.001});
  EXPECT_THAT([&] { OrientAbsolutely(problem); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("zero scale")));
  problem.distances[0] = {"p0", "p0", 1.0, 0.001};
  EXPECT_THAT([&] { OrientAbsolutely(problem); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("coincide")));
}

TEST(OrientAbsolutely, UndeterminedTiltAndUnknownIdsAreErrors) {
  std::mt19937 rng(37);
  const Scene scene = MakeScene(6, rng);
  AbsoluteOrientationProblem problem;
  problem.model_points = scene.model;
  problem.control.push_back({"p0", scene.world[0]});
  problem.control.push_back({"p1", scene.world[1]});
  EXPECT_THAT([&] { OrientAbsolutely(problem); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("tilt is undetermined")));
  problem.control.push_back({"nowhere", scene.world[2]});
  EXPECT_THAT([&] { OrientAbsolutely(problem); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("nowhere")));
  AbsoluteOrientationOptions strict;
  strict.allow_free_datum = false;
  AbsoluteOrientationProblem levelled;
  levelled.model_points = scene.model;
  levelled.levelling.push_back({{"p0", "p1", "p2", "p3"}, 0.001, std::nullopt});
  levelled.distances.push_back({"p0", "p1", 1.0, 0.001});
  EXPECT_THAT([&] { OrientAbsolutely(levelled, strict); },
              ::testing::ThrowsMessage<GeometryError>(HasSubstr("azimuth, x, y, z undetermined")));
}

}  // namespace
}  // namespace rtcal::orient
