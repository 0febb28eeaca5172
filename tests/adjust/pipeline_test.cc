// Orientation feeding the adjustment: the network initialisation of rtcal::orient gives the
// start values, the bundle adjustment refines them; control in the foreground fixes the datum
// like any control.

#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/orient/network_initialisation.h"

#include "simulated_network.h"

namespace rtcal::adjust {
namespace {

/// The network's start values replaced by those of orient::InitialiseNetwork.
Network Initialised(const Network& network) {
  std::vector<orient::NetworkImage> images;
  for (const Image& image : network.images) {
    orient::NetworkImage initial{image.id, network.cameras[0].model, {}};
    for (const ImagePointObservation& o : network.image_points) {
      if (o.image_id == image.id)
        initial.measurements.push_back({o.point_id, {o.point_in_image_m, o.sigma_m}});
    }
    images.push_back(std::move(initial));
  }
  std::vector<orient::NetworkControlPoint> control;
  for (const ControlPoint& c : network.control) control.push_back({c.point_id, c.point_in_world});
  const orient::NetworkInitialisation start = orient::InitialiseNetwork(images, control);
  EXPECT_TRUE(start.undetermined.empty());
  EXPECT_FALSE(start.model_frame_only);
  Network initialised = network;
  for (Image& image : initialised.images) image.cam_from_world = start.cam_from_world.at(image.id);
  for (ObjectPoint& point : initialised.points)
    point.point_in_world = start.points_in_world.at(point.id);
  return initialised;
}

/// The largest point error in units of its predicted standard error (per axis).
double WorstStandardisedError(const AdjustmentResult& result,
                              const std::vector<Eigen::Vector3d>& truth) {
  double worst = 0.0;
  for (std::size_t p = 0; p < truth.size(); ++p) {
    const Eigen::Vector3d error = result.points[p].point_in_world - truth[p];
    const Eigen::Vector3d sigma = result.points[p].StandardErrors();
    for (int k = 0; k < 3; ++k) {
      if (sigma(k) > 0.0) worst = std::max(worst, std::abs(error(k)) / sigma(k));
    }
  }
  return worst;
}

TEST(OrientThenAdjust, InitialisationFromControlConvergesToTheTruth) {
  test::NetworkSpec spec;
  spec.control_points = 5;
  spec.start_position_error_m = 2.0;  // the simulated start is useless; orientation replaces it
  spec.start_angle_error_rad = 0.5;
  const test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  const AdjustmentResult result = AdjustBundle(Initialised(simulated.network));
  EXPECT_TRUE(result.solver.converged) << result.solver.termination;
  EXPECT_TRUE(result.statistics.chi_square_passed) << result.statistics.sigma0;
  // 80 points × 3 axes: beyond 4.5 σ has a probability of 0.2 % for all of them together.
  EXPECT_LT(WorstStandardisedError(result, simulated.true_points), 4.5);
}

TEST(OrientThenAdjust, ForegroundControlAloneFixesTheDatum) {
  // No control on the reflector: four points on the ground in front of it, seen in the images
  // that look over them (Hallert's foreground control).
  test::NetworkSpec spec;
  spec.control_points = 0;
  spec.seed = 5;
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  Network& network = simulated.network;
  const std::vector<Eigen::Vector3d> foreground = {
      {6.8, 0.5, -0.5}, {0.4, 6.9, -0.4}, {-6.9, -0.3, -0.6}, {-0.2, -6.8, -0.5}};
  std::mt19937_64 random(9);
  std::normal_distribution<double> noise(0.0, spec.image_sigma_m);
  const camera::CollinearityModel model = test::SimulatedCamera();
  for (std::size_t k = 0; k < foreground.size(); ++k) {
    const std::string id = "F" + std::to_string(k);
    network.points.push_back({id, foreground[k] + Eigen::Vector3d(0.03, -0.02, 0.04)});
    simulated.true_points.push_back(foreground[k]);
    network.control.push_back({id, foreground[k], Eigen::Vector3d::Constant(0.001), false});
    for (const Image& image : simulated.truth.images) {
      const auto xy = model.ImageFromCam(image.cam_from_world * foreground[k]);
      if (!xy || std::abs(xy->x()) > 0.018 || std::abs(xy->y()) > 0.012) continue;
      network.image_points.push_back(
          {image.id, id, *xy + Eigen::Vector2d(noise(random), noise(random)), spec.image_sigma_m});
    }
  }
  const AdjustmentResult result = AdjustBundle(network);
  EXPECT_TRUE(result.solver.converged);
  EXPECT_EQ(result.datum, "control points and distances");
  EXPECT_LT(WorstStandardisedError(result, simulated.true_points), 4.5);
  for (std::size_t k = 0; k < foreground.size(); ++k) {
    EXPECT_GE(result.points[network.points.size() - foreground.size() + k].image_count, 2);
  }
}

}  // namespace
}  // namespace rtcal::adjust
