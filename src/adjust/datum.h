#pragma once

// The datum of a bundle adjustment: rank analysis of the reduced normal matrix, the names of what
// a rank defect leaves undetermined, and the inner-constraint (free-network) datum by
// S-transformation.
//
// A photogrammetric network without control is determined only up to a similarity transform
// (3 translations, 3 rotations, a scale: the datum defect 7, or 6 when distances give the scale).
// The seven infinitesimal similarity motions G (one column each, evaluated on every parameter's
// tangent coordinates) span the null space of the normal matrix N. The free-network solution
// keeps the datum points' centroid, orientation and scale (Gᵀ_datum dx = 0), and its covariance
// follows from any generalised inverse Q⁻ (here: a minimal-constraint one, holding the coordinates
// a pivoted QR of the null space picks) by the S-transformation
//
//     Q_E = S Q⁻ Sᵀ,   S = I − G (EᵀG)⁻¹ Eᵀ,   E = G restricted to the datum points,
//
// evaluated block by block without forming S (Baarda 1973; Koch 1999, §3.4).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "adjust/normal_equations.h"
#include "adjust/problem_builder.h"

namespace rtcal::adjust::internal {

/// Columns: translation x, y, z; rotation about x, y, z (about `centroid`); scale about it.
constexpr int kSimilarityDimension = 7;
/// The names of the seven similarity generators, for messages.
const char* SimilarityName(int k);

/// The seven similarity generators on block `b`'s tangent coordinates (tangent × 7).
Eigen::MatrixXd SimilarityGenerators(const AdjustmentModel& model, int b,
                                     const Eigen::Vector3d& centroid);

struct RankAnalysis {
  int defect = 0;  ///< Null directions of the reduced normal matrix.
  /// Whether every null direction is a similarity motion (a pure datum defect).
  bool datum_only = true;
  /// 7 × defect: the null directions as combinations of the similarity generators.
  Eigen::MatrixXd similarity_coefficients;
  /// Reduced coordinates a minimal-constraint generalised inverse holds (defect of them).
  std::vector<int> held_coordinates;
  /// What is undetermined, one line per null direction or singular point.
  std::vector<std::string> undetermined;
  /// Eliminated points whose own normal block is singular.
  int singular_points = 0;
};

/// Analyses the rank of `normal` (eigenvalues of the Jacobi-scaled reduced matrix below
/// `tolerance` × the largest count as null), dense or sparse form. The sparse form confirms the
/// datum's null directions by a sparse factor of the rest (its pivots against the same bound);
/// more null directions than the datum's are found and named through the dense matrix up to
/// 6,000 reduced unknowns, and beyond by the weakest pivot's coordinate only.
RankAnalysis AnalyseRank(const AdjustmentModel& model, const ReducedNormalEquations& normal,
                         const Eigen::Vector3d& centroid, double tolerance);

/// The S-transformation of a minimal-constraint covariance to the inner-constraint datum over
/// the blocks `datum_blocks`.
class InnerConstraintTransform {
 public:
  InnerConstraintTransform(const AdjustmentModel& model, const ReducedNormalEquations& normal,
                           const BlockCovariance& covariance, const std::vector<int>& datum_blocks,
                           const Eigen::Vector3d& centroid,
                           const Eigen::MatrixXd& similarity_coefficients);
  /// Q_E[a, b] from Q⁻[a, b].
  Eigen::MatrixXd Transform(int a, int b, const Eigen::MatrixXd& q_ab) const;

 private:
  Eigen::MatrixXd Generators(int b) const;
  Eigen::MatrixXd K(int b) const;

  const AdjustmentModel& model_;
  const ReducedNormalEquations& normal_;
  Eigen::Vector3d centroid_;
  Eigen::MatrixXd coefficients_;
  Eigen::MatrixXd h_;  // (EᵀG)⁻¹
  Eigen::MatrixXd m_;  // Eᵀ Q⁻ E
  Eigen::MatrixXd k_reduced_;
  std::vector<Eigen::MatrixXd> k_eliminated_;
};

/// Moves the current estimates along the null directions so that the datum points keep the
/// centroid, orientation and (when free) scale of their start values `start` (inner
/// constraints, applied as exact similarity transforms until the correction vanishes).
void ApplyInnerConstraints(AdjustmentModel* model, const std::vector<int>& datum_points,
                           const std::vector<Eigen::Vector3d>& start,
                           const Eigen::Vector3d& centroid,
                           const Eigen::MatrixXd& similarity_coefficients);

}  // namespace rtcal::adjust::internal
