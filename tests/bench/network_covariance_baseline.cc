#include "network_covariance_baseline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "rtcal/camera/collinearity_model.h"

namespace rtcal::bench {
namespace {

using camera::CollinearityModel;

// The Ceres block of a camera holds its parameters divided by these scales (powers of the start
// value of c), so that every column of the Jacobian has a comparable norm: unscaled, K2 in px⁻⁴ or
// m⁻⁴ differs from the poses by 20 orders of magnitude and SPARSE_QR reports a rank defect.
CollinearityModel::ParameterVector ParameterScales(double c) {
  return {c,     c,     c,   1 / (c * c), 1 / (c * c * c * c), 1 / (c * c * c * c * c * c),
          1 / c, 1 / c, 1.0, 1.0};
}

// One image point through rtcal's collinearity model, whitened by its sigma.
struct NetworkReprojectionError {
  NetworkReprojectionError(const Eigen::Vector2d& observed, double sigma,
                           const CollinearityModel::ParameterVector& scales)
      : observed_(observed), sigma_(sigma), scales_(scales) {}

  template <typename T>
  bool operator()(const T* scaled_intrinsics, const T* cam_from_world, const T* point_in_world,
                  T* residuals) const {
    T intrinsics[CollinearityModel::kNumParameters];
    for (int k = 0; k < CollinearityModel::kNumParameters; ++k) {
      intrinsics[k] = scaled_intrinsics[k] * scales_[k];
    }
    T point_in_cam[3];
    ceres::AngleAxisRotatePoint(cam_from_world, point_in_world, point_in_cam);
    for (int k = 0; k < 3; ++k) point_in_cam[k] += cam_from_world[3 + k];
    T predicted[2];
    if (!CollinearityModel::ImageFromCam(intrinsics, point_in_cam, predicted)) return false;
    residuals[0] = (predicted[0] - observed_.x()) / sigma_;
    residuals[1] = (predicted[1] - observed_.y()) / sigma_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& observed, double sigma,
                                     const CollinearityModel::ParameterVector& scales) {
    return new ceres::AutoDiffCostFunction<NetworkReprojectionError, 2,
                                           CollinearityModel::kNumParameters, 6, 3>(
        new NetworkReprojectionError(observed, sigma, scales));
  }

 private:
  Eigen::Vector2d observed_;
  double sigma_;
  CollinearityModel::ParameterVector scales_;
};

// A weighted control coordinate: (point[axis] − value) / σ.
struct ControlCoordinateError {
  int axis;
  double value;
  double sigma;
  template <typename T>
  bool operator()(const T* point, T* residual) const {
    residual[0] = (point[axis] - value) / sigma;
    return true;
  }
};

// A measured distance: (|a − b| − d) / σ.
struct DistanceError {
  double distance;
  double sigma;
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const T dx = a[0] - b[0];
    const T dy = a[1] - b[1];
    const T dz = a[2] - b[2];
    residual[0] = (ceres::sqrt(dx * dx + dy * dy + dz * dz) - distance) / sigma;
    return true;
  }
};

template <typename T>
std::map<std::string, int> IndexById(const std::vector<T>& items) {
  std::map<std::string, int> index;
  for (int i = 0; i < static_cast<int>(items.size()); ++i) index.emplace(items[i].id, i);
  return index;
}

}  // namespace

