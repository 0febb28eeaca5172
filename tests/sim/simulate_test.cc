// The simulator: determinism, the projection conventions (comparator → fiducial transform → image
// frame, pixels → image frame), blunders, and a determined network.

#include "rtcal/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/units.h"
#include "rtcal/sim/scenario.h"

#include "sim_test_util.h"

namespace rtcal {
namespace {

// Rounding of a projection and an affine map of image-sized numbers (0.1 m): ~1e-17 m each;
// the fitted interior orientation adds a least-squares solve of 4 fiducials.
constexpr double kExactM = 1e-12;

std::map<std::string, Eigen::Vector3d> TruePositions(const sim::Truth& truth) {
  std::map<std::string, Eigen::Vector3d> positions;
  for (const sim::TruePoint& p : truth.points) positions[p.id] = p.position_m;
  return positions;
}

// Every image point, reduced to the image frame, minus its true projection.
void ExpectReprojectsExactly(const sim::SimulatedProject& simulated) {
  const auto positions = TruePositions(simulated.truth);
  const camera::CollinearityModel& model = simulated.truth.cameras.front().model;
  int checked = 0;
  for (std::size_t i = 0; i < simulated.project.images.size(); ++i) {
    const io::ProjectImage& image = simulated.project.images[i];
    const sim::TrueImage& truth_image = simulated.truth.images[i];
    ASSERT_EQ(image.id, truth_image.id);
    const std::vector<Eigen::Vector2d> xy = test::ImageFramePoints(simulated.project, image);
    for (std::size_t k = 0; k < xy.size(); ++k) {
      const auto projected =
          model.ImageFromCam(truth_image.cam_from_world * positions.at(image.points[k].point_id));
      ASSERT_TRUE(projected.has_value());
      EXPECT_LT((xy[k] - *projected).norm(), kExactM)
          << image.id << " point " << image.points[k].point_id;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(SimulateProject, SameSeedGivesTheSameProjectAndTruth) {
  const sim::Scenario scenario = test::PlatePairScenario();
  const sim::SimulatedProject a = sim::SimulateProject(scenario);
  const sim::SimulatedProject b = sim::SimulateProject(scenario);
  EXPECT_EQ(sim::TruthJson(a.truth), sim::TruthJson(b.truth));
  ASSERT_EQ(a.project.images.size(), b.project.images.size());
  for (std::size_t i = 0; i < a.project.images.size(); ++i) {
    const auto& pa = a.project.images[i].points;
    const auto& pb = b.project.images[i].points;
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k) {
      EXPECT_EQ(pa[k].point_id, pb[k].point_id);
      EXPECT_EQ(pa[k].xy, pb[k].xy);  // bit for bit
    }
    ASSERT_EQ(a.project.images[i].fiducials.size(), b.project.images[i].fiducials.size());
    for (std::size_t k = 0; k < a.project.images[i].fiducials.size(); ++k) {
      EXPECT_EQ(a.project.images[i].fiducials[k].point_in_comparator,
                b.project.images[i].fiducials[k].point_in_comparator);
    }
  }
  ASSERT_EQ(a.project.control.size(), b.project.control.size());
  for (std::size_t k = 0; k < a.project.control.size(); ++k) {
    EXPECT_EQ(a.project.control[k].control.point_in_world,
              b.project.control[k].control.point_in_world);
  }

  sim::Scenario other = scenario;
  other.seed += 1;
  EXPECT_NE(sim::TruthJson(sim::SimulateProject(other).truth), sim::TruthJson(a.truth));
}

TEST(SimulateProject, NoiseFreePlatesReprojectThroughTheFiducialTransform) {
  sim::Scenario scenario = test::PlatePairScenario();
  scenario.noise.noise_free = true;  // placement and deformation stay: interior orientation's job
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  // The plates really were moved and deformed on the comparator.
  const auto& comparator_from_image = *simulated.truth.images.front().comparator_from_image;
  EXPECT_GT(comparator_from_image.col(2).norm(), 1e-4);
  EXPECT_GT(std::abs(comparator_from_image(0, 1)), 1e-6);
  EXPECT_EQ(simulated.project.images.front().frame, io::MeasurementFrame::kComparator);
  EXPECT_EQ(simulated.project.images.front().fiducials.size(), 4u);
  ExpectReprojectsExactly(simulated);
  // The stereo normal case sees every target in both images.
  EXPECT_EQ(simulated.project.images[0].points.size(), simulated.truth.points.size());
  EXPECT_EQ(simulated.project.images[1].points.size(), simulated.truth.points.size());
}

TEST(SimulateProject, NoiseFreePixelsReprojectThroughTheSensor) {
  sim::Scenario scenario = test::ConvergentDigitalScenario();
  scenario.noise.noise_free = true;
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  EXPECT_EQ(simulated.project.images.front().frame, io::MeasurementFrame::kPixels);
  EXPECT_EQ(simulated.project.images.size(), 8u);
  ExpectReprojectsExactly(simulated);
}

TEST(SimulateProject, TheTrueSurfaceIsTheDesignPlusTheDeviations) {
  const sim::SimulatedProject simulated = sim::SimulateProject(test::PlatePairScenario());
  const double f = simulated.truth.design_focal_length_m;
  double sum_squares = 0.0;
  for (const sim::TruePoint& p : simulated.truth.points) {
    EXPECT_NEAR(p.position_m.z(), p.position_m.head<2>().squaredNorm() / (4 * f) + p.dz_m, 1e-12);
    sum_squares += p.dz_m * p.dz_m;
  }
  const double rms = std::sqrt(sum_squares / simulated.truth.points.size());
  EXPECT_GT(rms, 0.0015);  // 3 mm rms drawn over 29 targets
  EXPECT_LT(rms, 0.0045);
  ASSERT_TRUE(simulated.truth.best_fit_focal_length_m.has_value());
  EXPECT_NEAR(*simulated.truth.best_fit_focal_length_m, f, 0.02);
}

TEST(SimulateProject, BlundersAreRecordedWhereTheyWereAdded) {
  sim::Scenario scenario = test::PlatePairScenario();
  scenario.noise.noise_free = true;
  scenario.blunders = {0.05, 10.0, 50.0};
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  std::size_t observations = 0;
  for (const io::ProjectImage& image : simulated.project.images)
    observations += image.points.size();
  ASSERT_EQ(simulated.truth.blunders.size(),
            static_cast<std::size_t>(std::llround(0.05 * observations)));
  const auto positions = TruePositions(simulated.truth);
  const camera::CollinearityModel& model = simulated.truth.cameras.front().model;
  std::set<std::pair<std::string, std::string>> blundered;
  for (const sim::Blunder& blunder : simulated.truth.blunders) {
    EXPECT_GE(blunder.size_sigmas, 10.0);
    EXPECT_LE(blunder.size_sigmas, 50.0);
    EXPECT_NEAR(blunder.offset_m.norm(), blunder.size_sigmas * scenario.noise.image_sigma, 1e-15);
    blundered.insert({blunder.image_id, blunder.point_id});
  }
  EXPECT_EQ(blundered.size(), simulated.truth.blunders.size());
  for (std::size_t i = 0; i < simulated.project.images.size(); ++i) {
    const io::ProjectImage& image = simulated.project.images[i];
    const std::vector<Eigen::Vector2d> xy = test::ImageFramePoints(simulated.project, image);
    for (std::size_t k = 0; k < xy.size(); ++k) {
      const Eigen::Vector2d error =
          xy[k] - *model.ImageFromCam(simulated.truth.images[i].cam_from_world *
                                      positions.at(image.points[k].point_id));
      const auto it =
          std::find_if(simulated.truth.blunders.begin(), simulated.truth.blunders.end(),
                       [&](const sim::Blunder& b) {
                         return b.image_id == image.id && b.point_id == image.points[k].point_id;
                       });
      if (it == simulated.truth.blunders.end()) {
        EXPECT_LT(error.norm(), kExactM);
      } else {
        EXPECT_LT((error - it->offset_m).norm(), kExactM);
      }
    }
  }
}

// The 1959 datum: rim heights, the centre's x and y, one azimuth coordinate and the taped pins
// determine the network (no rank defect); the adjusted points lie within their standard errors
// of the truth and data snooping finds the injected blunders.
TEST(SimulateProject, TheControlDeterminesThePlatePairAndSnoopingFindsTheBlunders) {
  sim::Scenario scenario = test::PlatePairScenario();
  scenario.blunders = {0.03, 20.0, 50.0};
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  const adjust::Network network = test::NetworkOf(simulated);
  adjust::AdjustmentOptions options = simulated.project.adjustment;
  options.num_threads = 1;
  const adjust::AdjustmentResult result = adjust::AdjustBundle(network, options);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_GT(result.statistics.sigma0, 0.7);
  EXPECT_LT(result.statistics.sigma0, 1.3);

  const auto removed = test::RemovedImagePoints(network, result);
  // In a stereo pair only the y-parallax part of a blunder is redundant (an x error moves the
  // point in depth): each image y has redundancy ~1/2, a minimal detectable blunder of
  // 4.13 / √(1/2) ≈ 5.8 σ at α = 0.001 and 80 % power. Those beyond 8 σ in y must be found.
  ASSERT_FALSE(simulated.truth.blunders.empty());
  int detectable = 0;
  for (const sim::Blunder& blunder : simulated.truth.blunders) {
    if (std::abs(blunder.offset_m.y()) < 8.0 * scenario.noise.image_sigma) continue;
    ++detectable;
    EXPECT_TRUE(removed.count({blunder.image_id, blunder.point_id}))
        << "blunder of " << blunder.size_sigmas << " sigma on " << blunder.point_id << " in "
        << blunder.image_id << " not found";
  }

  EXPECT_GT(detectable, 0);
  // Points with an undetectable (x-parallax) blunder are off in depth; the others are not.
  std::set<std::string> blundered_points;
  for (const sim::Blunder& blunder : simulated.truth.blunders) {
    blundered_points.insert(blunder.point_id);
  }
  const auto positions = TruePositions(simulated.truth);
  int outside = 0;
  for (const adjust::AdjustedPoint& point : result.points) {
    if (blundered_points.count(point.id)) continue;
    const Eigen::Vector3d error = point.point_in_world - positions.at(point.id);
    const Eigen::Vector3d sigma = point.StandardErrors();
    for (int axis = 0; axis < 3; ++axis) {
      if (sigma[axis] == 0.0) continue;  // held by the datum
      if (std::abs(error[axis]) > 3.0 * sigma[axis]) ++outside;
    }
  }
  EXPECT_LE(outside, 2) << "of " << 3 * result.points.size() << " coordinates beyond 3 sigma";
}

// Rim heights, centre, azimuth and a taped distance between two foreground control points
// determine a convergent digital network; with 8 images every blunder of 10 σ or more is found.
TEST(SimulateProject, TheControlDeterminesTheConvergentNetworkAndSnoopingFindsTheBlunders) {
  sim::Scenario scenario = test::ConvergentDigitalScenario();
  scenario.blunders = {0.02, 10.0, 50.0};
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  const adjust::Network network = test::NetworkOf(simulated);
  adjust::AdjustmentOptions options = simulated.project.adjustment;
  options.num_threads = 1;
  const adjust::AdjustmentResult result = adjust::AdjustBundle(network, options);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_GT(result.statistics.sigma0, 0.8);
  EXPECT_LT(result.statistics.sigma0, 1.2);
  const auto removed = test::RemovedImagePoints(network, result);
  ASSERT_FALSE(simulated.truth.blunders.empty());
  for (const sim::Blunder& blunder : simulated.truth.blunders) {
    EXPECT_TRUE(removed.count({blunder.image_id, blunder.point_id}))
        << blunder.size_sigmas << " sigma on " << blunder.point_id << " in " << blunder.image_id;
  }
  EXPECT_LE(removed.size(), simulated.truth.blunders.size() + 2);  // few false alarms
}

TEST(SimulateProject, APointSeenOnceIsAScenarioError) {
  sim::Scenario scenario = test::PlatePairScenario();
  scenario.stations.base_m = 30.0;  // the images barely overlap
  scenario.path = "scenario.yaml";
  try {
    sim::SimulateProject(scenario);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "stations");
    EXPECT_NE(std::string(e.what()).find("seen in"), std::string::npos);
  }
}

}  // namespace
}  // namespace rtcal

namespace rtcal {
namespace {

// The bundled default: every target on both plates, and the 1959 datum determines it.
TEST(SimulateProject, TheOhio40ScenarioIsADeterminedPlatePair) {
  const sim::Scenario scenario =
      sim::ReadScenario(std::string(RTCAL_SOURCE_DIR) + "/calib/ohio40.yaml");
  const sim::SimulatedProject simulated = sim::SimulateProject(scenario);
  ASSERT_EQ(simulated.truth.points.size(), 63u);  // Table II's 62 and the centre
  ASSERT_EQ(simulated.project.images.size(), 2u);
  for (const io::ProjectImage& image : simulated.project.images) {
    EXPECT_EQ(image.points.size(), 63u) << image.id;
  }
  EXPECT_EQ(simulated.truth.rim_ids.size(), 16u);
  EXPECT_TRUE(simulated.truth.blunders.empty());
  // Table IV's point 16 (+83 mm).
  for (const sim::TruePoint& p : simulated.truth.points) {
    if (p.id == "16") {
      EXPECT_DOUBLE_EQ(p.dz_m, 0.083);
    }
  }
  const adjust::Network network = test::NetworkOf(simulated);
  adjust::AdjustmentOptions options = simulated.project.adjustment;
  options.num_threads = 1;
  const adjust::AdjustmentResult result = adjust::AdjustBundle(network, options);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_GT(result.statistics.sigma0, 0.6);
  EXPECT_LT(result.statistics.sigma0, 1.4);
  const auto positions = TruePositions(simulated.truth);
  double sum_squares = 0.0;
  for (const adjust::AdjustedPoint& point : result.points) {
    sum_squares += (point.point_in_world - positions.at(point.id)).squaredNorm();
  }
  const double rms = std::sqrt(sum_squares / result.points.size());
  // The paper's ±10 mm per point including orientation, for a 1:3.7 base and 1.2 mm readings.
  EXPECT_LT(rms, 0.015) << "rms 3-D point error " << rms << " m";
  std::cout << "ohio40: rms 3-D point error " << rms * 1e3 << " mm, rms point sigma "
            << result.statistics.rms_point_sigma_m * 1e3 << " mm, sigma0 "
            << result.statistics.sigma0 << ", best-fit f of the truth "
            << *simulated.truth.best_fit_focal_length_m / kFoot << " ft\n";
}

}  // namespace
}  // namespace rtcal
