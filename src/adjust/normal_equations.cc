#include "adjust/normal_equations.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"
#include "rtcal/core/parallel.h"

#include "adjust/block_kernels.h"
#include "adjust/dense_cholesky.h"

namespace rtcal::adjust::internal {
namespace {

/// Relative smallest-eigenvalue bound below which a point's 3×3 normal block counts as singular
/// (a point seen along one ray, or by rays meeting at a vanishing angle).
constexpr double kPointConditionLimit = 1e-12;

/// g(c) += Σ_r j(r, c) v(r) for a row-major Jacobian block j (rows × cols): an observation's
/// part of the gradient, the sum over its rows first and then added, as Eigen's matrix–vector
/// product adds it, whose dispatch cost several times the product for a 2 × 9 block. Rows > 0
/// fixes the rows at compile time (2: an image point).
template <int Rows>
void AddGradient(const double* j, int rows, int cols, const double* v, double* g) {
  if constexpr (Rows > 0) rows = Rows;
  for (int c = 0; c < cols; ++c) {
    double sum = 0.0;
    for (int r = 0; r < rows; ++r) sum += j[r * cols + c] * v[r];
    g[c] += sum;
  }
}

/// tangent = ambient · P for row-major Jacobian blocks (rows × ambient_size, rows × tangent_size)
/// and the plus Jacobian P given by its nonzeros, each element summed in their order; Rows > 0
/// fixes the rows at compile time.
template <int Rows, typename Entries>
void ToTangent(const Entries& plus, const double* ambient, int ambient_size, int rows,
               int tangent_size, double* tangent) {
  if constexpr (Rows > 0) rows = Rows;
  std::fill(tangent, tangent + rows * tangent_size, 0.0);
  for (const auto& entry : plus) {
    for (int r = 0; r < rows; ++r) {
      tangent[r * tangent_size + entry.column] +=
          entry.value * ambient[r * ambient_size + entry.row];
    }
  }
}

/// Decides whether a point's block V is invertible and, when it is, stores V⁻¹.
void InvertPoint(EliminatedPoint* point) {
  const int t = static_cast<int>(point->v.rows());
  Eigen::VectorXd values;
  if (t == 3) {  // the common case, in closed form
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(Eigen::Matrix3d(point->v), Eigen::EigenvaluesOnly);
    values = eigen.eigenvalues();
  } else if (t > 0) {
    // (Dynamic-size: the fixed-maximum one trips g++ 12's maybe-uninitialized warning.)
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Eigen::MatrixXd(point->v),
                                                               Eigen::EigenvaluesOnly);
    values = eigen.eigenvalues();
  }
  point->invertible = t > 0 && values.minCoeff() > kPointConditionLimit * values.maxCoeff();
  if (!point->invertible) return;
  // The inverse by Cholesky, not from the eigenvectors: Eigen's closed-form 3 × 3 eigensolver is
  // accurate enough for the condition test above but not for V⁻¹, whose errors (~1e-9 relative)
  // would survive the cancellation in S = U − W V⁻¹ Wᵀ and lift the datum's null eigenvalues of a
  // two-image network above the rank tolerance.
  point->v_inverse = point->v.llt().solve(SmallMatrix::Identity(t, t));
}

}  // namespace

