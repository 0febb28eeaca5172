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
// products over the images that see it. A point seen by most of the images (a convergent
// network, where S is dense anyway) is instead a column block of one BLAS-3 product per batch of
// 64 points — the rank update S −= Y Yᵀ, and Q_cc W V⁻¹ for the covariance: a 500-image ring of
// 2,000 targets solved in 31 s instead of 75 s and its covariance took 13 s instead of 130 s.

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <ceres/ceres.h>

#include "adjust/problem_builder.h"
#include "adjust/reduced_inverse.h"

namespace rtcal::adjust::internal {

/// Points that see most of the reduced system (ReducedNormalEquations::SeesMostOfReducedSystem)
/// taken together by one BLAS-3 product: the rank update of the elimination, Q_cc W V⁻¹ of the
/// covariance (3 columns each).
inline constexpr int kDenseBatch = 64;

/// One observation evaluated at the current values, as the assembly evaluates it: the whitened
/// residuals (predicted − observed) / σ and, per parameter block of the observation (the model's
/// `ObservationBlock::blocks`, in their order), the Jacobian in tangent coordinates, size × tangent
/// size, row-major; no columns for a block held constant. Scratch that keeps its buffers' capacity
/// from one observation to the next, so that evaluating allocates nothing once warm.
struct ObservationJacobian {
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::VectorXd residual;
  std::vector<RowMatrix> blocks;
  // The cost function's own: its Jacobians in ambient coordinates (where a manifold differs),
  // and the pointers it is called with.
  std::vector<RowMatrix> ambient;
  std::vector<double*> ambient_pointers;
  std::vector<const double*> parameters;
};

/// A point's block (t ≤ 3) and its part of a step, with fixed maximum sizes so that the assembly
/// allocates nothing per point.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;

struct EliminatedPoint {
  int block = -1;
  SmallMatrix v;          ///< t × t, t = the point's tangent size.
  SmallMatrix v_inverse;  ///< Meaningful when `invertible`.
  bool invertible = false;
  SmallVector gradient;  ///< The point's part of the gradient Jᵀv.
  /// Its W blocks: [w_begin, w_end) in ReducedNormalEquations' list (`W`, `WBlock`).
  int w_begin = 0;
  int w_end = 0;
};

/// A step of the unknowns in tangent coordinates: the reduced vector and one vector per
/// eliminated point (in `eliminated()` order).
struct TangentStep {
  Eigen::VectorXd reduced;
  std::vector<SmallVector> eliminated;
};

/// How S is held for the rank analysis and the covariance: dense (n_c × n_c), or sparse (its
/// block pairs that observations connect), for large networks whose points are each seen by few
/// images. Levenberg–Marquardt steps (`SolveDamped`) need the dense form.
enum class ReducedForm { kDense, kSparse };

class ReducedNormalEquations {
 public:
  /// Evaluates every active observation's Jacobian at the current values and assembles S. The
  /// Jacobians are the cost functions' own, taken to tangent coordinates by the equations'
  /// manifolds; the observations are split over `num_threads` threads (the loss function is not
  /// applied). No Jacobian is kept: `VisitJacobians` evaluates them again where they are wanted
  /// (a million observations' Jacobians would be more memory than the rest of the adjustment).
  ReducedNormalEquations(const AdjustmentModel& model, const Equations& equations,
                         int num_threads = 1, ReducedForm form = ReducedForm::kDense);

  /// Evaluates and assembles again at the current parameter values (same observations); forms
  /// the undamped S (`schur()`) only when `reduce`.
  void Evaluate(bool reduce);

