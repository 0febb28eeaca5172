// The bundle adjustment on simulated networks with known truth: convergence from perturbed
// starts, datum choices, rank defects, robust loss, theodolite and distance observations, input
// validation and progress.

#include "rtcal/adjust/bundle_adjustment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "simulated_network.h"

namespace rtcal::adjust {
namespace {

using test::NetworkSpec;
using test::SimulateConvergentNetwork;
using ::testing::Contains;
using ::testing::HasSubstr;

/// Noise-free observations (the truth's) with the perturbed start values of `simulated`.
Network NoiseFree(const test::SimulatedNetwork& simulated) {
  Network network = simulated.network;
  network.image_points = simulated.truth.image_points;
  network.control = simulated.truth.control;
  return network;
}

double MaxPointError(const AdjustmentResult& result, const std::vector<Eigen::Vector3d>& truth) {
  double worst = 0.0;
  for (std::size_t p = 0; p < truth.size(); ++p) {
    worst = std::max(worst, (result.points[p].point_in_world - truth[p]).norm());
  }
  return worst;
}

// A self-calibrating convergent network on six control points weighted at 2 mm.
test::SimulatedNetwork SelfCalibratingWithWeightedControl() {
  NetworkSpec spec;
  spec.self_calibration = true;
  spec.control_points = 6;
  spec.control_sigma_m = 0.002;
  return SimulateConvergentNetwork(spec);
}

TEST(BundleAdjustment, NoiseFreeNetworkWithControlConvergesToTheTruth) {
  NetworkSpec spec;
  spec.self_calibration = true;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  AdjustmentOptions options;
  options.compute_covariance = false;
  const AdjustmentResult result = AdjustBundle(NoiseFree(simulated), options);
  EXPECT_TRUE(result.solver.converged) << result.solver.termination;
  // 1e-9 relative to the 12 m object.
  EXPECT_LT(MaxPointError(result, simulated.true_points), 1e-9 * spec.diameter_m);
  // The interior orientation: the same image of every ray over the format (the parameters
  // themselves are compared through their effect, K3 moving a corner point by only r⁷·K3).
  const camera::CollinearityModel truth = test::SimulatedCamera();
  for (double x = -0.7; x <= 0.7; x += 0.1) {
    for (double y = -0.45; y <= 0.45; y += 0.1) {
      const Eigen::Vector3d ray(x, y, 1.0);
      EXPECT_LT((*result.cameras[0].model.ImageFromCam(ray) - *truth.ImageFromCam(ray)).norm(),
                1e-12);
    }
  }
  for (std::size_t i = 0; i < simulated.truth.images.size(); ++i) {
    EXPECT_LT((result.images[i].centre_in_world() -
               simulated.truth.images[i].cam_from_world.OriginOfBInA())
                  .norm(),
              1e-9 * spec.diameter_m);
  }
}

// rtcal's minimiser splits the reduced system's columns over the threads (each thread going
// through all the points for its columns, in the batched product of a convergent network): on
// any number of threads, including more than there are column blocks to share, the same minimum
// and the same covariance as on one.
TEST(BundleAdjustment, OwnMinimiserGivesTheSameSolutionOnAnyNumberOfThreads) {
  NetworkSpec spec;
  spec.images = 5;
  spec.self_calibration = true;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  AdjustmentOptions options;
  options.linear_solver = LinearSolver::kDenseSchur;
  options.num_threads = 1;
  const AdjustmentResult one = AdjustBundle(simulated.network, options);
  ASSERT_TRUE(one.solver.converged) << one.solver.termination;
  for (const int threads : {2, 3, 16}) {
    options.num_threads = threads;
    const AdjustmentResult many = AdjustBundle(simulated.network, options);
    ASSERT_TRUE(many.solver.converged) << threads << ": " << many.solver.termination;
    EXPECT_NEAR(many.solver.final_cost, one.solver.final_cost, 1e-12 * one.solver.final_cost)
        << threads;
    for (std::size_t p = 0; p < one.points.size(); ++p) {
      EXPECT_LT((many.points[p].point_in_world - one.points[p].point_in_world).norm(), 1e-12)
          << threads << " threads, point " << p;
      // (≤: the control points are held, their covariance zero.)
      EXPECT_LE((many.points[p].covariance - one.points[p].covariance).norm(),
                1e-9 * one.points[p].covariance.norm())
          << threads << " threads, point " << p;
    }
  }
}

// Dense Schur runs rtcal's own Levenberg–Marquardt (on threads here), sparse Schur ceres::Solve:
// the same minimum, the same statistics, and a max-iterations stop reported as not converged.
TEST(BundleAdjustment, OwnMinimiserAndCeresReachTheSameSolution) {
  const test::SimulatedNetwork simulated = SelfCalibratingWithWeightedControl();
  AdjustmentOptions options;
  options.num_threads = 2;
  options.linear_solver = LinearSolver::kDenseSchur;
  const AdjustmentResult own = AdjustBundle(simulated.network, options);
  options.num_threads = 1;
  options.linear_solver = LinearSolver::kSparseSchur;
  const AdjustmentResult ceres = AdjustBundle(simulated.network, options);
  ASSERT_TRUE(own.solver.converged) << own.solver.termination;
  ASSERT_TRUE(ceres.solver.converged) << ceres.solver.termination;
  EXPECT_NEAR(own.solver.final_cost, ceres.solver.final_cost, 1e-9 * ceres.solver.final_cost);
  EXPECT_NEAR(own.solver.initial_cost, ceres.solver.initial_cost,
              1e-12 * ceres.solver.initial_cost);
  for (std::size_t p = 0; p < own.points.size(); ++p) {
    EXPECT_LT((own.points[p].point_in_world - ceres.points[p].point_in_world).norm(), 1e-9);
    EXPECT_LT((own.points[p].covariance - ceres.points[p].covariance).norm(),
              1e-6 * ceres.points[p].covariance.norm());
  }
  EXPECT_NEAR(own.statistics.sigma0, ceres.statistics.sigma0, 1e-9);
  EXPECT_EQ(own.solver.iterations.front().iteration, 0);
  EXPECT_EQ(own.solver.iterations.back().iteration,
            static_cast<int>(own.solver.iterations.size()) - 1);

  options.linear_solver = LinearSolver::kDenseSchur;
  options.max_iterations = 1;
  // The convergence contract: a solve its iteration limit stopped gives no estimates, covariance
  // or statistics, but a SolveError saying so and naming the observations to look at.
  try {
    AdjustBundle(simulated.network, options);
    FAIL() << "a stopped solve gave a result";
  } catch (const SolveError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did not converge (Maximum number of iterations"));
    EXPECT_THAT(e.what(), HasSubstr("in units of their sigma:\n  image point "));
  }
  // Unless the last point is asked for, as Ceres gives it (for comparing solvers at equal
  // iterations): rtcal's minimiser takes Ceres' first step, so both give the same point; no
  // covariance or statistics come with it.
  options.estimates_at_iteration_limit = true;
  const AdjustmentResult stopped = AdjustBundle(simulated.network, options);
  options.linear_solver = LinearSolver::kSparseSchur;
  const AdjustmentResult ceres_stopped = AdjustBundle(simulated.network, options);
  for (const AdjustmentResult* result : {&stopped, &ceres_stopped}) {
    EXPECT_TRUE(result->solver.at_iteration_limit);
    EXPECT_FALSE(result->solver.converged);
    EXPECT_EQ(result->solver.iterations.size(), 2u);
    EXPECT_LT(result->solver.final_cost, result->solver.initial_cost);
    EXPECT_GT(result->solver.final_cost, own.solver.final_cost);
    EXPECT_TRUE(result->residuals.empty());
    EXPECT_EQ(result->statistics.redundancy, 0);
    EXPECT_EQ(result->points.front().covariance.norm(), 0.0);
  }
  EXPECT_NEAR(stopped.solver.final_cost, ceres_stopped.solver.final_cost,
              1e-9 * ceres_stopped.solver.final_cost);
  double largest_difference = 0.0;
  for (std::size_t p = 0; p < stopped.points.size(); ++p) {
    largest_difference = std::max(
        largest_difference,
        (stopped.points[p].point_in_world - ceres_stopped.points[p].point_in_world).norm());
  }
  EXPECT_LT(largest_difference, 1e-9);
}

// With every tolerance at 1e-16 nothing ends the minimisation but the cost's own rounding: the
// model's predicted decrease falls below what a sum of m squares resolves (√m ε · cost), and a
// step is then rejected only because the cost rose by rounding. rtcal stops there, converged at
// the minimum the default tolerances reach; Ceres' rules would shrink the region step after
// step without moving until the iteration limit.
TEST(BundleAdjustment, StopsWhereTheCostsRoundingHidesAnyDecrease) {
  const test::SimulatedNetwork simulated = SelfCalibratingWithWeightedControl();
  AdjustmentOptions options;
  options.compute_covariance = false;
  options.linear_solver = LinearSolver::kDenseSchur;
  const AdjustmentResult reference = AdjustBundle(simulated.network, options);
  ASSERT_TRUE(reference.solver.converged) << reference.solver.termination;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-300;
  options.parameter_tolerance = 1e-300;
  options.max_iterations = 200;
  const AdjustmentResult result = AdjustBundle(simulated.network, options);
  ASSERT_TRUE(result.solver.converged) << result.solver.termination;
  EXPECT_THAT(result.solver.termination, HasSubstr("Cost rounding reached"));
  EXPECT_LT(result.solver.iterations.size(), 60u);
  EXPECT_NEAR(result.solver.final_cost, reference.solver.final_cost,
              1e-9 * reference.solver.final_cost);
  EXPECT_LE(result.solver.final_cost, reference.solver.final_cost * (1.0 + 1e-14));
}

// Over 100 images the structure picks the solver: a convergent ring whose every image sees
// every target has a dense reduced camera system, solved by rtcal's dense Schur (sparse Schur
// factorised it at about twice the time); a strip where each target is in a few images keeps
// sparse Schur.
TEST(BundleAdjustment, TheAutomaticSolverFollowsTheStructure) {
  NetworkSpec spec;
  spec.images = 120;
  spec.targets = 30;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  AdjustmentOptions options;
  options.num_threads = 1;
  options.compute_covariance = false;
  const AdjustmentResult automatic = AdjustBundle(simulated.network, options);
  EXPECT_EQ(automatic.solver.linear_solver, "dense Schur");
  options.linear_solver = LinearSolver::kSparseSchur;
  const AdjustmentResult sparse = AdjustBundle(simulated.network, options);
  ASSERT_TRUE(automatic.solver.converged) << automatic.solver.termination;
  EXPECT_NEAR(automatic.solver.final_cost, sparse.solver.final_cost,
              1e-6 * sparse.solver.final_cost);

  // A ring of 300 targets with each image keeping only those of its neighbourhood (about 15,
  // each target in 6 images).
  spec.targets = 300;
  Network strip = SimulateConvergentNetwork(spec).network;
  std::map<std::string, std::size_t> image_index;
  for (std::size_t i = 0; i < strip.images.size(); ++i) image_index[strip.images[i].id] = i;
  std::map<std::string, std::size_t> point_index;
  for (std::size_t p = 0; p < strip.points.size(); ++p) point_index[strip.points[p].id] = p;
  std::vector<ImagePointObservation> kept;
  for (const ImagePointObservation& o : strip.image_points) {
    const std::size_t image = image_index.at(o.image_id);
    const std::size_t point = point_index.at(o.point_id);
    if ((image + 120 - point * 120 / strip.points.size()) % 120 < 6) kept.push_back(o);
  }
  strip.image_points = kept;
  options.linear_solver = LinearSolver::kAutomatic;
  EXPECT_EQ(AdjustBundle(strip, options).solver.linear_solver, "sparse Schur");
}

TEST(BundleAdjustment, WeightedControlAndNoiseGiveSigma0NearOne) {
  NetworkSpec spec;
  spec.control_points = 6;
  spec.control_sigma_m = 0.002;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  const AdjustmentResult result = AdjustBundle(simulated.network);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_GT(result.statistics.redundancy, 100);
  EXPECT_TRUE(result.statistics.chi_square_passed) << "sigma0 " << result.statistics.sigma0;
  EXPECT_NEAR(result.statistics.sigma0, 1.0, 0.15);
  // Every point has a covariance; the relative precision is object size over RMS sigma.
  for (const AdjustedPoint& point : result.points) EXPECT_TRUE(point.has_covariance);
  EXPECT_NEAR(result.statistics.relative_precision,
              result.statistics.object_size_m / result.statistics.rms_point_sigma_m, 1e-9);
  const ErrorEllipsoid ellipsoid = result.points[0].Ellipsoid();
  EXPECT_NEAR(ellipsoid.semi_axes_m.squaredNorm(), result.points[0].covariance.trace(), 1e-20);
}

TEST(BundleAdjustment, NetworkWithoutDatumIsARankDefectNamingTheSimilarity) {
  NetworkSpec spec;
  spec.control_points = 0;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  try {
    AdjustBundle(simulated.network);
    FAIL() << "a network without datum was solved";
  } catch (const RankDefectError& e) {
    EXPECT_EQ(e.defect(), 7);
    for (const char* name : {"datum: translation x", "datum: translation y", "datum: translation z",
                             "datum: rotation about x", "datum: rotation about y",
                             "datum: rotation about z", "datum: scale"}) {
      EXPECT_THAT(e.undetermined(), Contains(std::string(name)));
    }
    EXPECT_THAT(e.what(), HasSubstr("rank defect of 7"));
  }
  // A taped distance fixes the scale: six remain.
  Network with_distance = simulated.network;
  with_distance.distances.push_back(
      {"T0", "T5", (simulated.true_points[0] - simulated.true_points[5]).norm(), 1e-4});
  try {
    AdjustBundle(with_distance);
    FAIL() << "a network without position and orientation was solved";
  } catch (const RankDefectError& e) {
    EXPECT_EQ(e.defect(), 6);
    EXPECT_THAT(e.undetermined(), ::testing::Not(Contains(std::string("datum: scale"))));
  }
}

TEST(BundleAdjustment, PointInOneImageIsNamedNotSolved) {
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(NetworkSpec{});
  Network network = simulated.network;
  network.points.push_back({"lonely", {0.0, 0.0, 1.0}});
  network.image_points.push_back({network.images[0].id, "lonely", {0.001, 0.001}, 1e-6});
  try {
    AdjustBundle(network);
    FAIL() << "a point seen in one image was solved";
  } catch (const RankDefectError& e) {
    EXPECT_THAT(e.what(), HasSubstr("point lonely (measured in 1 image"));
  }
}

TEST(BundleAdjustment, ImageSeeingTwoPointsIsARankDefectNamingIt) {
  // A defect that is no datum motion: an image with two points leaves two of its six
  // orientation parameters free, whatever the control.
  const Network network =
      test::WithImageSeeingTwoPoints(SimulateConvergentNetwork(NetworkSpec{}), "sparse");
  try {
    AdjustBundle(network);
    FAIL() << "an image with two points was solved";
  } catch (const RankDefectError& e) {
    EXPECT_EQ(e.defect(), 2);
    EXPECT_THAT(e.what(), HasSubstr("image sparse"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("datum:")));
  }
}

TEST(BundleAdjustment, FreeNetworkKeepsTheStartCentroidAndRecoversTheShape) {
  NetworkSpec spec;
  spec.control_points = 0;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  const Network network = NoiseFree(simulated);
  AdjustmentOptions options;
  options.datum.kind = DatumKind::kInnerConstraints;
  const AdjustmentResult result = AdjustBundle(network, options);
  EXPECT_THAT(result.datum, HasSubstr("defect 7"));
  EXPECT_EQ(result.statistics.unknowns,
            6 * spec.images + 3 * static_cast<int>(network.points.size()) - 7);

  // Inner constraints: centroid, orientation and scale of the start values are kept.
  const std::size_t n = network.points.size();
  Eigen::Matrix3Xd start(3, n), adjusted(3, n), truth(3, n);
  for (std::size_t p = 0; p < n; ++p) {
    start.col(static_cast<int>(p)) = network.points[p].point_in_world;
    adjusted.col(static_cast<int>(p)) = result.points[p].point_in_world;
    truth.col(static_cast<int>(p)) = simulated.true_points[p];
  }
  EXPECT_LT((start.rowwise().mean() - adjusted.rowwise().mean()).norm(), 1e-9);
  const Eigen::Matrix4d start_from_adjusted = Eigen::umeyama(adjusted, start, true);
  const double start_scale = std::cbrt(start_from_adjusted.topLeftCorner(3, 3).determinant());
  EXPECT_NEAR(start_scale, 1.0, 1e-9);
  // The shape is the truth's up to a similarity.
  const Eigen::Matrix4d truth_from_adjusted = Eigen::umeyama(adjusted, truth, true);
  const Eigen::Matrix3Xd mapped = (truth_from_adjusted.topLeftCorner<3, 3>() * adjusted).colwise() +
                                  truth_from_adjusted.topRightCorner<3, 1>();
  EXPECT_LT((mapped - truth).colwise().norm().maxCoeff(), 1e-9 * spec.diameter_m);
}

TEST(BundleAdjustment, MinimalConstraintsMustRemoveTheWholeDefect) {
  NetworkSpec spec;
  spec.control_points = 0;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  AdjustmentOptions options;
  options.datum.kind = DatumKind::kMinimalConstraints;
  // Seven coordinates of three points: a classical minimal datum.
  options.datum.fixed_coordinates = {{"T0", 0},  {"T0", 1},  {"T0", 2}, {"T40", 0},
                                     {"T40", 1}, {"T40", 2}, {"T79", 2}};
  const AdjustmentResult result = AdjustBundle(NoiseFree(simulated), options);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_EQ(result.points[0].covariance.norm(), 0.0);
  // Six only: the scale is left.
  options.datum.fixed_coordinates.pop_back();
  try {
    AdjustBundle(NoiseFree(simulated), options);
    FAIL();
  } catch (const RankDefectError& e) {
    EXPECT_EQ(e.defect(), 1);
  }
}

TEST(BundleAdjustment, TheodoliteAndTapeFixTheDatumWithOneControlPoint) {
  // The P-30's T-2 theodolite measures directions and zenith angles at two stations; with one
  // station's position fixed, zenith angles fix the tilt, a taped distance the scale, and one
  // known azimuth-free direction set leaves only the rotation about the vertical: fixed by a
  // second control coordinate.
  NetworkSpec spec;
  spec.control_points = 0;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  Network network = NoiseFree(simulated);
  const Eigen::Vector3d s1(-12.0, -10.0, 1.5);
  const Eigen::Vector3d s2(14.0, -9.0, 1.4);
  network.points.push_back({"S1", s1});
  network.points.push_back({"S2", s2 + Eigen::Vector3d(0.03, -0.02, 0.01)});
  network.control.push_back({"S1", s1, Eigen::Vector3d::Zero(), false});
  network.control.push_back({"S2", s2, {0.0, kFreeAxis, kFreeAxis}, false});
  network.stations.push_back({"T1", "S1", 0.1});
  network.stations.push_back({"T2", "S2", -0.2});
  const double truth_orientation[2] = {0.05, -0.3};
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d station = s == 0 ? s1 : s2;
    for (const int p : {0, 10, 30, 50, 79}) {
      const Eigen::Vector3d d = simulated.true_points[static_cast<std::size_t>(p)] - station;
      network.theodolite.push_back(
          {s == 0 ? "T1" : "T2", network.points[static_cast<std::size_t>(p)].id,
           std::remainder(std::atan2(d.x(), d.y()) - truth_orientation[s], 2.0 * M_PI),
           std::atan2(std::hypot(d.x(), d.y()), d.z()), 5e-6, 5e-6});
    }
  }
  network.distances.push_back({"S1", "S2", (s2 - s1).norm(), 1e-4});
  const AdjustmentResult result = AdjustBundle(network);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_LT(MaxPointError(result, simulated.true_points), 1e-8);
  EXPECT_NEAR(result.stations[0].orientation_rad, truth_orientation[0], 1e-9);
  EXPECT_NEAR(result.stations[1].orientation_rad, truth_orientation[1], 1e-9);
  EXPECT_GT(result.stations[0].orientation_sigma_rad, 0.0);
}

TEST(BundleAdjustment, RobustLossResistsABlunder) {
  NetworkSpec spec;
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(spec);
  Network network = simulated.network;
  network.image_points[17].point_in_image_m.x() += 100.0 * spec.image_sigma_m;
  AdjustmentOptions plain;
  AdjustmentOptions robust;
  robust.robust_loss = RobustLoss::kCauchy;
  const AdjustmentResult plain_result = AdjustBundle(network, plain);
  const AdjustmentResult robust_result = AdjustBundle(network, robust);
  EXPECT_LT(MaxPointError(robust_result, simulated.true_points),
            0.5 * MaxPointError(plain_result, simulated.true_points));
}

TEST(BundleAdjustment, InvalidInputNamesTheField) {
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(NetworkSpec{});
  Network network = simulated.network;
  network.image_points[3].sigma_m = -1.0;
  EXPECT_THAT([&] { AdjustBundle(network); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("image_points[3].sigma_m")));
  // A sigma so small that its weight overflows (it once gave a NaN gradient).
  network.image_points[3].sigma_m = 1e-300;
  EXPECT_THAT([&] { AdjustBundle(network); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr(
                  "image_points[3].sigma_m must be at least 1e-12 (m or rad), got 1e-300")));
  network = simulated.network;
  network.image_points[2].point_id = "nowhere";
  EXPECT_THAT([&] { AdjustBundle(network); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("'nowhere'")));
  network = simulated.network;
  network.images.push_back(network.images[0]);
  EXPECT_THAT([&] { AdjustBundle(network); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("a second time")));
  network = simulated.network;
  network.distances.push_back({"T1", "T1", 1.0, 1e-3});
  EXPECT_THROW(AdjustBundle(network), InvalidArgumentError);
}

TEST(BundleAdjustment, ReportsEveryIterationAndCanBeCancelled) {
  const test::SimulatedNetwork simulated = SimulateConvergentNetwork(NetworkSpec{});
  Reporter reporter;
  int reports = 0;
  reporter.OnProgress([&](const Progress& progress) {
    EXPECT_EQ(progress.stage, "bundle adjustment");
    EXPECT_THAT(std::string(progress.message), HasSubstr("cost"));
    ++reports;
    return ProgressAction::kContinue;
  });
  const AdjustmentResult result = AdjustBundle(simulated.network, {}, reporter);
  EXPECT_EQ(reports, static_cast<int>(result.solver.iterations.size()));
  EXPECT_GT(reports, 1);

  reporter.OnProgress([](const Progress& progress) {
    return progress.done >= 1 ? ProgressAction::kCancel : ProgressAction::kContinue;
  });
  const AdjustmentResult cancelled = AdjustBundle(simulated.network, {}, reporter);
  EXPECT_TRUE(cancelled.solver.cancelled);
  EXPECT_FALSE(cancelled.solver.converged);
  EXPECT_FALSE(cancelled.points[0].has_covariance);
}

}  // namespace
}  // namespace rtcal::adjust

namespace rtcal::adjust {
namespace {

TEST(ImagePointFromPixels, ConvertsPixelsAndSigmaToTheImageFrame) {
  const camera::DigitalSensor sensor(6000, 4000, 6e-6, 6e-6);
  const ImagePointObservation o = ImagePointFromPixels(
      "I0", "T1", sensor.centre_px() + Eigen::Vector2d(100.0, -50.0), 0.02, sensor);
  EXPECT_EQ(o.image_id, "I0");
  EXPECT_EQ(o.point_id, "T1");
  EXPECT_NEAR(o.point_in_image_m.x(), 100.0 * 6e-6, 1e-15);
  EXPECT_NEAR(o.point_in_image_m.y(), -50.0 * 6e-6, 1e-15);
  EXPECT_NEAR(o.sigma_m, 0.02 * 6e-6, 1e-20);
}

}  // namespace
}  // namespace rtcal::adjust