ReducedNormalEquations::ReducedNormalEquations(const AdjustmentModel& model,
                                               const Equations& equations, int num_threads,
                                               ReducedForm form)
    : model_(model), form_(form), equations_(equations), num_threads_(std::max(1, num_threads)) {
  const std::vector<ParameterBlock>& blocks = model.blocks();
  const std::vector<ObservationBlock>& observations = model.observations();
  reduced_offset_.assign(blocks.size(), -1);
  eliminated_index_.assign(blocks.size(), -1);
  block_size_.assign(blocks.size(), 0);
  ambient_size_.assign(blocks.size(), 0);
  manifolds_.assign(blocks.size(), nullptr);
  eliminated_.reserve(blocks.size());
  const std::size_t count = observations.size();
  w_blocks_.reserve(count);
  plus_jacobian_.resize(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (equations.ambient_sizes[b] == 0 || blocks[b].tangent_size == 0) continue;
    block_size_[b] = blocks[b].tangent_size;
    ambient_size_[b] = equations.ambient_sizes[b];
    manifolds_[b] = equations.manifolds[b].get();
    if (blocks[b].eliminated) {
      eliminated_index_[b] = static_cast<int>(eliminated_.size());
      eliminated_.emplace_back();
      eliminated_.back().block = static_cast<int>(b);
    } else {
      reduced_offset_[b] = reduced_size_;
      reduced_blocks_.push_back(static_cast<int>(b));
      reduced_size_ += blocks[b].tangent_size;
    }
  }

  // U's blocks, in order of (a, b) so that a block column's blocks are near each other. Each
  // block's partners are kept sorted as they are found: a camera's interior block has one per
  // image, and every observation looks its pair up.
  u_partners_.resize(blocks.size());
  for (std::size_t k = 0; k < count; ++k) {
    if (!equations.Active(k)) continue;
    for (const int a : observations[k].blocks) {
      const int oa = reduced_offset_[static_cast<std::size_t>(a)];
      if (oa < 0) continue;
      std::vector<std::pair<int, int>>& partners = u_partners_[static_cast<std::size_t>(a)];
      for (const int b : observations[k].blocks) {
        if (reduced_offset_[static_cast<std::size_t>(b)] < oa) continue;
        const auto at = std::lower_bound(partners.begin(), partners.end(), std::make_pair(b, -1));
        if (at == partners.end() || at->first != b) partners.insert(at, {b, -1});
      }
    }
  }
  std::size_t u_size = 0;
  for (const int a : reduced_blocks_) {
    for (std::pair<int, int>& partner : u_partners_[static_cast<std::size_t>(a)]) {
      const auto b = static_cast<std::size_t>(partner.first);
      partner.second = static_cast<int>(u_blocks_.size());
      u_blocks_.push_back({reduced_offset_[static_cast<std::size_t>(a)], reduced_offset_[b],
                           block_size_[static_cast<std::size_t>(a)], block_size_[b], u_size});
      u_size += static_cast<std::size_t>(u_blocks_.back().rows * u_blocks_.back().cols);
    }
  }
  unreduced_size_ = u_size;

  // The observations grouped by the eliminated point they touch (−1: none), so that each point's
  // V and W are accumulated in scratch space and eliminated at once.
  const auto eliminated_of = [&](const ObservationBlock& o) {
    for (const int b : o.blocks) {
      const int point = eliminated_index_[static_cast<std::size_t>(b)];
      if (point >= 0) return point;
    }
    return -1;
  };
  group_start_.assign(eliminated_.size() + 2, 0);
  for (std::size_t k = 0; k < count; ++k) {
    if (equations.Active(k))
      ++group_start_[static_cast<std::size_t>(eliminated_of(observations[k]) + 2)];
  }
  for (std::size_t g = 1; g < group_start_.size(); ++g) group_start_[g] += group_start_[g - 1];
  order_.resize(static_cast<std::size_t>(group_start_.back()));
  std::vector<int> next(group_start_.begin(), group_start_.end() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    if (!equations.Active(k)) continue;
    order_[static_cast<std::size_t>(
        next[static_cast<std::size_t>(eliminated_of(observations[k]) + 1)]++)] =
        static_cast<int>(k);
  }
  // Each point's W blocks: the reduced blocks its observations touch, in order of appearance.
  std::size_t w_size = 0;
  std::vector<std::size_t> listed_for(blocks.size(), eliminated_.size());  // last point listing b
  point_rows_.assign(eliminated_.size(), 0);
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    EliminatedPoint& point = eliminated_[i];
    const int t = block_size_[static_cast<std::size_t>(point.block)];
    point.w_begin = static_cast<int>(w_blocks_.size());
    for (int n = group_start_[i + 1]; n < group_start_[i + 2]; ++n) {
      for (const int b :
           observations[static_cast<std::size_t>(order_[static_cast<std::size_t>(n)])].blocks) {
        const auto block = static_cast<std::size_t>(b);
        if (reduced_offset_[block] < 0 || listed_for[block] == i) continue;
        listed_for[block] = i;
        w_blocks_.push_back({b, block_size_[block], t, w_size});
        w_size += static_cast<std::size_t>(block_size_[block] * t);
        point_rows_[i] += block_size_[block];
      }
    }
    point.w_end = static_cast<int>(w_blocks_.size());
  }
  // The elimination's work per block column of S, for splitting the columns over the threads:
  // about n_a n_b t per block pair (a, b) of a point, o_a ≤ o_b, or (o_b + n_b) n_b t for a point
  // of the batched product, which fills the whole column above the diagonal.
  std::vector<double> column_work(blocks.size(), 0.0);
  std::vector<int> offsets;
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    const double t = block_size_[static_cast<std::size_t>(point.block)];
    offsets.clear();
    for (int e = point.w_begin; e < point.w_end; ++e) {
      offsets.push_back(
          reduced_offset_[static_cast<std::size_t>(w_blocks_[static_cast<std::size_t>(e)].block)]);
    }
    std::sort(offsets.begin(), offsets.end());
    for (int e = point.w_begin; e < point.w_end; ++e) {
      const WEntry& b = w_blocks_[static_cast<std::size_t>(e)];
      const int ob = reduced_offset_[static_cast<std::size_t>(b.block)];
      const double above =
          SeesMostOfReducedSystem(i)
              ? ob
              : static_cast<double>(std::lower_bound(offsets.begin(), offsets.end(), ob) -
                                    offsets.begin()) *
                    b.rows;
      column_work[static_cast<std::size_t>(b.block)] += (above + b.rows) * b.rows * t;
    }
  }
  column_work_.assign(reduced_blocks_.size() + 1, 0.0);
  for (std::size_t k = 0; k < reduced_blocks_.size(); ++k) {
    column_work_[k + 1] =
        column_work_[k] + column_work[static_cast<std::size_t>(reduced_blocks_[k])] + 1.0;
  }
  // Not value-initialised: the assembly zeroes each point's blocks where it first writes them,
  // so the pages are touched once, by the thread that fills them.
  w_size_ = w_size;
  w_values_.reset(new double[w_size]);
  Evaluate(true);
}

Eigen::MatrixXd& ReducedNormalEquations::SquareScratch(Eigen::MatrixXd* matrix) const {
  if (matrix->rows() != reduced_size_ || matrix->cols() != reduced_size_) {
    matrix->resize(reduced_size_, reduced_size_);
    AdviseHugePages(matrix->data(), static_cast<std::size_t>(matrix->size()) * sizeof(double));
  }
  return *matrix;
}

void ReducedNormalEquations::FormReduced(const TangentStep* damping,
                                         const std::vector<SmallMatrix>* inverses,
                                         Eigen::MatrixXd* schur, Eigen::VectorXd* rhs) const {
  const auto column = [this](std::size_t k) {
    return k < reduced_blocks_.size()
               ? reduced_offset_[static_cast<std::size_t>(reduced_blocks_[k])]
               : reduced_size_;
  };
  ParallelForWeighted(num_threads_, column_work_, [&](int, std::size_t begin, std::size_t end) {
    const int first = column(begin);
    const int last = column(end);
    if (last == first) return;
    schur->middleCols(first, last - first).setZero();
    for (const UBlock& block : u_blocks_) {
      if (block.column < first || block.column >= last) continue;
      schur->block(block.row, block.column, block.rows, block.cols) =
          Eigen::Map<const Eigen::MatrixXd>(unreduced_.data() + block.offset, block.rows,
                                            block.cols);
    }
    if (damping != nullptr) {
      schur->diagonal().segment(first, last - first) +=
          damping->reduced.segment(first, last - first);
    }
    EliminateColumns(first, last, damping, inverses, schur, rhs);
  });
}

int ReducedNormalEquations::UnreducedBlock(int a, int b) const {
  const std::vector<std::pair<int, int>>& partners = u_partners_[static_cast<std::size_t>(a)];
  return std::lower_bound(partners.begin(), partners.end(), std::make_pair(b, -1))->second;
}