  const AdjustmentModel& model() const { return model_; }
  int num_threads() const { return num_threads_; }
  int reduced_size() const { return reduced_size_; }
  /// Offset of block `b` in the reduced vector, −1 when b is eliminated or constant.
  int ReducedOffset(int b) const { return reduced_offset_[static_cast<std::size_t>(b)]; }
  /// Tangent size of block `b` in the system, 0 when it is constant or absent.
  int BlockSize(int b) const { return block_size_[static_cast<std::size_t>(b)]; }
  /// Index into `eliminated()` of block `b`, −1 when it is not an eliminated point.
  int EliminatedIndex(int b) const { return eliminated_index_[static_cast<std::size_t>(b)]; }
  /// The undamped S of the last `Evaluate(true)`, dense form; a step (`SolveDamped`) takes its
  /// storage, so that asking for it after one throws `InternalError`, as does the sparse form.
  const Eigen::MatrixXd& schur() const;
  bool sparse() const { return form_ == ReducedForm::kSparse; }
  /// The undamped S of the last `Evaluate(true)`, sparse form: its upper triangle, with every
  /// entry of the block pairs that observations connect (numerical zeros included, so that the
  /// pattern is the structure's).
  const Eigen::SparseMatrix<double>& sparse_schur() const;
  /// The diagonal of U (the reduced blocks' own information, before the points are eliminated):
  /// the scale against which the rank analysis measures what the elimination leaves.
  const Eigen::VectorXd& unreduced_diagonal() const { return unreduced_diagonal_; }
  /// The reduced part of the gradient Jᵀv (the eliminated points' parts are in `eliminated()`).
  const Eigen::VectorXd& reduced_gradient() const { return reduced_gradient_; }
  /// ½ vᵀv over the whitened residuals at the values of the last evaluation.
  double cost() const { return cost_; }
  /// ½ vᵀv at the current values without evaluating anything else (a trial step's cost), split
  /// over the threads; false when a cost function fails or gives a non-finite residual.
  bool EvaluateCost(double* cost) const;
  /// Whether `EvaluateTrial` may be used: it keeps a second set of what an evaluation writes, W
  /// above all, which is allowed up to 64 MiB (a few times S for the networks whose steps are
  /// cheap enough for a cost evaluation to count).
  bool CanEvaluateTrial() const;
  /// `Evaluate(false)` at the current values (a trial step's point), the last evaluation kept
  /// aside: the trial's is then the current one, unless `DiscardTrial` brings the last one back
  /// (the parameter values are the caller's to restore). `cost` receives the trial's cost; false,
  /// the last evaluation back, when an observation cannot be evaluated there.
  bool EvaluateTrial(double* cost);
  void DiscardTrial() { SwapWithSpare(); }
  const std::vector<EliminatedPoint>& eliminated() const { return eliminated_; }
  /// Whether eliminated point i's W blocks span at least half the reduced rows (every point of a
  /// convergent network): its block pairs are then most of S, and batched BLAS-3 products beat
  /// small products per pair.
  bool SeesMostOfReducedSystem(std::size_t i) const { return 2 * point_rows_[i] >= reduced_size_; }
  /// Evaluates each active observation (a residual block in `ids`) at the current values and
  /// hands it to `visit(k, jacobian)`, k indexing model.observations(), on the threads: `visit`
  /// runs concurrently and may write only what belongs to k. Throws `SolveError` as the
  /// assembly does for an observation that cannot be evaluated.
  void VisitJacobians(
      const std::function<void(std::size_t, const ObservationJacobian&)>& visit) const;
  /// The reduced blocks, in offset order.
  const std::vector<int>& reduced_blocks() const { return reduced_blocks_; }
  /// W block k of the list (an eliminated point's are [w_begin, w_end)): the reduced block it
  /// connects the point to, and the matrix (n_a × t).
  int WBlock(int k) const { return w_blocks_[static_cast<std::size_t>(k)].block; }
  Eigen::Map<const Eigen::MatrixXd> W(int k) const {
    const WEntry& entry = w_blocks_[static_cast<std::size_t>(k)];
    return {w_values_.get() + entry.offset, entry.rows, entry.cols};
  }

  /// The Levenberg–Marquardt step: solves (N + diag(d)) δ = −Jᵀv through the reduced system
  /// S_d = U + diag(d_c) − Σ W (V + diag(d_p))⁻¹ Wᵀ, with `damping` d given in the layout of a
  /// step. False when S_d is not numerically positive definite.
  bool SolveDamped(const TangentStep& damping, TangentStep* step) const;
  /// Frees what only the steps use once no more steps are to come (U and the threads' sums), so
  /// that they do not add to the peak of what follows; S, V, W and the gradient stay. A step
  /// after it needs an `Evaluate` first.
  void ReleaseScratch();

  /// Multiplies the full normal matrix's generalised inverse (given by its reduced part
  /// `reduced_inverse`) with right-hand sides given per block: returns x = N⁻ b, both as
  /// (reduced vector, eliminated point vectors).
  void Solve(const ReducedInverse& reduced_inverse, const Eigen::MatrixXd& b_reduced,
             const std::vector<Eigen::MatrixXd>& b_eliminated, Eigen::MatrixXd* x_reduced,
             std::vector<Eigen::MatrixXd>* x_eliminated) const;

