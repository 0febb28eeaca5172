#include "adjust/normal_equations.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "rtcal/core/error.h"

namespace rtcal::adjust::internal {
namespace {

/// Relative smallest-eigenvalue bound below which a point's 3×3 normal block counts as singular
/// (a point seen along one ray, or by rays meeting at a vanishing angle).
constexpr double kPointConditionLimit = 1e-12;

}  // namespace

ReducedNormalEquations::ReducedNormalEquations(const AdjustmentModel& model,
                                               ceres::Problem& problem,
                                               const std::vector<ceres::ResidualBlockId>& ids,
                                               bool store_jacobians) {
  const std::vector<ParameterBlock>& blocks = model.blocks();
  const std::vector<ObservationBlock>& observations = model.observations();
  reduced_offset_.assign(blocks.size(), -1);
  eliminated_index_.assign(blocks.size(), -1);
  block_size_.assign(blocks.size(), 0);
  std::vector<bool> present(blocks.size(), false);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] == nullptr) continue;
    for (const int b : observations[k].blocks) present[static_cast<std::size_t>(b)] = true;
  }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (!present[b] || blocks[b].tangent_size == 0) continue;
    block_size_[b] = blocks[b].tangent_size;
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
  schur_ = Eigen::MatrixXd::Zero(reduced_size_, reduced_size_);
  unreduced_diagonal_ = Eigen::VectorXd::Zero(reduced_size_);
  if (store_jacobians) jacobians_.assign(ids.size(), {});

  // The observations grouped by the eliminated point they touch (−1: none), so that each point's
  // V and W are accumulated in scratch space and eliminated at once.
  const auto eliminated_of = [&](const ObservationBlock& o) {
    for (const int b : o.blocks) {
      const int point = eliminated_index_[static_cast<std::size_t>(b)];
      if (point >= 0) return point;
    }
    return -1;
  };
  std::vector<int> group_start(eliminated_.size() + 2, 0);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] != nullptr)
      ++group_start[static_cast<std::size_t>(eliminated_of(observations[k]) + 2)];
  }
  for (std::size_t g = 1; g < group_start.size(); ++g) group_start[g] += group_start[g - 1];
  std::vector<int> order(static_cast<std::size_t>(group_start.back()));
  {
    std::vector<int> next(group_start.begin(), group_start.end() - 1);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (ids[k] == nullptr) continue;
      order[static_cast<std::size_t>(
          next[static_cast<std::size_t>(eliminated_of(observations[k]) + 1)]++)] =
          static_cast<int>(k);
    }
  }

  // Scratch, reused: the raw Jacobians of one observation, and V and W of one point.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> raw;
  std::vector<double*> raw_pointers;
  Eigen::VectorXd residual;
  SmallMatrix v;
  std::vector<std::pair<int, WMatrix>> w;
  const auto evaluate = [&](int k) {
    const ObservationBlock& o = observations[static_cast<std::size_t>(k)];
    raw.resize(o.blocks.size());
    raw_pointers.assign(o.blocks.size(), nullptr);
    for (std::size_t j = 0; j < o.blocks.size(); ++j) {
      const int tangent = block_size_[static_cast<std::size_t>(o.blocks[j])];
      if (tangent == 0) continue;
      raw[j].resize(o.size, tangent);
      raw_pointers[j] = raw[j].data();
    }
    residual.resize(o.size);
    double cost = 0.0;
    if (!problem.EvaluateResidualBlock(ids[static_cast<std::size_t>(k)], false, &cost,
                                       residual.data(), raw_pointers.data())) {
      throw SolveError("the Jacobian of " + model.Describe(o) +
                       " could not be evaluated (point behind the camera?)");
    }
    if (store_jacobians) {
      ObservationJacobian& jacobian = jacobians_[static_cast<std::size_t>(k)];
      jacobian.residual = residual;
      for (std::size_t j = 0; j < o.blocks.size(); ++j) {
        if (raw_pointers[j] != nullptr) jacobian.blocks.emplace_back(o.blocks[j], raw[j]);
      }
    }
  };
  // target(i, j) += Σ_r a(r, i) b(r, j) for row-major a (rows × ca) and b (rows × cb) into a
  // column-major target with leading dimension `stride` (plain loops: the blocks are tiny and
  // Eigen's dynamic-size products spend more on dispatch than on arithmetic here).
  const auto accumulate = [](const double* a, int ca, const double* b, int cb, int rows,
                             double* target, int stride) {
    for (int r = 0; r < rows; ++r) {
      const double* ra = a + r * ca;
      const double* rb = b + r * cb;
      for (int j = 0; j < cb; ++j) {
        double* column = target + static_cast<std::ptrdiff_t>(j) * stride;
        const double bj = rb[j];
        for (int i = 0; i < ca; ++i) column[i] += ra[i] * bj;
      }
    }
  };

  for (std::size_t g = 0; g + 1 < group_start.size(); ++g) {
    const int point_index = static_cast<int>(g) - 1;
    const int t = point_index >= 0 ? block_size_[static_cast<std::size_t>(
                                         eliminated_[static_cast<std::size_t>(point_index)].block)]
                                   : 0;
    v.setZero(t, t);
    w.clear();
    for (int n = group_start[g]; n < group_start[g + 1]; ++n) {
      const int k = order[static_cast<std::size_t>(n)];
      const ObservationBlock& o = observations[static_cast<std::size_t>(k)];
      evaluate(k);
      for (std::size_t ja = 0; ja < o.blocks.size(); ++ja) {
        if (raw_pointers[ja] == nullptr) continue;
        const int a = o.blocks[ja];
        const bool a_eliminated = eliminated_index_[static_cast<std::size_t>(a)] >= 0;
        const int ca = static_cast<int>(raw[ja].cols());
        // The W block of this point for reduced block a.
        WMatrix* wa = nullptr;
        if (!a_eliminated && point_index >= 0) {
          for (auto& [block, matrix] : w) {
            if (block == a) wa = &matrix;
          }
          if (wa == nullptr) {
            w.emplace_back(a, WMatrix::Zero(ca, t));
            wa = &w.back().second;
          }
        }
        for (std::size_t jb = 0; jb < o.blocks.size(); ++jb) {
          if (raw_pointers[jb] == nullptr) continue;
          const int b = o.blocks[jb];
          const bool b_eliminated = eliminated_index_[static_cast<std::size_t>(b)] >= 0;
          const int cb = static_cast<int>(raw[jb].cols());
          if (a_eliminated && b_eliminated) {
            accumulate(raw[ja].data(), ca, raw[jb].data(), cb, o.size, v.data(), t);
          } else if (!a_eliminated && !b_eliminated) {
            accumulate(
                raw[ja].data(), ca, raw[jb].data(), cb, o.size,
                schur_.data() + reduced_offset_[static_cast<std::size_t>(a)] +
                    static_cast<std::ptrdiff_t>(reduced_offset_[static_cast<std::size_t>(b)]) *
                        reduced_size_,
                reduced_size_);
            if (ja == jb) {
              unreduced_diagonal_.segment(reduced_offset_[static_cast<std::size_t>(a)], ca) +=
                  raw[ja].colwise().squaredNorm().transpose();
            }
          } else if (!a_eliminated) {
            accumulate(raw[ja].data(), ca, raw[jb].data(), cb, o.size, wa->data(), ca);
          }
        }
      }
    }
    if (point_index < 0) continue;

    // Eliminate the point: S −= W V⁻¹ Wᵀ over the pairs of reduced blocks it connects.
    EliminatedPoint& point = eliminated_[static_cast<std::size_t>(point_index)];
    point.v = v;
    Eigen::VectorXd values;
    SmallMatrix vectors;
    if (t == 3) {  // the common case, in closed form
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
      eigen.computeDirect(Eigen::Matrix3d(v));
      values = eigen.eigenvalues();
      vectors = eigen.eigenvectors();
    } else {
      const Eigen::SelfAdjointEigenSolver<SmallMatrix> eigen(v);
      values = eigen.eigenvalues();
      vectors = eigen.eigenvectors();
    }
    point.invertible = t > 0 && values.minCoeff() > kPointConditionLimit * values.maxCoeff();
    if (!point.invertible) continue;
    // The inverse by Cholesky, not from the eigenvectors: Eigen's closed-form 3 × 3 eigensolver
    // is accurate enough for the condition test above but not for V⁻¹, whose errors (~1e-9
    // relative) would survive the cancellation in S = U − W V⁻¹ Wᵀ and lift the datum's null
    // eigenvalues of a two-image network above the rank tolerance.
    point.v_inverse = v.llt().solve(SmallMatrix::Identity(t, t));
    for (const auto& [a, wa] : w) {
      const WMatrix y = wa * point.v_inverse;
      const int oa = reduced_offset_[static_cast<std::size_t>(a)];
      const int na = static_cast<int>(wa.rows());
      for (const auto& [b, wb] : w) {
        const int ob = reduced_offset_[static_cast<std::size_t>(b)];
        const int nb = static_cast<int>(wb.rows());
        for (int j = 0; j < nb; ++j) {
          double* column = schur_.data() + oa + static_cast<std::ptrdiff_t>(ob + j) * reduced_size_;
          for (int k = 0; k < t; ++k) {
            const double wbk = wb(j, k);
            const double* yk = y.data() + static_cast<std::ptrdiff_t>(k) * na;
            for (int i = 0; i < na; ++i) column[i] -= yk[i] * wbk;
          }
        }
      }
    }
    if (store_jacobians) {
      for (const auto& [a, wa] : w) point.w.emplace_back(a, wa);
    }
  }
}