const Eigen::MatrixXd& ReducedNormalEquations::schur() const {
  if (sparse()) throw InternalError("ReducedNormalEquations::schur() of the sparse form");
  if (!schur_current_) {
    throw InternalError(
        "ReducedNormalEquations::schur() after a step: Evaluate(true) forms it again");
  }
  return schur_;
}

const Eigen::SparseMatrix<double>& ReducedNormalEquations::sparse_schur() const {
  if (!sparse()) throw InternalError("ReducedNormalEquations::sparse_schur() of the dense form");
  return sparse_schur_;
}

void ReducedNormalEquations::FormSparseReduced() {
  const std::size_t count = reduced_blocks_.size();
  std::vector<int> index_of(model_.blocks().size(), -1);  // block → index in reduced_blocks_
  for (std::size_t k = 0; k < count; ++k) {
    index_of[static_cast<std::size_t>(reduced_blocks_[k])] = static_cast<int>(k);
  }
  const auto size_of = [&](int k) {
    return block_size_[static_cast<std::size_t>(reduced_blocks_[static_cast<std::size_t>(k)])];
  };
  // U's blocks are listed by offsets: their block indices.
  std::vector<int> index_at(static_cast<std::size_t>(reduced_size_), -1);
  for (std::size_t k = 0; k < count; ++k) {
    index_at[static_cast<std::size_t>(
        reduced_offset_[static_cast<std::size_t>(reduced_blocks_[k])])] = static_cast<int>(k);
  }
  const auto index_at_offset = [&](int offset) {
    return index_at[static_cast<std::size_t>(offset)];
  };
  if (sparse_partners_.empty()) {
    std::vector<std::vector<int>> partners(count);
    for (const UBlock& block : u_blocks_) {
      partners[static_cast<std::size_t>(index_at_offset(block.column))].push_back(
          index_at_offset(block.row));
    }
    // Each point adds its pairs; a list is made unique whenever it has doubled since, so that
    // points seen by many images (every pair again) keep it within twice its final size.
    const auto make_unique = [](std::vector<int>* list) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    };
    std::vector<std::size_t> unique_size(count, 0);
    for (const EliminatedPoint& point : eliminated_) {
      for (int eb = point.w_begin; eb < point.w_end; ++eb) {
        const auto kb = static_cast<std::size_t>(index_of[static_cast<std::size_t>(WBlock(eb))]);
        std::vector<int>& list = partners[kb];
        for (int ea = point.w_begin; ea < point.w_end; ++ea) {
          const int ka = index_of[static_cast<std::size_t>(WBlock(ea))];
          if (ka <= static_cast<int>(kb)) list.push_back(ka);
        }
        if (list.size() > 2 * unique_size[kb] + 64) {
          make_unique(&list);
          unique_size[kb] = list.size();
        }
      }
    }
    sparse_partners_.resize(count);
    std::size_t size = 0;
    for (std::size_t kb = 0; kb < count; ++kb) {
      std::vector<int>& list = partners[kb];
      make_unique(&list);
      for (const int ka : list) {
        sparse_partners_[kb].push_back({ka, size});
        size += static_cast<std::size_t>(size_of(ka) * size_of(static_cast<int>(kb)));
      }
    }
    sparse_values_.resize(size);
  }
  const auto block_at = [&](int ka, int kb) {
    const auto& list = sparse_partners_[static_cast<std::size_t>(kb)];
    return sparse_values_.data() +
           std::lower_bound(list.begin(), list.end(), std::make_pair(ka, std::size_t{0}))->second;
  };
  ParallelForWeighted(num_threads_, column_work_, [&](int, std::size_t begin, std::size_t end) {
    const auto first = static_cast<int>(begin);
    const auto last = static_cast<int>(end);
    for (int kb = first; kb < last; ++kb) {
      for (const auto& [ka, offset] : sparse_partners_[static_cast<std::size_t>(kb)]) {
        std::fill_n(sparse_values_.data() + offset, size_of(ka) * size_of(kb), 0.0);
      }
    }
    for (const UBlock& block : u_blocks_) {
      const int kb = index_at_offset(block.column);
      if (kb < first || kb >= last) continue;
      Eigen::Map<Eigen::MatrixXd>(block_at(index_at_offset(block.row), kb), block.rows,
                                  block.cols) =
          Eigen::Map<const Eigen::MatrixXd>(unreduced_.data() + block.offset, block.rows,
                                            block.cols);
    }
    Eigen::MatrixXd y;
    for (const EliminatedPoint& point : eliminated_) {
      if (!point.invertible) continue;
      for (int ea = point.w_begin; ea < point.w_end; ++ea) {
        const int ka = index_of[static_cast<std::size_t>(WBlock(ea))];
        bool computed = false;
        for (int eb = point.w_begin; eb < point.w_end; ++eb) {
          const int kb = index_of[static_cast<std::size_t>(WBlock(eb))];
          if (kb < ka || kb < first || kb >= last) continue;
          if (!computed) {
            y.noalias() = W(ea) * point.v_inverse;
            computed = true;
          }
          Eigen::Map<Eigen::MatrixXd>(block_at(ka, kb), size_of(ka), size_of(kb)).noalias() -=
              y * W(eb).transpose();
        }
      }
    }
  });
  // The upper triangle, column by column in order, rows ascending (partners sorted by offset).
  sparse_schur_.resize(reduced_size_, reduced_size_);
  sparse_schur_.reserve(static_cast<Eigen::Index>(sparse_values_.size()));
  for (std::size_t kb = 0; kb < count; ++kb) {
    const int nb = size_of(static_cast<int>(kb));
    const int ob = reduced_offset_[static_cast<std::size_t>(reduced_blocks_[kb])];
    for (int c = 0; c < nb; ++c) {
      sparse_schur_.startVec(ob + c);
      for (const auto& [ka, offset] : sparse_partners_[kb]) {
        const int na = size_of(ka);
        const int oa = reduced_offset_[static_cast<std::size_t>(
            reduced_blocks_[static_cast<std::size_t>(ka)])];
        const int rows = ka == static_cast<int>(kb) ? c + 1 : na;
        for (int r = 0; r < rows; ++r) {
          sparse_schur_.insertBack(oa + r, ob + c) =
              sparse_values_[offset + static_cast<std::size_t>(c * na + r)];
        }
      }
    }
  }
  sparse_schur_.finalize();
}