 private:
  /// One thread's share of an evaluation: its sums and its scratch space (reused, so that the
  /// assembly allocates nothing per observation once warm).
  struct Partial {
    std::vector<double> unreduced;  ///< U's blocks (`u_blocks_`)
    Eigen::VectorXd gradient;
    double cost = 0.0;
    ObservationJacobian observation;
  };
  void AssembleGroups(std::size_t begin, std::size_t end, Partial* partial);
  /// Observation k at the current values into `jacobian`; throws `SolveError` when its cost
  /// function fails or gives a non-finite residual.
  void EvaluateObservation(int k, ObservationJacobian* jacobian) const;
  /// `matrix` as an n_c × n_c matrix: its storage kept when it has that size, else a new one
  /// asked to be backed by huge pages (core/huge_pages.h). Contents unspecified.
  Eigen::MatrixXd& SquareScratch(Eigen::MatrixXd* matrix) const;
  /// The index in `u_blocks_` of U's block (a, b), o_a ≤ o_b.
  int UnreducedBlock(int a, int b) const;
  /// Forms S = U + diag(d_c) − Σ W (V + diag(d_p))⁻¹ Wᵀ in `schur` (upper triangle; n_c × n_c
  /// from SquareScratch) and, when `rhs` is not null, adds W (V + diag(d_p))⁻¹ g_p to it, with
  /// `inverses` the points' (V + diag(d_p))⁻¹; undamped where `damping` is null (then the
  /// points' own inverses, the points not invertible left out). The threads take the block
  /// columns of S in contiguous runs of about equal work, each going through all the points for
  /// the block pairs in its columns: no thread writes where another does, so that S needs no
  /// n_c × n_c part per thread, summed at every step, and each element of it is summed in the
  /// same order on any number of threads.
  void FormReduced(const TangentStep* damping, const std::vector<SmallMatrix>* inverses,
                   Eigen::MatrixXd* schur, Eigen::VectorXd* rhs) const;
  /// FormReduced's elimination over the columns [first, last) of S (block boundaries), and
  /// the rows [first, last) of rhs.
  void EliminateColumns(int first, int last, const TangentStep* damping,
                        const std::vector<SmallMatrix>* inverses, Eigen::MatrixXd* schur,
                        Eigen::VectorXd* rhs) const;
  /// The sparse form's S: its block pattern on first use, then U's blocks less each point's
  /// W V⁻¹ Wᵀ, the threads taking runs of block columns as FormReduced does, into
  /// `sparse_schur_`.
  void FormSparseReduced();

