#include "adjust/reduced_inverse.h"

#include <algorithm>

#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include "rtcal/core/error.h"

#include "adjust/dense_cholesky.h"

namespace rtcal::adjust::internal {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Factor = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::AMDOrdering<int>>;

/// The coordinates of [0, n) not in `held` (sorted), and each coordinate's index among them (−1
/// for a held one).
void KeptCoordinates(int n, const std::vector<int>& held, std::vector<int>* kept,
                     std::vector<int>* position) {
  position->assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    if (std::binary_search(held.begin(), held.end(), i)) continue;
    (*position)[static_cast<std::size_t>(i)] = static_cast<int>(kept->size());
    kept->push_back(i);
  }
}

/// The upper triangle of `upper` without the held coordinates (`position` −1), m × m, each entry
/// scaled by the kept coordinates' `scale` when given.
SparseMatrix KeptUpper(const SparseMatrix& upper, const std::vector<int>& position, int m,
                       const Eigen::VectorXd* scale) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(upper.nonZeros()));
  for (int j = 0; j < upper.outerSize(); ++j) {
    const int pj = position[static_cast<std::size_t>(j)];
    if (pj < 0) continue;
    for (SparseMatrix::InnerIterator it(upper, j); it; ++it) {
      const int pi = position[static_cast<std::size_t>(it.row())];
      if (pi < 0 || it.row() > j) continue;
      entries.emplace_back(pi, pj, scale ? (*scale)(pi)*it.value() * (*scale)(pj) : it.value());
    }
  }
  SparseMatrix kept(m, m);
  kept.setFromTriplets(entries.begin(), entries.end());
  return kept;
}

/// `upper` without the held coordinates, scaled to unit diagonal (1 where the diagonal is not
/// positive), and the scale.
SparseMatrix ScaledKept(const SparseMatrix& upper, const std::vector<int>& position, int m,
                        Eigen::VectorXd* scale) {
  scale->setOnes(m);
  for (int j = 0; j < upper.outerSize(); ++j) {
    const int pj = position[static_cast<std::size_t>(j)];
    if (pj < 0) continue;
    for (SparseMatrix::InnerIterator it(upper, j); it; ++it) {
      if (it.row() == j && it.value() > 0.0) (*scale)(pj) = 1.0 / std::sqrt(it.value());
    }
  }
  return KeptUpper(upper, position, m, scale);
}

}  // namespace

struct ReducedInverse::SelectedInverse {
  std::vector<int> kept;
  std::vector<int> position;  // per reduced coordinate, its index among the kept (−1: held)
  Eigen::VectorXd scale;      // of the kept
  Factor factor;              // of the scaled kept matrix A = P⁻¹ L D Lᵀ P⁻ᵀ
  std::vector<int> permuted;  // per kept index i, its row and column P(i) in L
  // The selected inverse Z = (L D Lᵀ)⁻¹ on L's pattern: `below` in L's value order, `diagonal`.
  std::vector<double> below;
  Eigen::VectorXd diagonal;

  const SparseMatrix& L() const { return factor.matrixL().nestedExpression(); }

  /// Z(r, c) in the permuted order, r ≠ c; false when it is off L's pattern.
  bool Selected(int r, int c, double* value) const {
    if (r < c) std::swap(r, c);
    const SparseMatrix& l = L();
    const int* begin = l.innerIndexPtr() + l.outerIndexPtr()[c];
    const int* end = l.innerIndexPtr() + l.outerIndexPtr()[c + 1];
    const int* at = std::lower_bound(begin, end, r);
    if (at == end || *at != r) return false;
    *value = below[static_cast<std::size_t>(at - l.innerIndexPtr())];
    return true;
  }