void ReducedNormalEquations::ReleaseScratch() {
  partials_.clear();
  std::vector<double>().swap(unreduced_);
}

void ReducedNormalEquations::Evaluate(bool reduce) {
  const std::vector<ParameterBlock>& blocks = model_.blocks();
  std::vector<double> dense;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (block_size_[b] == 0) continue;
    const ceres::Manifold* manifold = manifolds_[b];
    if (manifold == nullptr) continue;  // Euclidean: the identity
    dense.resize(static_cast<std::size_t>(ambient_size_[b] * block_size_[b]));
    manifold->PlusJacobian(blocks[b].data, dense.data());
    plus_jacobian_[b].clear();
    for (int r = 0; r < ambient_size_[b]; ++r) {
      for (int c = 0; c < block_size_[b]; ++c) {
        const double value = dense[static_cast<std::size_t>(r * block_size_[b] + c)];
        if (value != 0.0) plus_jacobian_[b].push_back({r, c, value});
      }
    }
  }
  // The threads take contiguous runs of groups with about equal numbers of observations.
  const std::size_t groups = group_start_.size() - 1;
  const int threads = std::max(1, std::min(num_threads_, static_cast<int>(groups)));
  // The partials are kept between evaluations, and swapped rather than moved, so that a later
  // evaluation allocates (and page-faults) nothing.
  partials_.resize(static_cast<std::size_t>(threads));
  // The first thread sums into U's own storage.
  partials_[0].unreduced.swap(unreduced_);
  ParallelForWeighted(threads, group_start_, [&](int t, std::size_t begin, std::size_t end) {
    AssembleGroups(begin, end, &partials_[static_cast<std::size_t>(t)]);
  });
  unreduced_.swap(partials_[0].unreduced);
  reduced_gradient_.swap(partials_[0].gradient);
  cost_ = partials_[0].cost;
  for (std::size_t t = 1; t < partials_.size(); ++t) {
    const std::vector<double>& part = partials_[t].unreduced;
    for (std::size_t i = 0; i < unreduced_.size(); ++i) unreduced_[i] += part[i];
    reduced_gradient_ += partials_[t].gradient;
    cost_ += partials_[t].cost;
  }
  // diag(U), from U's diagonal blocks (every reduced block has one: it is in an observation).
  unreduced_diagonal_.resize(reduced_size_);
  for (const UBlock& block : u_blocks_) {
    if (block.row != block.column) continue;
    for (int i = 0; i < block.rows; ++i) {
      unreduced_diagonal_(block.row + i) =
          unreduced_[block.offset + static_cast<std::size_t>(i * block.rows + i)];
    }
  }
  if (!reduce) return;

  // S = U − Σ W V⁻¹ Wᵀ, undamped, for the rank analysis and the covariance.
  ParallelFor(num_threads_, eliminated_.size(), [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) InvertPoint(&eliminated_[i]);
  });
  if (sparse()) {
    FormSparseReduced();
    return;
  }
  FormReduced(nullptr, nullptr, &SquareScratch(&schur_), nullptr);
  schur_current_ = true;
  // The lower triangle from the upper, in place (a transposed copy would cost a page-faulting
  // allocation of n² doubles).
  for (int j = 0; j < reduced_size_; ++j) {
    for (int i = j + 1; i < reduced_size_; ++i) schur_(i, j) = schur_(j, i);
  }
}

bool ReducedNormalEquations::CanEvaluateTrial() const {
  constexpr std::size_t kMaxTrialBytes = std::size_t{64} << 20;
  return w_size_ * sizeof(double) <= kMaxTrialBytes;
}

bool ReducedNormalEquations::EvaluateTrial(double* cost) {
  if (!spare_.w_values) {  // the first trial: the structure of the current evaluation
    spare_.w_values.reset(new double[w_size_]);
    spare_.eliminated = eliminated_;
    spare_.plus_jacobian.resize(plus_jacobian_.size());
  }
  SwapWithSpare();
  try {
    Evaluate(false);
  } catch (const SolveError&) {
    SwapWithSpare();
    return false;
  } catch (...) {
    SwapWithSpare();
    throw;
  }
  *cost = cost_;
  return true;
}

void ReducedNormalEquations::SwapWithSpare() {
  w_values_.swap(spare_.w_values);
  eliminated_.swap(spare_.eliminated);
  unreduced_.swap(spare_.unreduced);
  unreduced_diagonal_.swap(spare_.unreduced_diagonal);
  reduced_gradient_.swap(spare_.reduced_gradient);
  std::swap(cost_, spare_.cost);
  plus_jacobian_.swap(spare_.plus_jacobian);
}

void ReducedNormalEquations::EvaluateObservation(int k, ObservationJacobian* jacobian) const {
  const std::vector<ParameterBlock>& blocks = model_.blocks();
  const ObservationBlock& o = model_.observations()[static_cast<std::size_t>(k)];
  ObservationJacobian& e = *jacobian;
  const std::size_t n = o.blocks.size();
  e.blocks.resize(n);
  e.ambient.resize(n);
  e.ambient_pointers.assign(n, nullptr);
  e.parameters.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t b = static_cast<std::size_t>(o.blocks[j]);
    e.parameters[j] = blocks[b].data;
    e.blocks[j].resize(o.size, block_size_[b]);
    if (block_size_[b] == 0) continue;  // constant: Ceres is given a null Jacobian
    // Euclidean blocks are evaluated straight into the tangent Jacobian.
    ObservationJacobian::RowMatrix& target = plus_jacobian_[b].empty() ? e.blocks[j] : e.ambient[j];
    target.resize(o.size, ambient_size_[b]);
    e.ambient_pointers[j] = target.data();
  }
  e.residual.resize(o.size);
  const ceres::CostFunction* cost = equations_.costs[static_cast<std::size_t>(k)].get();
  if (!cost->Evaluate(e.parameters.data(), e.residual.data(), e.ambient_pointers.data()) ||
      !e.residual.allFinite()) {
    throw SolveError("the Jacobian of " + model_.Describe(o) +
                     " could not be evaluated (point behind the camera?)");
  }
  // J_tangent = J_ambient · (plus Jacobian), over the plus Jacobian's few nonzeros (on the raw
  // row-major storage: Eigen's strided column views cost more than the arithmetic).
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t b = static_cast<std::size_t>(o.blocks[j]);
    if (block_size_[b] == 0 || plus_jacobian_[b].empty()) continue;
    if (o.size == 2) {
      ToTangent<2>(plus_jacobian_[b], e.ambient[j].data(), ambient_size_[b], o.size, block_size_[b],
                   e.blocks[j].data());
    } else {
      ToTangent<0>(plus_jacobian_[b], e.ambient[j].data(), ambient_size_[b], o.size, block_size_[b],
                   e.blocks[j].data());
    }
  }
}

