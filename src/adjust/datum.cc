#include "adjust/datum.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"

#include "adjust/dense_cholesky.h"

namespace rtcal::adjust::internal {
namespace {

/// Generators of a point-like 3-vector x: dx = t + ω × (x − centroid) + s (x − centroid).
Eigen::Matrix<double, 3, 7> PointGenerators(const Eigen::Vector3d& x,
                                            const Eigen::Vector3d& centroid) {
  Eigen::Matrix<double, 3, 7> g;
  g.leftCols<3>().setIdentity();
  g.middleCols<3>(3) = -Skew(x - centroid);
  g.col(6) = x - centroid;
  return g;
}

/// A null direction below this relative residual after projection onto the similarity
/// generators counts as a datum direction.
constexpr double kDatumResidualLimit = 1e-6;

/// Reduced unknowns up to which a sparse-form rank analysis that finds more than the datum's
/// null directions forms the dense matrix to find and name them (1 GB at 11,000).
constexpr int kDenseRankAnalysisLimit = 6000;

/// The columns of the eigenvectors of `scaled` (symmetric) whose eigenvalues are ≤ `limit`.
Eigen::MatrixXd NullDirections(const Eigen::MatrixXd& scaled, double limit) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
  int d = 0;
  while (d < values.size() && values(d) <= limit) ++d;
  return eigen.eigenvectors().leftCols(d);
}

/// The coordinates to hold for a minimal-constraint generalised inverse of a matrix with the
/// null directions `null` (n × d): those a pivoted QR of its transpose picks (the largest
/// independent components), sorted.
std::vector<int> HeldCoordinates(const Eigen::MatrixXd& null) {
  std::vector<int> held;
  if (null.cols() == 0) return held;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(null.transpose());
  for (int k = 0; k < null.cols(); ++k) held.push_back(qr.colsPermutation().indices()(k));
  std::sort(held.begin(), held.end());
  return held;
}

/// The name of reduced coordinate `coordinate` ("image 12 centre x").
std::string CoordinateOf(const AdjustmentModel& model, const ReducedNormalEquations& normal,
                         int coordinate) {
  for (const int b : normal.reduced_blocks()) {
    const int offset = normal.ReducedOffset(b);
    if (coordinate >= offset && coordinate < offset + normal.BlockSize(b)) {
      return model.CoordinateName(b, coordinate - offset);
    }
  }
  return fmt::format("reduced coordinate {}", coordinate);
}

}  // namespace

const char* SimilarityName(int k) {
  static constexpr const char* kNames[kSimilarityDimension] = {
      "translation x",    "translation y",    "translation z", "rotation about x",
      "rotation about y", "rotation about z", "scale"};
  return kNames[k];
}

Eigen::MatrixXd SimilarityGenerators(const AdjustmentModel& model, int b,
                                     const Eigen::Vector3d& centroid) {
  const ParameterBlock& block = model.blocks()[static_cast<std::size_t>(b)];
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(block.tangent_size, kSimilarityDimension);
  if (block.tangent_size == 0) return g;
  switch (block.kind) {
    case BlockKind::kPose: {
      // World rotation ω changes R to R·exp(−[ω]×) = exp(−[Rω]×)·R; Ceres' quaternion tangent δ
      // is half the rotation vector applied on the left, so δ = −R ω / 2. The centre moves like
      // a point; interior parameters folded into the block do not move.
      const Rigid3d pose = model.CamFromWorld(block.owner);
      g.block<3, 3>(0, 3) = -0.5 * pose.rotation.toRotationMatrix();
      g.middleRows<3>(3) = PointGenerators(pose.OriginOfBInA(), centroid);
      break;
    }
    case BlockKind::kIntrinsics:
      break;
    case BlockKind::kPoint: {
      const Eigen::Matrix<double, 3, 7> full = PointGenerators(model.Point(block.owner), centroid);
      for (std::size_t k = 0; k < block.free_indices.size(); ++k) {
        g.row(static_cast<int>(k)) = full.row(block.free_indices[k]);
      }
      break;
    }
    case BlockKind::kOrientation:
      // A rotation about +z by ω turns every azimuth by −ω; the circle orientation follows.
      g(0, 5) = -1.0;
      break;
  }
  return g;
}