  // Takahashi's recurrence for A = L D Lᵀ with unit lower L, from the last column back:
  //   Z(r_a, j) = −Σ_b L(r_b, j) Z(r_a, r_b),   Z(j, j) = 1/D_j − Σ_a L(r_a, j) Z(r_a, j),
  // r_a the rows of column j of L. Every Z(r_a, r_b) needed is on the pattern (the rows of column
  // j below r_b are rows of column r_b: the elimination tree's fill) and already computed.
  void SelectInverse() {
    const SparseMatrix& l = L();
    const int n = static_cast<int>(l.cols());
    const int* outer = l.outerIndexPtr();
    const int* rows = l.innerIndexPtr();
    const double* values = l.valuePtr();
    below.assign(static_cast<std::size_t>(l.nonZeros()), 0.0);
    diagonal.resize(n);
    const Eigen::VectorXd& d = factor.vectorD();
    std::vector<double> z;
    for (int j = n - 1; j >= 0; --j) {
      const int first = outer[j];
      const int m = outer[j + 1] - first;
      z.assign(static_cast<std::size_t>(m), 0.0);
      for (int b = 0; b < m; ++b) {
        const int rb = rows[first + b];
        const double lb = values[first + b];
        z[static_cast<std::size_t>(b)] -= lb * diagonal(rb);
        // The rows r_a > r_b of column j in column r_b, found by a moving binary search.
        const int* cursor = rows + outer[rb];
        const int* end = rows + outer[rb + 1];
        for (int a = b + 1; a < m; ++a) {
          const int ra = rows[first + a];
          cursor = std::lower_bound(cursor, end, ra);
          if (cursor == end || *cursor != ra) {
            throw InternalError(fmt::format(
                "selected inverse: L({}, {}) is off the factor's pattern below column {}", ra, rb,
                j));
          }
          const double zab = below[static_cast<std::size_t>(cursor - rows)];
          z[static_cast<std::size_t>(a)] -= lb * zab;
          z[static_cast<std::size_t>(b)] -= values[first + a] * zab;
        }
      }
      double zjj = 1.0 / d(j);
      for (int a = 0; a < m; ++a) {
        below[static_cast<std::size_t>(first + a)] = z[static_cast<std::size_t>(a)];
        zjj -= values[first + a] * z[static_cast<std::size_t>(a)];
      }
      diagonal(j) = zjj;
    }
  }

  /// Q_cc(i, j) of reduced coordinates; false when it is off the pattern.
  bool Entry(int i, int j, double* value) const {
    const int pi = position[static_cast<std::size_t>(i)];
    const int pj = position[static_cast<std::size_t>(j)];
    if (pi < 0 || pj < 0) {
      *value = 0.0;
      return true;
    }
    const int r = permuted[static_cast<std::size_t>(pi)];
    const int c = permuted[static_cast<std::size_t>(pj)];
    double z = 0.0;
    if (r == c) {
      z = diagonal(r);
    } else if (!Selected(r, c, &z)) {
      return false;
    }
    *value = scale(pi) * z * scale(pj);
    return true;
  }

  Eigen::MatrixXd Apply(const Eigen::MatrixXd& rhs) const {
    const int m = static_cast<int>(kept.size());
    if (m == 0) return Eigen::MatrixXd::Zero(rhs.rows(), rhs.cols());
    Eigen::MatrixXd b(m, rhs.cols());
    for (int i = 0; i < m; ++i) b.row(i) = scale(i) * rhs.row(kept[static_cast<std::size_t>(i)]);
    const Eigen::MatrixXd x = factor.solve(b);
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rhs.rows(), rhs.cols());
    for (int i = 0; i < m; ++i) out.row(kept[static_cast<std::size_t>(i)]) = scale(i) * x.row(i);
    return out;
  }
};

ReducedInverse::ReducedInverse(ReducedInverse&&) noexcept = default;
ReducedInverse& ReducedInverse::operator=(ReducedInverse&&) noexcept = default;
ReducedInverse::~ReducedInverse() = default;