void ReducedNormalEquations::VisitJacobians(
    const std::function<void(std::size_t, const ObservationJacobian&)>& visit) const {
  ParallelFor(num_threads_, equations_.costs.size(), [&](int, std::size_t begin, std::size_t end) {
    ObservationJacobian jacobian;
    for (std::size_t k = begin; k < end; ++k) {
      if (!equations_.Active(k)) continue;
      EvaluateObservation(static_cast<int>(k), &jacobian);
      visit(k, jacobian);
    }
  });
}

void ReducedNormalEquations::AssembleGroups(std::size_t begin, std::size_t end, Partial* partial) {
  const std::vector<ObservationBlock>& observations = model_.observations();
  Partial& s = *partial;
  ObservationJacobian& evaluated = s.observation;
  const BlockKernels& kernels = Kernels();
  s.unreduced.assign(unreduced_size_, 0.0);
  s.gradient.setZero(reduced_size_);
  s.cost = 0.0;
  double* const u = s.unreduced.data();

  for (std::size_t g = begin; g < end; ++g) {
    const int point_index = static_cast<int>(g) - 1;
    EliminatedPoint* point =
        point_index >= 0 ? &eliminated_[static_cast<std::size_t>(point_index)] : nullptr;
    const int t = point != nullptr ? block_size_[static_cast<std::size_t>(point->block)] : 0;
    SmallMatrix v = SmallMatrix::Zero(t, t);
    SmallVector point_gradient = SmallVector::Zero(t);
    if (point != nullptr && point->w_end > point->w_begin) {
      const WEntry& last = w_blocks_[static_cast<std::size_t>(point->w_end - 1)];
      const std::size_t first = w_blocks_[static_cast<std::size_t>(point->w_begin)].offset;
      std::fill(w_values_.get() + first, w_values_.get() + last.offset + last.rows * t, 0.0);
    }
    for (int n = group_start_[g]; n < group_start_[g + 1]; ++n) {
      const int k = order_[static_cast<std::size_t>(n)];
      const ObservationBlock& o = observations[static_cast<std::size_t>(k)];
      EvaluateObservation(k, &evaluated);
      s.cost += 0.5 * evaluated.residual.squaredNorm();
      for (std::size_t ja = 0; ja < o.blocks.size(); ++ja) {
        if (evaluated.blocks[ja].cols() == 0) continue;
        const int a = o.blocks[ja];
        const bool a_eliminated = eliminated_index_[static_cast<std::size_t>(a)] >= 0;
        const ObservationJacobian::RowMatrix& ja_matrix = evaluated.blocks[ja];
        const int ca = static_cast<int>(ja_matrix.cols());
        const int oa = reduced_offset_[static_cast<std::size_t>(a)];
        double* const gradient = a_eliminated ? point_gradient.data() : s.gradient.data() + oa;
        if (o.size == 2) {
          AddGradient<2>(ja_matrix.data(), o.size, ca, evaluated.residual.data(), gradient);
        } else {
          AddGradient<0>(ja_matrix.data(), o.size, ca, evaluated.residual.data(), gradient);
        }
        // The W block of this point for reduced block a.
        double* wa = nullptr;
        if (!a_eliminated && point != nullptr) {
          for (int e = point->w_begin; e < point->w_end; ++e) {
            const WEntry& entry = w_blocks_[static_cast<std::size_t>(e)];
            if (entry.block == a) {
              wa = w_values_.get() + entry.offset;
              break;
            }
          }
        }
        for (std::size_t jb = 0; jb < o.blocks.size(); ++jb) {
          const ObservationJacobian::RowMatrix& jb_matrix = evaluated.blocks[jb];
          const int cb = static_cast<int>(jb_matrix.cols());
          if (cb == 0) continue;
          const int b = o.blocks[jb];
          const bool b_eliminated = eliminated_index_[static_cast<std::size_t>(b)] >= 0;
          if (a_eliminated && b_eliminated) {
            kernels.add_transposed_product(ja_matrix.data(), ca, jb_matrix.data(), cb, o.size,
                                           v.data(), t);
          } else if (!a_eliminated && !b_eliminated) {
            // U's upper blocks only: the pair (b, a) adds the same numbers to the block (a, b).
            if (reduced_offset_[static_cast<std::size_t>(b)] < oa) continue;
            const UBlock& block = u_blocks_[static_cast<std::size_t>(UnreducedBlock(a, b))];
            kernels.add_transposed_product(ja_matrix.data(), ca, jb_matrix.data(), cb, o.size,
                                           u + block.offset, block.rows);
          } else if (!a_eliminated) {
            kernels.add_transposed_product(ja_matrix.data(), ca, jb_matrix.data(), cb, o.size, wa,
                                           ca);
          }
        }
      }
    }
    if (point == nullptr) continue;
    point->v = v;
    point->gradient = point_gradient;
  }
}