CeresNetworkProblem::CeresNetworkProblem(const adjust::Network& network)
    : problem_(std::make_unique<ceres::Problem>()) {
  const auto camera_index = IndexById(network.cameras);
  const auto image_index = IndexById(network.images);
  const auto point_index = IndexById(network.points);

  std::vector<CollinearityModel::ParameterVector> scales;
  for (const adjust::Camera& camera : network.cameras) {
    scales.push_back(ParameterScales(camera.model.c_m()));
    intrinsics_.push_back(camera.model.parameters());
    for (int k = 0; k < CollinearityModel::kNumParameters; ++k) {
      intrinsics_.back()[k] /= scales.back()[k];
    }
  }
  for (const adjust::Image& image : network.images) {
    const Eigen::Quaterniond& q = image.cam_from_world.rotation;
    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    std::array<double, 6> pose;
    ceres::QuaternionToAngleAxis(wxyz, pose.data());
    for (int k = 0; k < 3; ++k) pose[3 + k] = image.cam_from_world.translation[k];
    poses_.push_back(pose);
  }
  for (const adjust::ObjectPoint& point : network.points) points_.push_back(point.point_in_world);

  ceres::Problem& problem = *problem_;
  for (const adjust::ImagePointObservation& observation : network.image_points) {
    const int image = image_index.at(observation.image_id);
    const int camera = camera_index.at(network.images[image].camera_id);
    problem.AddResidualBlock(NetworkReprojectionError::Create(observation.point_in_image_m,
                                                              observation.sigma_m, scales[camera]),
                             nullptr, intrinsics_[camera].data(), poses_[image].data(),
                             points_[point_index.at(observation.point_id)].data());
    ++residuals_;
  }
  for (std::size_t i = 0; i < network.cameras.size(); ++i) {
    double* block = intrinsics_[i].data();
    if (!problem.HasParameterBlock(block)) continue;
    const auto& free = network.cameras[i].free_parameters;
    std::vector<int> constant;
    for (int k = 0; k < CollinearityModel::kNumParameters; ++k) {
      if (std::find(free.begin(), free.end(), k) == free.end()) constant.push_back(k);
    }
    if (free.empty()) {
      problem.SetParameterBlockConstant(block);
    } else if (!constant.empty()) {
      problem.SetManifold(block,
                          new ceres::SubsetManifold(CollinearityModel::kNumParameters, constant));
    }
  }
  // The control as rtcal takes it (rtcal/adjust/network.h): σ 0 holds an axis at its control
  // coordinate, a finite σ weights it, kFreeAxis leaves it free; and the distances. Without
  // either (a free network) the first two images are held (12 ≥ 7 constraints).
  bool control_datum = false;
  for (const adjust::ControlPoint& control : network.control) {
    Eigen::Vector3d& point = points_[point_index.at(control.point_id)];
    if (control.check_only || !problem.HasParameterBlock(point.data())) continue;
    std::vector<int> held;
    for (int axis = 0; axis < 3; ++axis) {
      const double sigma = control.sigma_m[axis];
      if (sigma == 0.0) {
        point[axis] = control.point_in_world[axis];
        held.push_back(axis);
      } else if (std::isfinite(sigma)) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<ControlCoordinateError, 1, 3>(
                new ControlCoordinateError{axis, control.point_in_world[axis], sigma}),
            nullptr, point.data());
        ++residuals_;
      } else {
        continue;
      }
      control_datum = true;
    }
    if (held.size() == 3) {
      problem.SetParameterBlockConstant(point.data());
    } else if (!held.empty()) {
      problem.SetManifold(point.data(), new ceres::SubsetManifold(3, held));
    }
  }
  for (const adjust::DistanceObservation& distance : network.distances) {
    double* a = points_[point_index.at(distance.point_a)].data();
    double* b = points_[point_index.at(distance.point_b)].data();
    if (!problem.HasParameterBlock(a) || !problem.HasParameterBlock(b)) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DistanceError, 1, 3, 3>(
                                 new DistanceError{distance.distance_m, distance.sigma_m}),
                             nullptr, a, b);
    linked_.insert(a);
    linked_.insert(b);
    ++residuals_;
    control_datum = true;
  }
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (!problem.HasParameterBlock(poses_[i].data())) continue;
    if ((i < 2 && !control_datum) || network.images[i].fixed) {
      problem.SetParameterBlockConstant(poses_[i].data());
    }
  }
  for (Eigen::Vector3d& point : points_) {
    point_blocks_.push_back(problem.HasParameterBlock(point.data()) ? point.data() : nullptr);
  }
}

std::vector<double*> CeresNetworkProblem::VariablePoints() {
  std::vector<double*> variable;
  for (double* point : point_blocks_) {
    if (point != nullptr && !problem_->IsParameterBlockConstant(point)) variable.push_back(point);
  }
  return variable;
}

std::vector<double*> CeresNetworkProblem::EliminatedPoints() {
  std::vector<double*> eliminated;
  for (double* point : VariablePoints()) {
    if (!linked_.count(point)) eliminated.push_back(point);
  }
  return eliminated;
}

std::vector<double*> CeresNetworkProblem::ReducedBlocks() {
  std::vector<double*> reduced;
  for (double* point : VariablePoints()) {
    if (linked_.count(point)) reduced.push_back(point);
  }
  for (auto& pose : poses_) {
    if (problem_->HasParameterBlock(pose.data())) reduced.push_back(pose.data());
  }
  for (auto& intrinsics : intrinsics_) {
    if (problem_->HasParameterBlock(intrinsics.data())) reduced.push_back(intrinsics.data());
  }
  return reduced;
}

CeresCovarianceTiming TimeCeresPointCovariance(const adjust::Network& network, int num_threads) {
  CeresNetworkProblem ceres_network(network);
  ceres::Problem& problem = ceres_network.problem();
  CeresCovarianceTiming timing;
  timing.residuals = ceres_network.residuals();
  std::vector<std::pair<const double*, const double*>> blocks;
  for (const double* point : ceres_network.VariablePoints()) blocks.emplace_back(point, point);
  timing.points = static_cast<int>(blocks.size());

  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  options.num_threads = num_threads;
  ceres::Covariance covariance(options);
  const auto start = std::chrono::steady_clock::now();
  timing.ok = covariance.Compute(blocks, &problem);
  timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<double*>& points = ceres_network.point_blocks();
  timing.point_covariance.assign(points.size(), Eigen::Matrix3d::Zero());
  if (timing.ok) {
    for (std::size_t p = 0; p < points.size(); ++p) {
      const double* block = points[p];
      if (block == nullptr || problem.IsParameterBlockConstant(block)) continue;
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> c;
      covariance.GetCovarianceBlock(block, block, c.data());
      timing.point_covariance[p] = c;
      timing.trace_sum_m2 += c.trace();
    }
  }
  return timing;
}

}  // namespace rtcal::bench
