#include "rtcal/io/bal_network.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"

namespace rtcal::io {
namespace {

// BAL's camera frame is rtcal's rotated by 180° about x: M = diag(1, −1, −1) as a quaternion.
const Eigen::Quaterniond kRtcalFromBalCam(0.0, 1.0, 0.0, 0.0);

std::string CameraId(int index) { return fmt::format("c{}", index); }
std::string PointId(int index) { return fmt::format("p{}", index); }

}  // namespace

BalNetwork ToNetwork(const BalProblem& problem) {
  using Parameter = camera::CollinearityModel::Parameter;
  const int num_cameras = static_cast<int>(problem.cameras.size());
  const int num_points = static_cast<int>(problem.points.size());
  BalNetwork converted;
  adjust::Network& network = converted.network;

  network.cameras.reserve(problem.cameras.size());
  network.images.reserve(problem.cameras.size());
  for (int i = 0; i < num_cameras; ++i) {
    const BalCamera& bal = problem.cameras[i];
    const double f = bal[kBalF];
    if (!(f > 0.0) || !std::isfinite(f)) {
      throw InvalidArgumentError(fmt::format("BAL camera {} focal length", i), "a number > 0",
                                 fmt::format("{}", f));
    }
    camera::CollinearityModel::ParameterVector parameters{};
    parameters[Parameter::kC] = f;
    parameters[Parameter::kK1] = bal[kBalK1] / (f * f);
    parameters[Parameter::kK2] = bal[kBalK2] / (f * f * f * f);
    network.cameras.push_back({CameraId(i),
                               camera::CollinearityModel(parameters),
                               {Parameter::kC, Parameter::kK1, Parameter::kK2}});
    Rigid3d cam_from_world;
    cam_from_world.rotation = (kRtcalFromBalCam * BalRotation(bal)).normalized();
    cam_from_world.translation =
        kRtcalFromBalCam * Eigen::Vector3d(bal[kBalTx], bal[kBalTy], bal[kBalTz]);
    network.images.push_back({CameraId(i), CameraId(i), cam_from_world});
  }

  // Observations in front of their camera, counted per point.
  CheckBalIndices(problem);
  std::vector<int> in_front;
  in_front.reserve(problem.observations.size());
  std::vector<int> count(problem.points.size(), 0);
  for (int i = 0; i < static_cast<int>(problem.observations.size()); ++i) {
    const BalObservation& observation = problem.observations[i];
    const Eigen::Vector3d p_cam = BalPointInCamera(problem.cameras[observation.camera_index],
                                                   problem.points[observation.point_index]);
    if (!(p_cam.z() < 0.0)) {
      ++converted.dropped_behind_camera;
      continue;
    }
    in_front.push_back(i);
    ++count[observation.point_index];
  }

  std::vector<int> network_index(problem.points.size(), -1);
  for (int i = 0; i < num_points; ++i) {
    if (count[i] < 2) {  // also a point no camera sees in front
      ++converted.dropped_points;
      converted.dropped_observations_of_dropped_points += count[i];
      continue;
    }
    network_index[i] = static_cast<int>(network.points.size());
    converted.point_index.push_back(i);
    network.points.push_back({PointId(i), problem.points[i]});
  }

  network.image_points.reserve(in_front.size());
  converted.observation_index.reserve(in_front.size());
  for (const int i : in_front) {
    const BalObservation& observation = problem.observations[i];
    const int point = network_index[observation.point_index];
    if (point < 0) continue;
    // The ids copied from the images and points, formatted once each.
    network.image_points.push_back({network.images[observation.camera_index].id,
                                    network.points[point].id,
                                    {observation.xy_px.x(), -observation.xy_px.y()},
                                    1.0});
    converted.observation_index.push_back(i);
  }
  return converted;
}

BalProblem FromAdjustment(const BalProblem& problem, const BalNetwork& converted,
                          const adjust::AdjustmentResult& result) {
  using Parameter = camera::CollinearityModel::Parameter;
  const adjust::Network& network = converted.network;
  if (result.cameras.size() != network.cameras.size() ||
      result.images.size() != network.images.size() ||
      result.points.size() != network.points.size() ||
      network.cameras.size() != problem.cameras.size() ||
      converted.point_index.size() != network.points.size()) {
    throw InvalidArgumentError(
        "result", "an adjustment of ToNetwork(problem)",
        fmt::format("{} cameras, {} images, {} points for a network of {}, {}, {}",
                    result.cameras.size(), result.images.size(), result.points.size(),
                    network.cameras.size(), network.images.size(), network.points.size()));
  }
  BalProblem adjusted = problem;
  for (std::size_t i = 0; i < problem.cameras.size(); ++i) {
    BalCamera& bal = adjusted.cameras[i];
    const auto& parameters = result.cameras[i].model.parameters();
    const double f = parameters[Parameter::kC];
    bal[kBalF] = f;
    bal[kBalK1] = parameters[Parameter::kK1] * f * f;
    bal[kBalK2] = parameters[Parameter::kK2] * f * f * f * f;
    // Back to BAL's frame: R = M⁻¹·R', t = M⁻¹·t' (M is its own inverse).
    const Rigid3d& pose = result.images[i].cam_from_world;
    const Eigen::AngleAxisd rotation(kRtcalFromBalCam.conjugate() * pose.rotation);
    const Eigen::Vector3d rodrigues = rotation.angle() * rotation.axis();
    const Eigen::Vector3d translation = kRtcalFromBalCam.conjugate() * pose.translation;
    for (int k = 0; k < 3; ++k) {
      bal[kBalRx + k] = rodrigues[k];
      bal[kBalTx + k] = translation[k];
    }
  }
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    adjusted.points[converted.point_index[i]] = result.points[i].point_in_world;
  }
  return adjusted;
}