void ReducedNormalEquations::EliminateColumns(int first, int last, const TangentStep* damping,
                                              const std::vector<SmallMatrix>* inverses,
                                              Eigen::MatrixXd* schur, Eigen::VectorXd* rhs) const {
  const BlockKernels& kernels = Kernels();
  double y[16 * 3];  // W_a V⁻¹, n_a × t column-major (n_a ≤ 16: pose and interior parameters)
  // Points seen by most of the reduced blocks (a convergent network) go into one matrix
  // Y = [W_i L_i⁻ᵀ …] (V_i = L_i L_iᵀ) whose rank update S −= Y Yᵀ is a single BLAS-3 product
  // per batch: the block pairs of such a point are all of S anyway, and small products per pair
  // ran at a tenth of the speed. Yᵀ is kept (a batch row per column of Y), the panel of the
  // kernels' panel product, which is the product; of its columns, those left of `last`.
  Eigen::MatrixXd batch;  // Yᵀ, 3 · kDenseBatch × last
  std::vector<double> packed;
  int batch_rows = 0;
  const auto flush = [&] {
    if (batch_rows == 0) return;
    const int ld = static_cast<int>(batch.rows());
    packed.resize(kernels.PackedPanelSize(batch_rows, last));
    kernels.pack_panel(batch.data(), ld, batch_rows, last, 0, kernels.PanelGroups(last),
                       packed.data());
    kernels.subtract_panel_product(
        packed.data(), batch.data(), ld, batch_rows, first, last - first,
        schur->data() + static_cast<std::ptrdiff_t>(first) * reduced_size_, reduced_size_);
    batch.topRows(batch_rows).setZero();
    batch_rows = 0;
  };
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    const int t = static_cast<int>(point.v.rows());
    if (damping == nullptr && !point.invertible) continue;
    const SmallMatrix& inverse = damping != nullptr ? (*inverses)[i] : point.v_inverse;
    if (SeesMostOfReducedSystem(i)) {
      SmallMatrix damped = point.v;
      if (damping != nullptr) damped.diagonal() += damping->eliminated[i];
      const Eigen::LLT<SmallMatrix> factor(damped);
      if (factor.info() == Eigen::Success) {
        if (batch.size() == 0) batch = Eigen::MatrixXd::Zero(3 * kDenseBatch, last);
        const SmallVector inverse_gradient = inverse * point.gradient;
        for (int e = point.w_begin; e < point.w_end; ++e) {
          const WEntry& a = w_blocks_[static_cast<std::size_t>(e)];
          const int oa = reduced_offset_[static_cast<std::size_t>(a.block)];
          if (oa >= last) continue;
          const Eigen::Map<const Eigen::MatrixXd> wa(w_values_.get() + a.offset, a.rows, a.cols);
          batch.block(batch_rows, oa, t, a.rows) = factor.matrixL().solve(wa.transpose());
          if (rhs != nullptr && oa >= first) {
            rhs->segment(oa, a.rows).noalias() += wa * inverse_gradient;
          }
        }
        batch_rows += t;
        if (batch_rows + 3 > batch.rows()) flush();
        continue;
      }
    }
    // S −= W V⁻¹ Wᵀ over the pairs of reduced blocks the point connects, upper triangle, in
    // the columns [first, last).
    for (int ea = point.w_begin; ea < point.w_end; ++ea) {
      const WEntry& a = w_blocks_[static_cast<std::size_t>(ea)];
      const int na = a.rows;
      const int oa = reduced_offset_[static_cast<std::size_t>(a.block)];
      if (oa >= last) continue;
      kernels.product(w_values_.get() + a.offset, na, inverse.data(), t, y);
      if (rhs != nullptr && oa >= first) {
        for (int k = 0; k < t; ++k) {
          for (int r = 0; r < na; ++r) (*rhs)(oa + r) += y[k * na + r] * point.gradient(k);
        }
      }
      for (int eb = point.w_begin; eb < point.w_end; ++eb) {
        const WEntry& b = w_blocks_[static_cast<std::size_t>(eb)];
        const int ob = reduced_offset_[static_cast<std::size_t>(b.block)];
        if (ob < oa || ob < first || ob >= last) continue;
        kernels.subtract_product(
            y, na, w_values_.get() + b.offset, b.rows, t,
            schur->data() + oa + static_cast<std::ptrdiff_t>(ob) * reduced_size_, reduced_size_);
      }
    }
  }
  flush();
}

bool ReducedNormalEquations::SolveDamped(const TangentStep& damping, TangentStep* step) const {
  if (sparse()) throw InternalError("ReducedNormalEquations::SolveDamped() of the sparse form");
  // The n_c × n_c matrices of a step are kept from one step to the next: allocated afresh, each
  // would fault its pages in again (72 MB, 0.16 s on a VM, for 500 images). The damped system
  // takes the undamped S's storage, which the steps do not use.
  schur_current_ = false;
  Eigen::MatrixXd& s = SquareScratch(&schur_);
  Eigen::VectorXd rhs = -reduced_gradient_;
  std::vector<SmallMatrix> inverses(eliminated_.size());
  ParallelFor(num_threads_, eliminated_.size(), [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      // Damped, V is safely positive definite: the closed-form 3 × 3 inverse is accurate enough
      // for a step (the undamped inverse of the rank analysis is by Cholesky, InvertPoint).
      SmallMatrix damped = eliminated_[i].v;
      damped.diagonal() += damping.eliminated[i];
      inverses[i] = damped.rows() == 3 ? SmallMatrix(Eigen::Matrix3d(damped).inverse())
                                       : SmallMatrix(damped.llt().solve(
                                             SmallMatrix::Identity(damped.rows(), damped.rows())));
    }
  });
  FormReduced(&damping, &inverses, &s, &rhs);
  // In place: the factor overwrites the damped system, which the next step forms again.
  if (!FactorUpper(s, num_threads_)) return false;
  SolveWithUpperFactor(s, rhs, 1);
  step->reduced = std::move(rhs);
  if (!step->reduced.allFinite()) return false;
  // δ_p = (V + D_p)⁻¹ (−g_p − Wᵀ δ_c).
  step->eliminated.resize(eliminated_.size());
  ParallelFor(num_threads_, eliminated_.size(), [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const EliminatedPoint& point = eliminated_[i];
      SmallVector r = -point.gradient;
      for (int e = point.w_begin; e < point.w_end; ++e) {
        const Eigen::Map<const Eigen::MatrixXd> wa = W(e);
        r.noalias() -=
            wa.transpose() *
            step->reduced.segment(reduced_offset_[static_cast<std::size_t>(WBlock(e))], wa.rows());
      }
      step->eliminated[i] = inverses[i] * r;
    }
  });
  return true;
}