  const AdjustmentModel& model_;
  ReducedForm form_ = ReducedForm::kDense;
  /// The sparse form's block pattern: per reduced block (in offset order) its partners k ≤ it as
  /// (index in reduced_blocks_, offset of the n_k × n_b block in `sparse_values_`), sorted.
  std::vector<std::vector<std::pair<int, std::size_t>>> sparse_partners_;
  std::vector<double> sparse_values_;
  Eigen::SparseMatrix<double> sparse_schur_;
  /// The cost function of each observation (null: inactive) and the manifolds; the caller keeps
  /// them alive as long as this.
  const Equations& equations_;
  int num_threads_ = 1;
  int reduced_size_ = 0;
  std::vector<int> reduced_offset_;
  std::vector<int> eliminated_index_;
  std::vector<int> block_size_;
  std::vector<int> reduced_blocks_;
  /// Observations grouped by the eliminated point they touch: group 0 none, group i + 1 point i.
  std::vector<int> group_start_;
  std::vector<int> order_;
  /// A nonzero of a manifold's plus Jacobian (ambient row, tangent column).
  struct PlusEntry {
    int row;
    int column;
    double value;
  };
  /// Per block: the nonzeros of its manifold's plus Jacobian at the current values (empty for
  /// Euclidean blocks: the identity), and the ambient size.
  std::vector<std::vector<PlusEntry>> plus_jacobian_;
  std::vector<const ceres::Manifold*> manifolds_;  ///< Per block; null: Euclidean.
  std::vector<int> ambient_size_;
  /// The W blocks of all eliminated points, in one allocation (column-major, rows × cols).
  struct WEntry {
    int block;
    int rows;
    int cols;
    std::size_t offset;
  };
  std::vector<WEntry> w_blocks_;
  std::size_t w_size_ = 0;
  std::unique_ptr<double[]> w_values_;
  /// U's blocks: the pairs of reduced blocks (a, b), o_a ≤ o_b, that an observation touches
  /// together (an image's pose with itself, and with its camera's interior parameters), each
  /// n_a × n_b column-major at `offset` in `unreduced_`. U has no other nonzeros: held dense, it
  /// was an n_c × n_c matrix per thread, summed and copied at every iteration, for a BAL problem's
  /// 49 blocks of 9 × 9 on the diagonal.
  struct UBlock {
    int row;  ///< Offsets in the reduced system.
    int column;
    int rows;
    int cols;
    std::size_t offset;
  };
  std::vector<UBlock> u_blocks_;
  /// Per block a: (b, index into u_blocks_) of U's blocks (a, b), sorted by b.
  std::vector<std::vector<std::pair<int, int>>> u_partners_;
  std::size_t unreduced_size_ = 0;
  std::vector<double> unreduced_;  ///< U's blocks' values.
  /// S, undamped, or the damped system of the last step (then not `schur_current_`).
  mutable Eigen::MatrixXd schur_;
  mutable bool schur_current_ = false;
  Eigen::VectorXd unreduced_diagonal_;
  Eigen::VectorXd reduced_gradient_;
  double cost_ = 0.0;
  std::vector<EliminatedPoint> eliminated_;
  /// Per eliminated point: the rows of the reduced system its W blocks span (Σ n_a).
  std::vector<int> point_rows_;
  /// Running sums of the elimination's work per reduced block (in offset order), for splitting
  /// S's columns over the threads.
  std::vector<double> column_work_;
  std::vector<Partial> partials_;  ///< One per thread.
  /// The other set of what an evaluation writes, for EvaluateTrial (empty until it is used).
  struct Evaluation {
    std::unique_ptr<double[]> w_values;
    std::vector<EliminatedPoint> eliminated;
    std::vector<double> unreduced;
    Eigen::VectorXd unreduced_diagonal;
    Eigen::VectorXd reduced_gradient;
    double cost = 0.0;
    std::vector<std::vector<PlusEntry>> plus_jacobian;
  };
  Evaluation spare_;
  void SwapWithSpare();
};

/// The covariance of every parameter block in tangent coordinates, from the reduced inverse.
class BlockCovariance {
 public:
  /// `reduced_inverse` is Q_cc (S⁻¹, or a generalised inverse with zero rows and columns for
  /// the coordinates a minimal datum holds), dense or selected (sparse).
  BlockCovariance(const ReducedNormalEquations& normal, ReducedInverse reduced_inverse);

  /// The tangent covariance between blocks a and b. Defined for any two reduced blocks, a
  /// reduced block and an eliminated point it is connected to, and an eliminated point with
  /// itself; zero-sized for constant blocks.
  Eigen::MatrixXd Block(int a, int b) const;
  /// The prediction J Q Jᵀ of observation k (size × size) from its Jacobian.
  Eigen::MatrixXd Predicted(std::size_t k, const ObservationJacobian& jacobian) const;
  const ReducedInverse& reduced_inverse() const { return reduced_inverse_; }

 private:
  /// Q_pp and Q_cp of point i block by block (a point seen by few of the reduced blocks), or of
  /// `count` points at once by one product with all of Q_cc (points seen by most).
  void SparseCross(std::size_t i);
  void DenseCross(const std::size_t* batch, std::size_t count, Eigen::MatrixXd* y_buffer,
                  Eigen::MatrixXd* product_buffer);
  /// Q_cp of `point` with `reduced_block` (n_a × t, in place), or an empty map when they are not
  /// connected.
  Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> Cross(int reduced_block,
                                                                   std::size_t point) const;

  /// Q_cc's block (oa … + na, ob … + nb) times `right` added to `sum`: in place from the dense
  /// form, through the selected inverse from the sparse one.
  template <typename Right, typename Sum>
  void AddReducedProduct(int oa, int na, int ob, int nb, const Right& right, Sum&& sum) const {
    if (reduced_inverse_.dense()) {
      sum.noalias() += reduced_inverse_.matrix().block(oa, ob, na, nb) * right;
    } else {
      sum.noalias() += reduced_inverse_.Block(oa, na, ob, nb) * right;
    }
  }

  const ReducedNormalEquations& normal_;
  ReducedInverse reduced_inverse_;
  /// Per eliminated point: Q_pp, and Q_cp over its connected reduced blocks as one matrix
  /// (Σ n_a × t, in the point's W order) with its (block, first row) index sorted by block.
  std::vector<Eigen::MatrixXd> point_covariance_;
  std::vector<Eigen::MatrixXd> cross_;
  std::vector<std::vector<std::pair<int, int>>> cross_index_;
};

}  // namespace rtcal::adjust::internal