RankAnalysis AnalyseRank(const AdjustmentModel& model, const ReducedNormalEquations& normal,
                         const Eigen::Vector3d& centroid, double tolerance) {
  RankAnalysis analysis;
  const std::vector<int> image_counts = model.ImageCounts();
  for (const EliminatedPoint& point : normal.eliminated()) {
    if (point.invertible) continue;
    const int owner = model.blocks()[static_cast<std::size_t>(point.block)].owner;
    analysis.undetermined.push_back(
        fmt::format("point {} (measured in {} image{}, rays too close to parallel or too few)",
                    model.network().points[static_cast<std::size_t>(owner)].id,
                    image_counts[static_cast<std::size_t>(owner)],
                    image_counts[static_cast<std::size_t>(owner)] == 1 ? "" : "s"));
    ++analysis.singular_points;
  }
  const int n = normal.reduced_size();
  if (n == 0) return analysis;

  // Scaled by the reduced parameters' own information before the points were eliminated (the
  // diagonal of U), the eigenvalues are comparable across units (radians, metres, m⁻²) and say
  // what share of its information a direction keeps after the elimination. Scaling by S's own
  // diagonal instead would divide by the result of the elimination's cancellation: in a two-image
  // network almost all of a centre's information is datum, and the roundoff of S ≈ 0 along it
  // (~1e-9 of U) would be magnified above any sensible tolerance.
  const Eigen::VectorXd schur_diagonal = normal.sparse()
                                             ? Eigen::VectorXd(normal.sparse_schur().diagonal())
                                             : Eigen::VectorXd(normal.schur().diagonal());
  const Eigen::VectorXd& information = normal.unreduced_diagonal();
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) {
    scale(i) = information(i) > 0.0      ? 1.0 / std::sqrt(information(i))
               : schur_diagonal(i) > 0.0 ? 1.0 / std::sqrt(schur_diagonal(i))
                                         : 1.0;
  }

  // Similarity generators on the reduced coordinates, scaled like the matrix (x̃ = x / scale).
  Eigen::MatrixXd generators = Eigen::MatrixXd::Zero(n, kSimilarityDimension);
  for (const int b : normal.reduced_blocks()) {
    generators.middleRows(normal.ReducedOffset(b), normal.BlockSize(b)) =
        SimilarityGenerators(model, b, centroid);
  }
  const Eigen::MatrixXd generators_scaled = scale.cwiseInverse().asDiagonal() * generators;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> generator_qr(generators_scaled);
  // The null combinations of the generators (the 7 × 7 eigenproblem of S̃ `projected` on
  // `basis`, orthonormal in the generators' span): the candidates for the null space, below
  // `limit` (‖S̃‖_F bounds the largest eigenvalue).
  const auto candidates = [&](const Eigen::MatrixXd& projected, const Eigen::MatrixXd& basis,
                              double limit) {
    if (basis.cols() == 0) return Eigen::MatrixXd(n, 0);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> small(projected);
    int d = 0;
    while (d < basis.cols() && small.eigenvalues()(d) <= limit) ++d;
    return Eigen::MatrixXd(basis * small.eigenvectors().leftCols(d));
  };
  const int generator_rank = static_cast<int>(generator_qr.rank());
  const Eigen::MatrixXd generator_basis =
      generator_rank > 0 ? Eigen::MatrixXd(generator_qr.householderQ() *
                                           Eigen::MatrixXd::Identity(n, generator_rank))
                         : Eigen::MatrixXd(n, 0);

  // Fast path: the null directions of a photogrammetric network are as a rule similarity
  // motions, known in advance. Find the null combinations of the generators, then confirm that
  // the matrix is regular on the rest with one Cholesky factorisation: n³/3 operations instead
  // of the ~9n³ of a full eigendecomposition (seconds instead of minutes at a thousand images).
  // Only when that fails is the full eigendecomposition computed, to find and name the other null
  // directions.
  Eigen::MatrixXd null_scaled;
  if (normal.sparse()) {
    // The sparse form: S̃'s upper triangle, and regularity on the rest from a sparse factor of S̃
    // without the coordinates a minimal datum would hold for the candidates (regular exactly when
    // the candidates are the whole null space).
    const Eigen::SparseMatrix<double> scaled =
        scale.asDiagonal() * normal.sparse_schur() * scale.asDiagonal();
    // ‖S̃‖_F from its upper triangle: the off-diagonal entries count twice.
    const double limit =
        tolerance * std::sqrt(2.0 * scaled.squaredNorm() - scaled.diagonal().squaredNorm());
    const Eigen::MatrixXd candidate = candidates(
        generator_basis.transpose() * (scaled.selfadjointView<Eigen::Upper>() * generator_basis),
        generator_basis, limit);
    int weakest = -1;
    if (SparseRegularWithout(scaled, HeldCoordinates(candidate), limit, &weakest)) {
      null_scaled = candidate;
    } else if (n <= kDenseRankAnalysisLimit) {
      const Eigen::SparseMatrix<double> full = scaled.selfadjointView<Eigen::Upper>();
      null_scaled = NullDirections(Eigen::MatrixXd(full), limit);
    } else {
      // Too large to find the other null directions: name the coordinate the factor found
      // weakest, with the datum directions the candidates hold.
      analysis.defect = static_cast<int>(candidate.cols()) + 1;
      analysis.datum_only = false;
      analysis.undetermined.push_back(
          weakest < 0 ? std::string("the reduced normal matrix is singular beyond the datum")
                      : "undetermined, at least: " + CoordinateOf(model, normal, weakest));
      return analysis;
    }
  } else {
    // Formed again for the full eigendecomposition: the fast path changes it in place (each
    // n_c × n_c copy is memory touched for the first time, which costs more than the arithmetic).
    const auto scaled_schur = [&] {
      return Eigen::MatrixXd(scale.asDiagonal() * normal.schur() * scale.asDiagonal());
    };
    Eigen::MatrixXd scaled = scaled_schur();
    const double limit = tolerance * scaled.norm();
    const Eigen::MatrixXd candidate =
        candidates(generator_basis.transpose() * scaled * generator_basis, generator_basis, limit);
    // S̃ + N₀N₀ᵀ (upper triangle) and its factor, in place of S̃.
    if (candidate.cols() > 0) scaled.selfadjointView<Eigen::Upper>().rankUpdate(candidate);
    const bool regular_elsewhere = FactorUpper(scaled, normal.num_threads()) &&
                                   scaled.diagonal().cwiseAbs2().minCoeff() > limit;
    if (regular_elsewhere) {
      null_scaled = candidate;
    } else {
      scaled = Eigen::MatrixXd();
      null_scaled = NullDirections(scaled_schur(), limit);
    }
  }
  const int defect = static_cast<int>(null_scaled.cols());
  analysis.defect = defect;
  if (defect == 0) return analysis;

  analysis.similarity_coefficients = generator_qr.solve(null_scaled);
  const double residual =
      (generators_scaled * analysis.similarity_coefficients - null_scaled).norm() /
      std::sqrt(static_cast<double>(defect));
  analysis.datum_only = residual < kDatumResidualLimit;

  // Name the pure similarity motions that lie in the null space, then, for what is left, the
  // coordinates that move most.
  Eigen::MatrixXd named(n, 0);
  for (int k = 0; k < kSimilarityDimension; ++k) {
    const Eigen::VectorXd g = generators_scaled.col(k);
    if (!(g.norm() > 0.0)) continue;
    const Eigen::VectorXd unit = g.normalized();
    const double outside = (unit - null_scaled * (null_scaled.transpose() * unit)).norm();
    if (outside < kDatumResidualLimit) {
      analysis.undetermined.push_back(std::string("datum: ") + SimilarityName(k));
      named.conservativeResize(n, named.cols() + 1);
      named.col(named.cols() - 1) = unit;
    }
  }
  if (named.cols() < defect) {
    Eigen::MatrixXd rest = null_scaled;
    if (named.cols() > 0) {
      const Eigen::HouseholderQR<Eigen::MatrixXd> named_qr(named);
      const Eigen::MatrixXd q =
          named_qr.householderQ() * Eigen::MatrixXd::Identity(n, named.cols());
      rest -= q * (q.transpose() * rest);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(rest, Eigen::ComputeThinU);
    for (int k = 0; k < defect - static_cast<int>(named.cols()); ++k) {
      const Eigen::VectorXd direction = svd.matrixU().col(k);
      std::vector<int> order(static_cast<std::size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(
          order.begin(), order.begin() + std::min(n, 3), order.end(),
          [&](int a, int b) { return std::abs(direction(a)) > std::abs(direction(b)); });
      std::string names;
      for (int j = 0; j < std::min(n, 3); ++j) {
        const int coordinate = order[static_cast<std::size_t>(j)];
        if (std::abs(direction(coordinate)) < 0.1 * std::abs(direction(order[0]))) break;
        names += (names.empty() ? "" : ", ") + CoordinateOf(model, normal, coordinate);
      }
      analysis.undetermined.push_back("undetermined combination of " + names);
    }
  }

  analysis.held_coordinates = HeldCoordinates(null_scaled);
  return analysis;
}

InnerConstraintTransform::InnerConstraintTransform(const AdjustmentModel& model,
                                                   const ReducedNormalEquations& normal,
                                                   const BlockCovariance& covariance,
                                                   const std::vector<int>& datum_blocks,
                                                   const Eigen::Vector3d& centroid,
                                                   const Eigen::MatrixXd& similarity_coefficients)
    : model_(model), normal_(normal), centroid_(centroid), coefficients_(similarity_coefficients) {
  const int d = static_cast<int>(coefficients_.cols());
  // E: the null-space generators on the datum points' coordinates only.
  Eigen::MatrixXd e_reduced = Eigen::MatrixXd::Zero(normal_.reduced_size(), d);
  std::vector<Eigen::MatrixXd> e_eliminated;
  for (const EliminatedPoint& point : normal_.eliminated()) {
    e_eliminated.push_back(Eigen::MatrixXd::Zero(point.v.rows(), d));
  }
  Eigen::MatrixXd etg = Eigen::MatrixXd::Zero(d, d);
  for (const int b : datum_blocks) {
    if (normal_.BlockSize(b) == 0) continue;
    const Eigen::MatrixXd g = Generators(b);
    etg.noalias() += g.transpose() * g;
    if (normal_.ReducedOffset(b) >= 0) {
      e_reduced.middleRows(normal_.ReducedOffset(b), g.rows()) = g;
    } else {
      e_eliminated[static_cast<std::size_t>(normal_.EliminatedIndex(b))] = g;
    }
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(etg);
  if (!lu.isInvertible()) {
    throw GeometryError("the inner-constraint points do not fix the datum (too few, or collinear)");
  }
  h_ = lu.inverse();
  normal_.Solve(covariance.reduced_inverse(), e_reduced, e_eliminated, &k_reduced_, &k_eliminated_);
  m_ = Eigen::MatrixXd::Zero(d, d);
  for (const int b : datum_blocks) {
    if (normal_.BlockSize(b) == 0) continue;
    m_.noalias() += Generators(b).transpose() * K(b);
  }
}

Eigen::MatrixXd InnerConstraintTransform::Generators(int b) const {
  return SimilarityGenerators(model_, b, centroid_) * coefficients_;
}

Eigen::MatrixXd InnerConstraintTransform::K(int b) const {
  if (normal_.ReducedOffset(b) >= 0) {
    return k_reduced_.middleRows(normal_.ReducedOffset(b), normal_.BlockSize(b));
  }
  const int point = normal_.EliminatedIndex(b);
  if (point >= 0) return k_eliminated_[static_cast<std::size_t>(point)];
  return Eigen::MatrixXd::Zero(0, coefficients_.cols());
}

Eigen::MatrixXd InnerConstraintTransform::Transform(int a, int b,
                                                    const Eigen::MatrixXd& q_ab) const {
  if (q_ab.size() == 0) return q_ab;
  const Eigen::MatrixXd ga = Generators(a);
  const Eigen::MatrixXd gb = Generators(b);
  const Eigen::MatrixXd ka = K(a);
  const Eigen::MatrixXd kb = K(b);
  return q_ab - ga * h_ * kb.transpose() - ka * h_ * gb.transpose() +
         ga * h_ * m_ * h_ * gb.transpose();
}

void ApplyInnerConstraints(AdjustmentModel* model, const std::vector<int>& datum_points,
                           const std::vector<Eigen::Vector3d>& start,
                           const Eigen::Vector3d& centroid,
                           const Eigen::MatrixXd& similarity_coefficients) {
  for (int iteration = 0; iteration < 10; ++iteration) {
    // a = (EᵀG)⁻¹ Eᵀ (x − x0): the datum points' departure from their start along the null
    // directions; remove it by the similarity −C a.
    // Summed over the full generators G = [I, −[d]×, d] (d = x − centroid) and then E = G C:
    // EᵀG = Cᵀ(ΣGᵀG)C. ΣGᵀG and ΣGᵀ(x − x0) come from the points' moments (Σd, Σddᵀ, Σ|d|²,
    // Σr, Σd × r, Σdᵀr for r = x − x0), in closed form: a 3 × 7 product per point cost as much
    // as the rest of a BAL problem's set-up.
    Eigen::Vector3d sum_d = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_ddt = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum_r = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum_d_cross_r = Eigen::Vector3d::Zero();
    double sum_d_dot_r = 0.0;
    double size = 0.0;
    for (std::size_t k = 0; k < datum_points.size(); ++k) {
      const Eigen::Vector3d x = model->Point(datum_points[k]);
      const Eigen::Vector3d d = x - centroid;
      const Eigen::Vector3d r = x - start[k];
      sum_d += d;
      sum_ddt.noalias() += d * d.transpose();
      sum_r += r;
      sum_d_cross_r += d.cross(r);
      sum_d_dot_r += d.dot(r);
      size = std::max(size, d.norm());
    }
    const double sum_d_squared = sum_ddt.trace();
    Eigen::Matrix<double, kSimilarityDimension, kSimilarityDimension> gtg;
    gtg.block<3, 3>(0, 0) = static_cast<double>(datum_points.size()) * Eigen::Matrix3d::Identity();
    gtg.block<3, 3>(0, 3) = -Skew(sum_d);
    gtg.block<3, 3>(3, 0) = Skew(sum_d);
    gtg.block<3, 1>(0, 6) = sum_d;
    gtg.block<1, 3>(6, 0) = sum_d.transpose();
    gtg.block<3, 3>(3, 3) = sum_d_squared * Eigen::Matrix3d::Identity() - sum_ddt;
    gtg.block<3, 1>(3, 6).setZero();  // Σ [d]× d = 0
    gtg.block<1, 3>(6, 3).setZero();
    gtg(6, 6) = sum_d_squared;
    Eigen::Matrix<double, kSimilarityDimension, 1> gtx;
    gtx << sum_r, sum_d_cross_r, sum_d_dot_r;
    const Eigen::MatrixXd etg = similarity_coefficients.transpose() * gtg * similarity_coefficients;
    const Eigen::VectorXd etx = similarity_coefficients.transpose() * gtx;
    const Eigen::VectorXd a = etg.fullPivLu().solve(etx);
    const Eigen::VectorXd motion = similarity_coefficients * a;  // t, ω, s
    const Eigen::Vector3d omega = motion.segment<3>(3);
    const double rotation_angle = omega.norm();
    const Eigen::Matrix3d rotation =
        rotation_angle > 0.0
            ? Eigen::AngleAxisd(-rotation_angle, omega / rotation_angle).toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    model->ApplySimilarity(centroid, 1.0 - motion(6), rotation, -motion.head<3>());
    const double change = motion.head<3>().norm() + size * (rotation_angle + std::abs(motion(6)));
    if (!(change > 1e-13 * std::max(size, 1.0))) break;
  }
}

}  // namespace rtcal::adjust::internal