void ReducedNormalEquations::Solve(const Eigen::MatrixXd& reduced_inverse,
                                   const Eigen::MatrixXd& b_reduced,
                                   const std::vector<Eigen::MatrixXd>& b_eliminated,
                                   Eigen::MatrixXd* x_reduced,
                                   std::vector<Eigen::MatrixXd>* x_eliminated) const {
  // x_c = Q_cc (b_c − Σ W_i V_i⁻¹ b_i),  x_i = V_i⁻¹ (b_i − W_iᵀ x_c).
  Eigen::MatrixXd rhs = b_reduced;
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    const Eigen::MatrixXd vb = point.v_inverse * b_eliminated[i];
    for (const auto& [a, wa] : point.w) {
      rhs.middleRows(reduced_offset_[static_cast<std::size_t>(a)], wa.rows()).noalias() -= wa * vb;
    }
  }
  *x_reduced = reduced_inverse * rhs;
  x_eliminated->resize(eliminated_.size());
  for (std::size_t i = 0; i < eliminated_.size(); ++i) {
    const EliminatedPoint& point = eliminated_[i];
    Eigen::MatrixXd r = b_eliminated[i];
    for (const auto& [a, wa] : point.w) {
      r.noalias() -= wa.transpose() *
                     x_reduced->middleRows(reduced_offset_[static_cast<std::size_t>(a)], wa.rows());
    }
    (*x_eliminated)[i] = point.v_inverse * r;
  }
}