BalProblem KeptObservations(const BalProblem& problem, const BalNetwork& converted) {
  BalProblem kept;
  kept.cameras = problem.cameras;
  kept.points = problem.points;
  kept.observations.reserve(converted.observation_index.size());
  for (const int i : converted.observation_index) {
    if (i < 0 || i >= static_cast<int>(problem.observations.size())) {
      throw InvalidArgumentError(
          "converted.observation_index",
          fmt::format("< {}, the problem's observations (ToNetwork(problem))",
                      problem.observations.size()),
          fmt::format("{}", i));
    }
    kept.observations.push_back(problem.observations[static_cast<std::size_t>(i)]);
  }
  return kept;
}

adjust::AdjustmentOptions BalAdjustmentOptions(const BalSolveOptions& options) {
  adjust::AdjustmentOptions adjustment;
  adjustment.datum.kind = adjust::DatumKind::kInnerConstraints;
  adjustment.compute_covariance = false;
  adjustment.data_snooping.enabled = false;
  adjustment.estimate_variance_components = false;
  adjustment.robust_loss = adjust::RobustLoss::kNone;
  adjustment.linear_solver = options.linear_solver;
  adjustment.num_threads = options.num_threads;
  adjustment.max_iterations = options.max_iterations;
  adjustment.function_tolerance = options.function_tolerance;
  adjustment.parameter_tolerance = options.parameter_tolerance;
  adjustment.gradient_tolerance = options.gradient_tolerance;
  adjustment.estimates_at_iteration_limit = options.estimates_at_iteration_limit;
  return adjustment;
}

BalSolution SolveBalProblem(const BalProblem& problem, const BalSolveOptions& options,
                            const Reporter& reporter) {
  const BalNetwork converted = ToNetwork(problem);
  const auto start = std::chrono::steady_clock::now();
  const adjust::AdjustmentResult result =
      adjust::AdjustBundle(converted.network, BalAdjustmentOptions(options), reporter);
  BalSolution solution;
  solution.adjustment_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  solution.adjusted = FromAdjustment(problem, converted, result);
  solution.initial_cost = BalCost(problem);
  solution.final_cost = BalCost(solution.adjusted);
  solution.initial_cost_kept = BalCost(problem, converted.observation_index);
  solution.final_cost_kept = BalCost(solution.adjusted, converted.observation_index);
  solution.kept_observations = static_cast<int>(converted.observation_index.size());
  solution.dropped_behind_camera = converted.dropped_behind_camera;
  solution.dropped_points = converted.dropped_points;
  solution.dropped_observations_of_dropped_points =
      converted.dropped_observations_of_dropped_points;
  solution.solver = result.solver;
  solution.iterations = std::max(0, static_cast<int>(result.solver.iterations.size()) - 1);
  return solution;
}

}  // namespace rtcal::io
