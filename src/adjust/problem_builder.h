#pragma once

// The bundle adjustment's unknowns and observations, and the Ceres problem built from them.
//
// `AdjustmentModel` checks a `Network` once (ids, references, sigmas), holds the parameter
// values across the solves of one adjustment (data snooping and variance-component rounds start
// from the previous solution) and records, for every residual block, which observation it is and
// which parameter blocks it touches, so that the normal equations can be assembled from it
// (normal_equations.h) and residuals reported per observation.

#include <array>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/result.h"

namespace rtcal::adjust::internal {

class AdjustmentModel;

/// The observation equations of an adjustment's active observations and the manifolds of the
/// parameter blocks they use: what rtcal's minimiser and normal equations evaluate, and what a
/// Ceres problem is made of when Ceres solves. Built without a ceres::Problem, whose
/// construction and destruction (a residual block and its bookkeeping per observation) cost as
/// much as a few iterations on a BAL problem, all of it serial.
struct Equations {
  /// Per observation; null for an inactive one.
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  /// Per parameter block; null: Euclidean (or the block is in no active observation).
  std::vector<std::unique_ptr<ceres::Manifold>> manifolds;
  /// Per parameter block: its ambient size, 0 when it is in no active observation.
  std::vector<int> ambient_sizes;

  bool Active(std::size_t observation) const { return costs[observation] != nullptr; }
  /// Evaluates the active `observation`'s residuals at `model`'s current values into
  /// `residuals` (as many as it has; the cost functions whiten, so they are in units of its σ);
  /// false where they cannot be evaluated or are not finite. `parameters` is the caller's scratch.
  bool Residuals(const AdjustmentModel& model, std::size_t observation,
                 std::vector<const double*>* parameters, double* residuals) const;
};

/// What a parameter block is, for naming it in messages and mapping covariance back.
/// kPose: an image's rotation (quaternion tangent, 3) and projection centre (3), followed, for a
/// camera used by that image alone, by the camera's free interior parameters.
enum class BlockKind { kPose, kIntrinsics, kPoint, kOrientation };

struct ParameterBlock {
  BlockKind kind = BlockKind::kPoint;
  int owner = 0;  ///< Index of the image, camera, point or station.
  double* data = nullptr;
  int tangent_size = 0;  ///< 0 when constant.
  /// Points: the free axes; intrinsics: the free parameter indices; poses: the free indices of
  /// the interior parameters folded into the block (tangent coordinates 6, 7, …).
  std::vector<int> free_indices;
  /// Eliminated in the Schur complement (object points not linked to other points).
  bool eliminated = false;
};

/// One residual block: an observation of a given kind.
struct ObservationBlock {
  ObservationKind kind = ObservationKind::kImagePoint;
  int index = 0;            ///< Into the network's vector of that kind.
  int axis = 0;             ///< Control: the axis.
  int size = 0;             ///< Scalar residuals.
  int group = 0;            ///< Variance-component group.
  std::vector<int> blocks;  ///< Parameter block indices, in the cost function's order.
  bool active = true;       ///< False once data snooping removed it.
};

class AdjustmentModel {
 public:
  /// Validates `network` (throws InvalidArgumentError naming the element and field) and takes
  /// its start values. `fixed_coordinates` (minimal constraints) hold point axes at their start.
  AdjustmentModel(const Network& network,
                  const std::vector<std::pair<int, int>>& fixed_coordinates);

  const Network& network() const { return network_; }
  const std::vector<ParameterBlock>& blocks() const { return blocks_; }
  std::vector<ObservationBlock>& observations() { return observations_; }
  const std::vector<ObservationBlock>& observations() const { return observations_; }
  const std::vector<std::string>& group_names() const { return group_names_; }
  std::vector<double>& group_factors() { return group_factors_; }
  const std::vector<double>& group_factors() const { return group_factors_; }