BlockCovariance::BlockCovariance(const ReducedNormalEquations& normal,
                                 Eigen::MatrixXd reduced_inverse)
    : normal_(normal), reduced_inverse_(std::move(reduced_inverse)) {
  const std::vector<EliminatedPoint>& points = normal_.eliminated();
  point_covariance_.resize(points.size());
  cross_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const EliminatedPoint& point = points[i];
    // T_a = Σ_b Q_cc[a, b] W_b V⁻¹ over the reduced blocks b connected to the point; then
    // Q_cp[a] = −T_a and Q_pp = V⁻¹ + Σ_a (W_a V⁻¹)ᵀ T_a.
    std::vector<Eigen::MatrixXd> y;
    y.reserve(point.w.size());
    for (const auto& [b, wb] : point.w) y.push_back(wb * point.v_inverse);
    Eigen::MatrixXd q_pp = point.v_inverse;
    for (std::size_t ia = 0; ia < point.w.size(); ++ia) {
      const auto& [a, wa] = point.w[ia];
      const int oa = normal_.ReducedOffset(a);
      Eigen::MatrixXd t = Eigen::MatrixXd::Zero(wa.rows(), point.v.rows());
      for (std::size_t ib = 0; ib < point.w.size(); ++ib) {
        const int b = point.w[ib].first;
        t.noalias() +=
            reduced_inverse_.block(oa, normal_.ReducedOffset(b), wa.rows(), y[ib].rows()) * y[ib];
      }
      q_pp.noalias() += y[ia].transpose() * t;
      cross_[i].emplace_back(a, -t);
    }
    point_covariance_[i] = std::move(q_pp);
  }
}

Eigen::MatrixXd BlockCovariance::Block(int a, int b) const {
  const int oa = normal_.ReducedOffset(a);
  const int ob = normal_.ReducedOffset(b);
  const int pa = normal_.EliminatedIndex(a);
  const int pb = normal_.EliminatedIndex(b);
  const auto size = [this](int block) { return normal_.BlockSize(block); };
  if (oa >= 0 && ob >= 0) return reduced_inverse_.block(oa, ob, size(a), size(b));
  if (pa >= 0 && pa == pb) return point_covariance_[static_cast<std::size_t>(pa)];
  if (oa >= 0 && pb >= 0) {
    for (const auto& [block, cross] : cross_[static_cast<std::size_t>(pb)]) {
      if (block == a) return cross;
    }
  }
  if (pa >= 0 && ob >= 0) {
    for (const auto& [block, cross] : cross_[static_cast<std::size_t>(pa)]) {
      if (block == b) return cross.transpose();
    }
  }
  return Eigen::MatrixXd::Zero(size(a), size(b));
}

Eigen::MatrixXd BlockCovariance::Predicted(const ObservationJacobian& jacobian) const {
  const int rows = jacobian.blocks.empty() ? 0 : static_cast<int>(jacobian.blocks[0].second.rows());
  Eigen::MatrixXd predicted = Eigen::MatrixXd::Zero(rows, rows);
  for (const auto& [a, ja] : jacobian.blocks) {
    for (const auto& [b, jb] : jacobian.blocks) {
      predicted.noalias() += ja * Block(a, b) * jb.transpose();
    }
  }
  return predicted;
}

}  // namespace rtcal::adjust::internal
