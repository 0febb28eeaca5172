#pragma once

// Private pieces shared by the orientation solvers: the collinearity cost functor, the Ceres
// solve with rtcal's options, the σ0 / χ² summary and covariance extraction. Only the orient
// sources include this (Ceres is heavy to compile; see ../shared/notes/deps.md).

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <ceres/ceres.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/dependency_logging.h"
#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/statistics.h"
#include "rtcal/orient/image_observation.h"

namespace rtcal::orient::internal {

// Image residual of one observation, in units of its sigma. Parameters: the camera's rotation
// cam_from_world as an Eigen quaternion (x, y, z, w), its projection centre in the world and the
// world point; p_cam = R · (X − C), so that the centre's covariance comes out directly in world
// metres.
struct CollinearityError {
  CollinearityError(const camera::CollinearityModel& camera, const ImagePoint& image)
      : intrinsics_(camera.parameters()), image_(image) {}

  template <typename T>
  bool operator()(const T* rotation_xyzw, const T* centre_in_world, const T* point_in_world,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> cam_from_world(rotation_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> centre(centre_in_world);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> point(point_in_world);
    const Eigen::Matrix<T, 3, 1> point_in_cam = cam_from_world * (point - centre);
    std::array<T, camera::CollinearityModel::kNumParameters> intrinsics;
    for (int i = 0; i < camera::CollinearityModel::kNumParameters; ++i) {
      intrinsics[static_cast<std::size_t>(i)] = T(intrinsics_[static_cast<std::size_t>(i)]);
    }
    T xy[2];
    if (!camera::CollinearityModel::ImageFromCam(intrinsics.data(), point_in_cam.data(), xy)) {
      return false;
    }
    residual[0] = (T(image_.point_in_image_m.x()) - xy[0]) / T(image_.sigma_m);
    residual[1] = (T(image_.point_in_image_m.y()) - xy[1]) / T(image_.sigma_m);
    return true;
  }

  static ceres::CostFunction* Create(const camera::CollinearityModel& camera,
                                     const ImagePoint& image) {
    return new ceres::AutoDiffCostFunction<CollinearityError, 2, 4, 3, 3>(
        new CollinearityError(camera, image));
  }

 private:
  camera::CollinearityModel::ParameterVector intrinsics_;
  ImagePoint image_;
};

// Spread across the principal axis, relative to the spread along it, below which points count as
// collinear (well above rounding of exactly collinear input, well below any usable geometry).
constexpr double kCollinearRatio = 1e-6;

// Whether `points` (fewer than 3, coincident or on one line) leave a rotation about their line
// undetermined.
inline bool IsCollinear(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return true;
  const Eigen::Vector3d singular =
      Eigen::JacobiSVD<Eigen::Matrix3d>(ScatterAboutCentroid(points)).singularValues();
  return !(singular(1) > kCollinearRatio * kCollinearRatio * singular(0));
}

// Solves `problem` to rounding level and fills the summary's solver part.
inline LeastSquaresSummary Solve(const LeastSquaresOptions& options, ceres::Problem* problem) {
  ceres::Solver::Options solver_options;
  // A pose or a point alone: a dense QR of the few columns. A relative orientation carries every
  // model point as a block: with hundreds of points the dense QR of all their columns took
  // seconds per iteration, where eliminating the points (Ceres picks them as the independent set)
  // leaves a 5 × 5 system.
  constexpr int kBlocksForSchur = 8;
  solver_options.linear_solver_type =
      problem->NumParameterBlocks() > kBlocksForSchur ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = 1e-20;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;
  ceres::Solver::Summary solver_summary;
  QuietDependencyLogging();
  ceres::Solve(solver_options, problem, &solver_summary);
  if (solver_summary.termination_type == ceres::FAILURE ||
      !std::isfinite(solver_summary.final_cost)) {
    throw SolveError("least-squares refinement failed: " + solver_summary.message);
  }
  LeastSquaresSummary summary;
  summary.converged = solver_summary.termination_type == ceres::CONVERGENCE;
  summary.iterations = static_cast<int>(solver_summary.iterations.size());
  summary.observations = problem->NumResiduals();
  summary.unknowns = solver_summary.num_effective_parameters_reduced;
  summary.redundancy = summary.observations - summary.unknowns;
  // Ceres' cost is ½·vᵀPv with the residuals already whitened by their sigmas.
  const double weighted_square_sum = 2.0 * solver_summary.final_cost;
  if (summary.redundancy > 0) {
    summary.sigma0 = std::sqrt(weighted_square_sum / summary.redundancy);
    const double alpha = options.chi_square_alpha;
    const double lower = ChiSquareQuantile(alpha / 2.0, summary.redundancy);
    const double upper = ChiSquareQuantile(1.0 - alpha / 2.0, summary.redundancy);
    summary.chi_square_passed = weighted_square_sum >= lower && weighted_square_sum <= upper;
  }
  return summary;
}

// Covariance blocks (tangent space) of the listed parameter blocks; throws GeometryError naming
// `what` when the normal equations are rank deficient.
inline std::vector<Eigen::MatrixXd> CovarianceBlocks(
    ceres::Problem* problem, const std::vector<std::pair<const double*, const double*>>& blocks,
    const std::string& what) {
  ceres::Covariance::Options covariance_options;
  // SPARSE_QR (SuiteSparse) rather than DENSE_SVD: it reports a rank-deficient Jacobian by
  // failing, and avoids Ceres' dense Eigen SVD path, whose allocations ASan flags as
  // mismatched between Ceres' Eigen build and ours for problems with many point parameters.
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  QuietDependencyLogging();
  if (!covariance.Compute(blocks, problem)) {
    throw GeometryError(what +
                        ": the normal equations are rank deficient (the observations do "
                        "not determine every parameter)");
  }
  std::vector<Eigen::MatrixXd> result;
  for (const auto& [a, b] : blocks) {
    const int rows = problem->ParameterBlockTangentSize(a);
    const int cols = problem->ParameterBlockTangentSize(b);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(rows, cols);
    covariance.GetCovarianceBlockInTangentSpace(a, b, block.data());
    result.emplace_back(block);
  }
  return result;
}

// Ceres' quaternion tangent δ is half the rotation vector (EigenQuaternionManifold::Plus is
// [cos|δ|, sin|δ|·δ/|δ|] ⊗ q, a turn by 2|δ|): a tangent covariance's rotation rows and columns
// scale by this to radians of rotation.
inline constexpr double kRotationPerQuaternionTangent = 2.0;

// The joint covariance (tangent space) of the listed parameter blocks: block i's tangent
// coordinates follow block i − 1's. Throws as CovarianceBlocks.
inline Eigen::MatrixXd JointCovariance(ceres::Problem* problem,
                                       const std::vector<const double*>& blocks,
                                       const std::string& what) {
  std::vector<Eigen::Index> offset = {0};
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    offset.push_back(offset.back() + problem->ParameterBlockTangentSize(blocks[i]));
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  const std::vector<Eigen::MatrixXd> values = CovarianceBlocks(problem, pairs, what);
  Eigen::MatrixXd joint(offset.back(), offset.back());
  std::size_t k = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j, ++k) {
      const Eigen::MatrixXd& value = values[k];
      joint.block(offset[i], offset[j], value.rows(), value.cols()) = value;
      // Below the diagonal only: Ceres' diagonal blocks are not symmetric to the last bit.
      if (j > i) joint.block(offset[j], offset[i], value.cols(), value.rows()) = value.transpose();
    }
  }
  return joint;
}

// The joint covariance of a rotation (a quaternion block on Ceres' quaternion manifold) and one
// more block, the rotation's rows and columns in radians of rotation: the pose covariance of a
// resection (rotation, centre) and of a relative orientation (rotation, base direction).
inline Eigen::MatrixXd RotationAndBlockCovariance(ceres::Problem* problem, const double* quaternion,
                                                  const double* other, const std::string& what) {
  Eigen::MatrixXd covariance = JointCovariance(problem, {quaternion, other}, what);
  covariance.topRows(3) *= kRotationPerQuaternionTangent;
  covariance.leftCols(3) *= kRotationPerQuaternionTangent;
  return covariance;
}

}  // namespace rtcal::orient::internal