bool ReducedNormalEquations::EvaluateCost(double* cost) const {
  std::vector<double> costs(static_cast<std::size_t>(num_threads_), 0.0);
  std::vector<char> ok(costs.size(), 1);
  const std::size_t count = equations_.costs.size();
  ParallelFor(num_threads_, count, [&](int t, std::size_t begin, std::size_t end) {
    std::vector<const double*> parameters;
    Eigen::VectorXd residual;
    // Summed in locals and stored once: the threads' neighbouring elements of `costs` share a
    // cache line, and a store per residual into it kept the line moving between the cores.
    double sum = 0.0;
    bool finite = true;
    for (std::size_t k = begin; k < end && finite; ++k) {
      if (!equations_.Active(k)) continue;
      residual.resize(equations_.costs[k]->num_residuals());
      finite = equations_.Residuals(model_, k, &parameters, residual.data());
      sum += 0.5 * residual.squaredNorm();
    }
    costs[static_cast<std::size_t>(t)] = sum;
    ok[static_cast<std::size_t>(t)] = finite ? 1 : 0;
  });
  *cost = 0.0;
  for (std::size_t t = 0; t < costs.size(); ++t) {
    if (!ok[t]) return false;
    *cost += costs[t];
  }
  return true;
}

void ReducedNormalEquations::Solve(const ReducedInverse& reduced_inverse,
                                   const Eigen::MatrixXd& b_reduced,
                                   const std::vector<Eigen::MatrixXd>& b_eliminated,
                                   Eigen::MatrixXd* x_reduced,
                                   std::vector<Eigen::MatrixXd>* x_eliminated) const {
  // x_c = Q_cc (b_c − Σ W_i V_i⁻¹ b_i),  x_i = V_i⁻¹ (b_i − W_iᵀ x_c).
  Eigen::MatrixXd rhs = b_reduced;
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    const Eigen::MatrixXd vb = point.v_inverse * b_eliminated[i];
    for (int e = point.w_begin; e < point.w_end; ++e) {
      const Eigen::Map<const Eigen::MatrixXd> wa = W(e);
      rhs.middleRows(reduced_offset_[static_cast<std::size_t>(WBlock(e))], wa.rows()).noalias() -=
          wa * vb;
    }
  }
  *x_reduced = reduced_inverse.Apply(rhs);
  x_eliminated->resize(eliminated_.size());
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    Eigen::MatrixXd r = b_eliminated[i];
    for (int e = point.w_begin; e < point.w_end; ++e) {
      const Eigen::Map<const Eigen::MatrixXd> wa = W(e);
      r.noalias() -=
          wa.transpose() *
          x_reduced->middleRows(reduced_offset_[static_cast<std::size_t>(WBlock(e))], wa.rows());
    }
    (*x_eliminated)[i] = point.v_inverse * r;
  }
}

BlockCovariance::BlockCovariance(const ReducedNormalEquations& normal,
                                 ReducedInverse reduced_inverse)
    : normal_(normal), reduced_inverse_(std::move(reduced_inverse)) {
  const std::vector<EliminatedPoint>& points = normal_.eliminated();
  point_covariance_.resize(points.size());
  cross_.resize(points.size());
  cross_index_.resize(points.size());
  // With Y_b = W_b V⁻¹ over the reduced blocks b connected to the point, T = Q_cc[·, b] Y_b
  // summed over b; then Q_cp = −T (rows of the connected blocks) and Q_pp = V⁻¹ + Yᵀ T.
  ParallelFor(normal_.num_threads(), points.size(), [&](int, std::size_t begin, std::size_t end) {
    std::vector<std::size_t> dense;  // points of the range for the batched product
    for (std::size_t i = begin; i < end; ++i) {
      const EliminatedPoint& point = points[i];
      int rows = 0;
      for (int e = point.w_begin; e < point.w_end; ++e) {
        cross_index_[i].push_back({normal_.WBlock(e), rows});
        rows += normal_.BlockSize(normal_.WBlock(e));
      }
      std::sort(cross_index_[i].begin(), cross_index_[i].end());
      cross_[i].resize(rows, point.v.rows());
      // A point seen by most of the images is one column block of a GEMM with all of Q_cc,
      // batched over points; one seen by few is cheaper block by block (and every point is, from
      // the selected inverse).
      if (reduced_inverse_.dense() && normal_.SeesMostOfReducedSystem(i)) {
        dense.push_back(i);
      } else {
        SparseCross(i);
      }
    }
    // The batch's product and its operand, reused batch to batch (each is n_c × 192).
    Eigen::MatrixXd y, product;
    constexpr auto kBatch = static_cast<std::size_t>(kDenseBatch);
    for (std::size_t first = 0; first < dense.size(); first += kBatch) {
      DenseCross(dense.data() + first, std::min(kBatch, dense.size() - first), &y, &product);
    }
  });
}

void BlockCovariance::SparseCross(std::size_t i) {
  const EliminatedPoint& point = normal_.eliminated()[i];
  const int t = static_cast<int>(point.v.rows());
  Eigen::MatrixXd q_pp = point.v_inverse;
  int largest = 0;
  for (int e = point.w_begin; e < point.w_end; ++e) {
    largest = std::max(largest, normal_.BlockSize(normal_.WBlock(e)));
  }
  Eigen::MatrixXd y(largest, t), sum(largest, t);
  int row = 0;
  for (int ea = point.w_begin; ea < point.w_end; ++ea) {
    const int a = normal_.WBlock(ea);
    const int oa = normal_.ReducedOffset(a);
    const int na = normal_.BlockSize(a);
    sum.topRows(na).setZero();
    for (int eb = point.w_begin; eb < point.w_end; ++eb) {
      const int nb = normal_.BlockSize(normal_.WBlock(eb));
      y.topRows(nb).noalias() = normal_.W(eb) * point.v_inverse;
      AddReducedProduct(oa, na, normal_.ReducedOffset(normal_.WBlock(eb)), nb, y.topRows(nb),
                        sum.topRows(na));
    }
    y.topRows(na).noalias() = normal_.W(ea) * point.v_inverse;
    q_pp.noalias() += y.topRows(na).transpose() * sum.topRows(na);
    cross_[i].middleRows(row, na) = -sum.topRows(na);
    row += na;
  }
  point_covariance_[i] = std::move(q_pp);
}

