#include "adjust/normal_equations.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "rtcal/core/error.h"

namespace rtcal::adjust::internal {
namespace {

/// The W block of point `point` for reduced block `a`, created on first use.
Eigen::MatrixXd& WBlock(EliminatedPoint& point, int a, int rows) {
  for (auto& [block, w] : point.w) {
    if (block == a) return w;
  }
  point.w.emplace_back(a, Eigen::MatrixXd::Zero(rows, point.v.rows()));
  return point.w.back().second;
}

/// Relative smallest-eigenvalue bound below which a point's 3×3 normal block counts as singular
/// (a point seen along one ray, or by rays meeting at a vanishing angle).
constexpr double kPointConditionLimit = 1e-12;

}  // namespace

ReducedNormalEquations::ReducedNormalEquations(const AdjustmentModel& model,
                                               ceres::Problem& problem,
                                               const std::vector<ceres::ResidualBlockId>& ids) {
  const std::vector<ParameterBlock>& blocks = model.blocks();
  reduced_offset_.assign(blocks.size(), -1);
  eliminated_index_.assign(blocks.size(), -1);
  block_size_.assign(blocks.size(), 0);
  std::vector<bool> present(blocks.size(), false);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] == nullptr) continue;
    for (const int b : model.observations()[k].blocks) present[static_cast<std::size_t>(b)] = true;
  }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (!present[b] || blocks[b].tangent_size == 0) continue;
    block_size_[b] = blocks[b].tangent_size;
    if (blocks[b].eliminated) {
      eliminated_index_[b] = static_cast<int>(eliminated_.size());
      EliminatedPoint point;
      point.block = static_cast<int>(b);
      point.v = Eigen::MatrixXd::Zero(blocks[b].tangent_size, blocks[b].tangent_size);
      eliminated_.push_back(std::move(point));
    } else {
      reduced_offset_[b] = reduced_size_;
      reduced_blocks_.push_back(static_cast<int>(b));
      reduced_size_ += blocks[b].tangent_size;
    }
  }
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(reduced_size_, reduced_size_);

  jacobians_.assign(ids.size(), {});
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> raw;
  std::vector<double*> raw_pointers;
  Eigen::VectorXd residual;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] == nullptr) continue;
    const ObservationBlock& o = model.observations()[k];
    raw.resize(o.blocks.size());
    raw_pointers.assign(o.blocks.size(), nullptr);
    for (std::size_t j = 0; j < o.blocks.size(); ++j) {
      const ParameterBlock& block = blocks[static_cast<std::size_t>(o.blocks[j])];
      if (block.tangent_size == 0) continue;
      raw[j].resize(o.size, block.tangent_size);
      raw_pointers[j] = raw[j].data();
    }
    residual.resize(o.size);
    double cost = 0.0;
    if (!problem.EvaluateResidualBlock(ids[k], false, &cost, residual.data(),
                                       raw_pointers.data())) {
      throw SolveError("the Jacobian of " + model.Describe(o) +
                       " could not be evaluated (point behind the camera?)");
    }
    ObservationJacobian& jacobian = jacobians_[k];
    for (std::size_t j = 0; j < o.blocks.size(); ++j) {
      if (raw_pointers[j] != nullptr) jacobian.blocks.emplace_back(o.blocks[j], raw[j]);
    }
    // Accumulate U, V and W.
    for (const auto& [a, ja] : jacobian.blocks) {
      const int point_a = eliminated_index_[static_cast<std::size_t>(a)];
      for (const auto& [b, jb] : jacobian.blocks) {
        const int point_b = eliminated_index_[static_cast<std::size_t>(b)];
        if (point_a >= 0 && point_b >= 0) {
          eliminated_[static_cast<std::size_t>(point_a)].v.noalias() += ja.transpose() * jb;
        } else if (point_a < 0 && point_b < 0) {
          u.block(reduced_offset_[static_cast<std::size_t>(a)],
                  reduced_offset_[static_cast<std::size_t>(b)], ja.cols(), jb.cols())
              .noalias() += ja.transpose() * jb;
        } else if (point_a < 0) {
          WBlock(eliminated_[static_cast<std::size_t>(point_b)], a, static_cast<int>(ja.cols()))
              .noalias() += ja.transpose() * jb;
        }
      }
    }
  }

  schur_ = std::move(u);
  for (EliminatedPoint& point : eliminated_) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(point.v);
    const Eigen::VectorXd values = eigen.eigenvalues();
    if (!(values.minCoeff() > kPointConditionLimit * values.maxCoeff())) continue;
    point.v_inverse = eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
                      eigen.eigenvectors().transpose();
    for (const auto& [a, wa] : point.w) {
      const Eigen::MatrixXd y = wa * point.v_inverse;
      const int oa = reduced_offset_[static_cast<std::size_t>(a)];
      for (const auto& [b, wb] : point.w) {
        const int ob = reduced_offset_[static_cast<std::size_t>(b)];
        schur_.block(oa, ob, wa.rows(), wb.rows()).noalias() -= y * wb.transpose();
      }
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