  int PointIndex(const std::string& id) const;
  /// Block index of each point (−1 for points outside the problem: unobserved or check only).
  int PointBlock(int point) const { return point_block_[static_cast<std::size_t>(point)]; }
  /// Block index of each image's pose (−1 for images without observations).
  int PoseBlock(int image) const { return pose_block_[static_cast<std::size_t>(image)]; }
  /// Block index of a camera's own interior parameters; −1 when they are folded into the pose
  /// block of the one image that uses the camera (`FoldedImage`), or the camera is unused.
  int IntrinsicsBlock(int camera) const {
    return intrinsics_block_[static_cast<std::size_t>(camera)];
  }
  int FoldedImage(int camera) const { return folded_image_[static_cast<std::size_t>(camera)]; }
  int OrientationBlock(int station) const {
    return orientation_block_[static_cast<std::size_t>(station)];
  }
  int CameraOfImage(int image) const { return camera_of_image_[static_cast<std::size_t>(image)]; }
  /// Images each point is measured in, counting active observations only.
  std::vector<int> ImageCounts() const;

  /// A readable name of tangent coordinate `k` of block `b`: "image left rotation about x",
  /// "point P7 z", "camera p30 K3", "station T1 orientation".
  std::string CoordinateName(int b, int k) const;
  /// "image point P12 in image left", "control rim1 z", …
  std::string Describe(const ObservationBlock& observation) const;

  /// The cost functions of the active observations with the current group factors, and the
  /// manifolds of the blocks they use.
  Equations BuildEquations() const;
  /// A Ceres problem over `equations` (which it refers to and does not own) at the current
  /// values; the loss (null: none) applies to every residual block, in units of σ.
  std::unique_ptr<ceres::Problem> BuildProblem(const Equations& equations,
                                               const ceres::LossFunction* loss) const;

  /// The scalar sigma of component `k` of an observation, including its group factor.
  double Sigma(const ObservationBlock& observation, int k) const;

  /// Current values.
  Rigid3d CamFromWorld(int image) const;
  Eigen::Vector3d Point(int point) const;
  camera::CollinearityModel CameraModel(int camera) const;
  double Orientation(int station) const;
  /// Moves every parameter by the similarity x → centroid + scale·R·(x − centroid) + shift.
  void ApplySimilarity(const Eigen::Vector3d& centroid, double scale,
                       const Eigen::Matrix3d& rotation, const Eigen::Vector3d& shift);

 private:
  // Which points and images take part, which points are linked to others (not eliminated in the
  // Schur complement), and which point axes are held fixed.
  struct ParameterUse {
    std::vector<bool> point_used, point_linked, image_used;
    std::vector<std::array<bool, 3>> axis_fixed;
  };

  // The constructor's steps, in order: each checks its part of the network (throwing
  // InvalidArgumentError naming the element and field) and takes its start values.
  void TakeCameras();
  void TakeImages();
  void TakePoints();
  void CheckObservations() const;  // image points, control, distances
  void TakeStations();             // and the theodolite observations
  // Also sets the fixed control axes to their control values.
  ParameterUse ParameterUseOf(const std::vector<std::pair<int, int>>& fixed_coordinates);
  // A self-calibrating camera used by one free image alone (BAL problems, zoom lenses) goes into
  // that image's block: one block per image, as coarse as Ceres' Schur elimination likes it.
  // Sets `folded_image_`; returns each camera's free parameters, sorted.
  std::vector<std::vector<int>> FoldCameras(const ParameterUse& use);
  // The reduced (kept) blocks first in a fixed order, then eliminated points.
  void AddParameterBlocks(const ParameterUse& use);
  ceres::CostFunction* MakeCost(const ObservationBlock& observation) const;
  void AddObservationBlocks();

  Network network_;
  std::unordered_map<std::string, int> camera_index_, image_index_, point_index_, station_index_;
  std::vector<int> camera_of_image_;
  std::vector<int> station_point_;

  // Parameter values (stable storage: never resized after construction). Per image: quaternion
  // (Eigen order x, y, z, w), centre, and the interior parameters when its camera is folded in.
  std::vector<std::array<double, 17>> images_;
  std::vector<std::array<double, camera::CollinearityModel::kNumParameters>> intrinsics_;
  std::vector<int> folded_image_;
  std::vector<std::array<double, 3>> points_;
  std::vector<double> orientations_;

  std::vector<ParameterBlock> blocks_;
  std::vector<int> pose_block_, intrinsics_block_, point_block_, orientation_block_;
  std::vector<ObservationBlock> observations_;
  std::vector<std::string> group_names_;
  std::vector<double> group_factors_;
};

}  // namespace rtcal::adjust::internal