void BlockCovariance::DenseCross(const std::size_t* batch, std::size_t count,
                                 Eigen::MatrixXd* y_buffer, Eigen::MatrixXd* product_buffer) {
  const int n = normal_.reduced_size();
  std::vector<int> column(count + 1, 0);
  for (std::size_t j = 0; j < count; ++j) {
    column[j + 1] = column[j] + static_cast<int>(normal_.eliminated()[batch[j]].v.rows());
  }
  Eigen::MatrixXd& y = *y_buffer;
  y.setZero(n, column[count]);
  for (std::size_t j = 0; j < count; ++j) {
    const EliminatedPoint& point = normal_.eliminated()[batch[j]];
    for (int e = point.w_begin; e < point.w_end; ++e) {
      const int a = normal_.WBlock(e);
      y.block(normal_.ReducedOffset(a), column[j], normal_.BlockSize(a), point.v.rows()) =
          normal_.W(e) * point.v_inverse;
    }
  }
  Eigen::MatrixXd& product = *product_buffer;
  product.noalias() = reduced_inverse_.matrix() * y;  // T of every point, all rows
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t i = batch[j];
    const EliminatedPoint& point = normal_.eliminated()[i];
    const int t = static_cast<int>(point.v.rows());
    point_covariance_[i] =
        point.v_inverse + y.middleCols(column[j], t).transpose() * product.middleCols(column[j], t);
    int row = 0;
    for (int e = point.w_begin; e < point.w_end; ++e) {
      const int a = normal_.WBlock(e);
      const int na = normal_.BlockSize(a);
      cross_[i].middleRows(row, na) = -product.block(normal_.ReducedOffset(a), column[j], na, t);
      row += na;
    }
  }
}

Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> BlockCovariance::Cross(
    int reduced_block, std::size_t point) const {
  const auto& index = cross_index_[point];
  const auto it = std::lower_bound(index.begin(), index.end(), std::make_pair(reduced_block, 0));
  const Eigen::MatrixXd& cross = cross_[point];
  if (it == index.end() || it->first != reduced_block) {
    return {nullptr, 0, cross.cols(), Eigen::OuterStride<>(1)};
  }
  return {cross.data() + it->second, normal_.BlockSize(reduced_block), cross.cols(),
          Eigen::OuterStride<>(cross.rows())};
}

Eigen::MatrixXd BlockCovariance::Block(int a, int b) const {
  const int oa = normal_.ReducedOffset(a);
  const int ob = normal_.ReducedOffset(b);
  const int pa = normal_.EliminatedIndex(a);
  const int pb = normal_.EliminatedIndex(b);
  const auto size = [this](int block) { return normal_.BlockSize(block); };
  if (oa >= 0 && ob >= 0) return reduced_inverse_.Block(oa, size(a), ob, size(b));
  if (pa >= 0 && pa == pb) return point_covariance_[static_cast<std::size_t>(pa)];
  if (oa >= 0 && pb >= 0) {
    const auto cross = Cross(a, static_cast<std::size_t>(pb));
    if (cross.rows() > 0) return cross;
  }
  if (pa >= 0 && ob >= 0) {
    const auto cross = Cross(b, static_cast<std::size_t>(pa));
    if (cross.rows() > 0) return cross.transpose();
  }
  return Eigen::MatrixXd::Zero(size(a), size(b));
}

Eigen::MatrixXd BlockCovariance::Predicted(std::size_t k,
                                           const ObservationJacobian& jacobian) const {
  const std::vector<int>& blocks = normal_.model().observations()[k].blocks;
  const auto rows = jacobian.residual.size();
  Eigen::MatrixXd predicted = Eigen::MatrixXd::Zero(rows, rows);
  for (std::size_t ja = 0; ja < blocks.size(); ++ja) {
    const ObservationJacobian::RowMatrix& j_a = jacobian.blocks[ja];
    if (j_a.cols() == 0) continue;
    const int a = blocks[ja];
    const int oa = normal_.ReducedOffset(a);
    const int pa = normal_.EliminatedIndex(a);
    for (std::size_t jb = 0; jb < blocks.size(); ++jb) {
      const ObservationJacobian::RowMatrix& j_b = jacobian.blocks[jb];
      if (j_b.cols() == 0) continue;
      const int b = blocks[jb];
      const int ob = normal_.ReducedOffset(b);
      const int pb = normal_.EliminatedIndex(b);
      // The blocks are read in place (Block() copies): this runs once per observation.
      if (oa >= 0 && ob >= 0) {
        if (reduced_inverse_.dense()) {
          predicted.noalias() += j_a *
                                 reduced_inverse_.matrix().block(oa, ob, j_a.cols(), j_b.cols()) *
                                 j_b.transpose();
        } else {
          predicted.noalias() += j_a *
                                 reduced_inverse_.Block(oa, static_cast<int>(j_a.cols()), ob,
                                                        static_cast<int>(j_b.cols())) *
                                 j_b.transpose();
        }
      } else if (pa >= 0 && pa == pb) {
        predicted.noalias() +=
            j_a * point_covariance_[static_cast<std::size_t>(pa)] * j_b.transpose();
      } else if (oa >= 0 && pb >= 0) {
        const auto cross = Cross(a, static_cast<std::size_t>(pb));
        if (cross.rows() > 0) predicted.noalias() += j_a * cross * j_b.transpose();
      } else if (pa >= 0 && ob >= 0) {
        const auto cross = Cross(b, static_cast<std::size_t>(pa));
        if (cross.rows() > 0) predicted.noalias() += j_a * cross.transpose() * j_b.transpose();
      }
    }
  }
  return predicted;
}

}  // namespace rtcal::adjust::internal