ReducedInverse ReducedInverse::Dense(const Eigen::MatrixXd& schur, const std::vector<int>& held,
                                     int threads) {
  const int n = static_cast<int>(schur.rows());
  std::vector<int> kept, position;
  KeptCoordinates(n, held, &kept, &position);
  const int m = static_cast<int>(kept.size());
  // The matrix is scaled and factored in place, and freed before the result is formed: each
  // n_c × n_c matrix is 72 MB at 500 images.
  Eigen::MatrixXd factor = schur(kept, kept);
  Eigen::VectorXd scale(m);
  for (int i = 0; i < m; ++i) scale(i) = factor(i, i) > 0.0 ? 1.0 / std::sqrt(factor(i, i)) : 1.0;
  factor = scale.asDiagonal() * factor * scale.asDiagonal();
  if (!FactorUpper(factor, threads)) {
    throw SolveError("the reduced normal matrix is not positive definite after the datum");
  }
  Eigen::MatrixXd inverse_scaled = Eigen::MatrixXd::Identity(m, m);
  SolveWithUpperFactor(factor, inverse_scaled, threads);
  factor = Eigen::MatrixXd();
  ReducedInverse out;
  out.size_ = n;
  out.matrix_ = Eigen::MatrixXd::Zero(n, n);
  out.matrix_(kept, kept) = scale.asDiagonal() * inverse_scaled * scale.asDiagonal();
  return out;
}

ReducedInverse ReducedInverse::Sparse(const Eigen::SparseMatrix<double>& upper,
                                      const std::vector<int>& held) {
  ReducedInverse out;
  out.size_ = static_cast<int>(upper.rows());
  out.sparse_ = std::make_unique<SelectedInverse>();
  SelectedInverse& s = *out.sparse_;
  KeptCoordinates(out.size_, held, &s.kept, &s.position);
  const int m = static_cast<int>(s.kept.size());
  if (m == 0) return out;  // nothing left to invert: every entry is zero (Entry, Apply)
  const SparseMatrix scaled = ScaledKept(upper, s.position, m, &s.scale);
  s.factor.compute(scaled);
  if (s.factor.info() != Eigen::Success || !(s.factor.vectorD().minCoeff() > 0.0)) {
    throw SolveError("the reduced normal matrix is not positive definite after the datum");
  }
  s.permuted.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i)
    s.permuted[static_cast<std::size_t>(i)] = s.factor.permutationP().indices()(i);
  s.SelectInverse();
  return out;
}

const Eigen::MatrixXd& ReducedInverse::matrix() const {
  if (!dense()) throw InternalError("ReducedInverse::matrix() of the sparse form");
  return matrix_;
}

Eigen::MatrixXd ReducedInverse::Block(int oa, int na, int ob, int nb) const {
  if (dense()) return matrix_.block(oa, ob, na, nb);
  Eigen::MatrixXd block(na, nb);
  for (int c = 0; c < nb; ++c) {
    for (int r = 0; r < na; ++r) {
      if (!sparse_->Entry(oa + r, ob + c, &block(r, c))) {
        // Off the factor's pattern (two blocks no observation connects): the columns by solves.
        Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(size_, nb);
        for (int k = 0; k < nb; ++k) unit(ob + k, k) = 1.0;
        return sparse_->Apply(unit).middleRows(oa, na);
      }
    }
  }
  return block;
}

Eigen::MatrixXd ReducedInverse::Apply(const Eigen::MatrixXd& rhs) const {
  if (dense()) return matrix_ * rhs;
  return sparse_->Apply(rhs);
}

bool SparseRegularWithout(const Eigen::SparseMatrix<double>& upper, const std::vector<int>& held,
                          double pivot_limit, int* weakest) {
  std::vector<int> kept, position;
  KeptCoordinates(static_cast<int>(upper.rows()), held, &kept, &position);
  const int m = static_cast<int>(kept.size());
  *weakest = -1;
  if (m == 0) return true;
  // The held coordinates are removed without rescaling: `upper` is scaled already.
  const SparseMatrix matrix = KeptUpper(upper, position, m, nullptr);
  Factor factor(matrix);
  if (factor.info() != Eigen::Success) return false;  // an exact zero pivot stopped it
  Eigen::Index smallest = 0;
  const double least = factor.vectorD().minCoeff(&smallest);
  if (least > pivot_limit) return true;
  // The kept coordinate whose permuted position holds the smallest pivot.
  for (int i = 0; i < m; ++i) {
    if (factor.permutationP().indices()(i) == smallest)
      *weakest = kept[static_cast<std::size_t>(i)];
  }
  return false;
}

}  // namespace rtcal::adjust::internal
