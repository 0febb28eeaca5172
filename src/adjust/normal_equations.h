#pragma once

// The normal equations of a bundle adjustment in reduced (Schur-complement) form, and the
// covariance computed through them.
//
// With the unknowns split into reduced ones (orientations, interior parameters, station
// orientations, linked points: "c") and eliminated object points ("p"), the normal matrix is
//
//     N = | U   W |     U dense n_c × n_c, V block diagonal (one ≤ 3×3 block per point),
//         | Wᵀ  V |     W sparse (a point's block touches only the images that see it),
//
// and S = U − W V⁻¹ Wᵀ. The covariance follows without ever forming N⁻¹:
//
//     Q_cc = S⁻¹,   Q_cp,i = −Q_cc W_i V_i⁻¹,   Q_pp,i = V_i⁻¹ + V_i⁻¹ W_iᵀ Q_cc W_i V_i⁻¹.
//
// Ceres' own ceres::Covariance cannot do this for gauge-free problems and factorises the full
// Jacobian; here only S (n_c × n_c) is factorised, once, and each point costs a few small
// products over the images that see it.

#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "adjust/problem_builder.h"

namespace rtcal::adjust::internal {

/// The Jacobian of one observation: (block index, size × tangent block) for each non-constant
/// parameter block, whitened.
struct ObservationJacobian {
  std::vector<std::pair<int, Eigen::MatrixXd>> blocks;
  Eigen::VectorXd residual;  ///< Whitened residuals (predicted − observed) / σ.
};

/// A point's block (t ≤ 3) and its W blocks (a reduced block's tangent, at most 16, × t), with
/// fixed maximum sizes so that the assembly allocates nothing per observation.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
using WMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 16, 3>;

struct EliminatedPoint {
  int block = -1;
  SmallMatrix v;          ///< t × t, t = the point's tangent size.
  SmallMatrix v_inverse;  ///< Meaningful when `invertible`.
  bool invertible = false;
  /// Reduced block index → W block (n_a × t); kept only when the Jacobians are.
  std::vector<std::pair<int, Eigen::MatrixXd>> w;
};

class ReducedNormalEquations {
 public:
  /// Evaluates every active observation's Jacobian at the current values and assembles S;
  /// keeps the Jacobians (`jacobians()`) when asked, for the residual statistics.
  ReducedNormalEquations(const AdjustmentModel& model, ceres::Problem& problem,
                         const std::vector<ceres::ResidualBlockId>& ids, bool store_jacobians);

  int reduced_size() const { return reduced_size_; }
  /// Offset of block `b` in the reduced vector, −1 when b is eliminated or constant.
  int ReducedOffset(int b) const { return reduced_offset_[static_cast<std::size_t>(b)]; }
  /// Tangent size of block `b` in the system, 0 when it is constant or absent.
  int BlockSize(int b) const { return block_size_[static_cast<std::size_t>(b)]; }
  /// Index into `eliminated()` of block `b`, −1 when it is not an eliminated point.
  int EliminatedIndex(int b) const { return eliminated_index_[static_cast<std::size_t>(b)]; }
  const Eigen::MatrixXd& schur() const { return schur_; }
  /// The diagonal of U (the reduced blocks' own information, before the points are eliminated):
  /// the scale against which the rank analysis measures what the elimination leaves.
  const Eigen::VectorXd& unreduced_diagonal() const { return unreduced_diagonal_; }
  const std::vector<EliminatedPoint>& eliminated() const { return eliminated_; }
  /// Jacobians of the observations, parallel to model.observations() (empty for inactive ones;
  /// empty altogether unless stored).
  const std::vector<ObservationJacobian>& jacobians() const { return jacobians_; }
  /// The reduced blocks, in offset order.
  const std::vector<int>& reduced_blocks() const { return reduced_blocks_; }

  /// Multiplies the full normal matrix's generalised inverse (given by its reduced part
  /// `reduced_inverse`) with right-hand sides given per block: returns x = N⁻ b, both as
  /// (reduced vector, eliminated point vectors).
  void Solve(const Eigen::MatrixXd& reduced_inverse, const Eigen::MatrixXd& b_reduced,
             const std::vector<Eigen::MatrixXd>& b_eliminated, Eigen::MatrixXd* x_reduced,
             std::vector<Eigen::MatrixXd>* x_eliminated) const;

 private:
  int reduced_size_ = 0;
  std::vector<int> reduced_offset_;
  std::vector<int> eliminated_index_;
  std::vector<int> block_size_;
  std::vector<int> reduced_blocks_;
  Eigen::MatrixXd schur_;
  Eigen::VectorXd unreduced_diagonal_;
  std::vector<EliminatedPoint> eliminated_;
  std::vector<ObservationJacobian> jacobians_;
};

/// The covariance of every parameter block in tangent coordinates, from the reduced inverse.
class BlockCovariance {
 public:
  /// `reduced_inverse` is Q_cc (S⁻¹, or a generalised inverse with zero rows and columns for
  /// the coordinates a minimal datum holds).
  BlockCovariance(const ReducedNormalEquations& normal, Eigen::MatrixXd reduced_inverse);

  /// The tangent covariance between blocks a and b. Defined for any two reduced blocks, a
  /// reduced block and an eliminated point it is connected to, and an eliminated point with
  /// itself; zero-sized for constant blocks.
  Eigen::MatrixXd Block(int a, int b) const;
  /// Jᵀ-weighted prediction J Q Jᵀ of one observation (size × size).
  Eigen::MatrixXd Predicted(const ObservationJacobian& jacobian) const;
  const Eigen::MatrixXd& reduced_inverse() const { return reduced_inverse_; }

 private:
  const ReducedNormalEquations& normal_;
  Eigen::MatrixXd reduced_inverse_;
  /// Per eliminated point: Q_pp and the blocks Q_cp,i[a] (n_a × t) for its connected reduced
  /// blocks a.
  std::vector<Eigen::MatrixXd> point_covariance_;
  std::vector<std::vector<std::pair<int, Eigen::MatrixXd>>> cross_;
};

}  // namespace rtcal::adjust::internal
