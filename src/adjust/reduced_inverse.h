#pragma once

// Q_cc, the inverse of the reduced normal matrix S with the coordinates a minimal datum holds
// removed (their rows and columns zero), in one of two forms:
//
// - dense: the whole n_c × n_c inverse, by a blocked Cholesky on the threads. Right for the
//   convergent networks, whose S is dense anyway, and for any network up to a few thousand
//   reduced unknowns.
// - sparse: a fill-reducing sparse Cholesky factor of S (Eigen's SimplicialLLT with AMD) and the
//   selected inverse on the factor's pattern, by Takahashi's recurrence (Takahashi, Fagan & Chin
//   1973; Erisman & Tinney 1975): every entry (i, j) with L(i, j) ≠ 0 structurally, which
//   includes every pair of reduced coordinates an observation connects (S(i, j) ≠ 0) — all that
//   the points' covariances, the redundancy numbers and the parameter blocks' own covariances
//   read — in about the work and memory of the factor, instead of n_c² memory and n_c³ time.
//   Entries off the pattern are solved for when asked (the columns of the block, through the
//   factor). Neither Eigen, SuiteSparse's CHOLMOD nor Ceres offers a selected inverse; Ceres'
//   own ceres::Covariance factorises the whole Jacobian instead.
//
// Both forms factorise the matrix scaled to unit diagonal: the unscaled one mixes units over
// many orders of magnitude.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace rtcal::adjust::internal {

class ReducedInverse {
 public:
  /// The dense inverse of `schur` (both triangles) without the `held` coordinates (sorted), on
  /// `threads` threads. Throws SolveError if the rest is not positive definite.
  static ReducedInverse Dense(const Eigen::MatrixXd& schur, const std::vector<int>& held,
                              int threads);
  /// The selected inverse of `upper` (S's upper triangle, with every structurally connected
  /// entry present) without the `held` coordinates (sorted). Throws SolveError if the rest is
  /// not positive definite.
  static ReducedInverse Sparse(const Eigen::SparseMatrix<double>& upper,
                               const std::vector<int>& held);

  ReducedInverse(ReducedInverse&&) noexcept;
  ReducedInverse& operator=(ReducedInverse&&) noexcept;
  ~ReducedInverse();

  bool dense() const { return sparse_ == nullptr; }
  /// The whole inverse; dense form only (`InternalError` otherwise).
  const Eigen::MatrixXd& matrix() const;
  int size() const { return size_; }
  /// Q_cc[oa … oa + na, ob … ob + nb].
  Eigen::MatrixXd Block(int oa, int na, int ob, int nb) const;
  /// Q_cc · rhs (n_c rows).
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& rhs) const;

 private:
  struct SelectedInverse;
  ReducedInverse() = default;
  int size_ = 0;
  Eigen::MatrixXd matrix_;
  std::unique_ptr<SelectedInverse> sparse_;
};

/// Whether `upper` (S's upper triangle, Jacobi-scaled) is positive definite once the `held`
/// coordinates (sorted) are removed, with no pivot of its sparse Cholesky factor below
/// `pivot_limit` (a pivot is what a coordinate's information keeps once the coordinates before
/// it in the factor's order are known). When not, `weakest` receives the reduced coordinate of
/// the smallest or failing pivot.
bool SparseRegularWithout(const Eigen::SparseMatrix<double>& upper, const std::vector<int>& held,
                          double pivot_limit, int* weakest);

}  // namespace rtcal::adjust::internal
