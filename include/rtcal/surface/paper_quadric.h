#pragma once

/// \file
/// The 1959 computation of Ockert, "Photogrammetric radio telescope calibration", done exactly as
/// published so that its intermediate numbers can be held against the paper's:
///
/// 1. `FitQuadricPaper`: the general quadric with the constant term fixed to 1 (equation 2),
///    V_i = A x_i² + … + I z_i + 1 (equation 3), the 9 normal equations of Table I, solved by the
///    Gauss–Doolittle forward solution of Table III.
/// 2. `StandardPositionPaper`: translation by completing the square axis by axis, ignoring the
///    cross terms (equation 6), the characteristic equation of the quadratic-form matrix
///    (equations 8–12), its eigenvectors as the columns of P (equations 13–16), the determinant
///    check for a reflection, and u v w = Pᵀ (X Y Z) (equation 17).
///
/// These functions work on the numbers as given — in the paper, Autograph model millimetres in its
/// left-handed machine frame — with no unit or frame conversion, because reproducing the paper is
/// their purpose. The modern solver (`FitQuadric`) is the one to use on new data: the constant-term
/// normalisation fails for a surface through the origin, and the per-axis translation is not the
/// quadric's centre when cross terms are present.

#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/surface/quadric.h"

namespace rtcal::surface {

/// The normal equations N a = −n of Table III for the unknowns a = (A … I), with n the column
/// "J" (Σ monomial_k · 1), and their Gauss–Doolittle forward solution.
struct RTCAL_EXPORT PaperNormalEquations {
  /// The augmented 10 × 10 symmetric matrix [[N, n], [nᵀ, count]]: row and column k = 0 … 9 are
  /// the unknowns A … I and the constant J, exactly as the rows of Table III (upper half printed).
  Eigen::Matrix<double, 10, 10> augmented;
  /// Gauss–Doolittle forward solution, rows as printed in Table III: `reduced(k, j)` for j ≥ k is
  /// the reduced equation of row k, `divided(k, j) = reduced(k, j) / reduced(k, k)`.
  Eigen::Matrix<double, 10, 10> reduced;
  Eigen::Matrix<double, 10, 10> divided;

  /// The power of ten by which Table III prints entry (row, column): 10⁻⁶ among the quadratic
  /// unknowns A … F, 10⁻³ between a quadratic and a linear unknown or J, 1 among G, H, I, J.
  /// Equivalent to carrying A … F in units of 10⁻³.
  static double PrintedScale(int row, int column);
};

/// Result of the paper's least-squares quadric fit.
struct PaperQuadricFit {
  PaperNormalEquations normal_equations;
  Quadric quadric;            ///< A … I from the normal equations, J = 1.
  Eigen::VectorXd residuals;  ///< V_i of equation 3 at each point (unitless).
};

/// Fits equation 2 to `points` (any consistent unit and frame; the paper's were model mm).
/// Throws `GeometryError` for fewer than 9 points or singular normal equations (coplanar points,
/// points on a conic, or a surface through the origin, which the constant-term normalisation cannot
/// represent).
RTCAL_EXPORT PaperQuadricFit FitQuadricPaper(const std::vector<Eigen::Vector3d>& points);

/// The paper's reduction of a quadric to standard position.
struct PaperStandardPosition {
  /// Equation 6: X = x − translation.x(), … with translation_k = −b_k / (2 a_kk) from completing
  /// the square on each axis alone (cross terms ignored, as published).
  Eigen::Vector3d translation;
  /// The constant term K after the three completions of the square (J − Σ b_k² / 4a_kk), so that
  /// equation 7 reads  A X² + B Y² + C Z² + D XY + E XZ + F YZ + K = 0  when the cross terms are
  /// ignored as the paper ignores them.
  double constant_k = 0;
  /// Coefficients a, b, c of the characteristic cubic λ³ + a λ² + b λ + c = 0 (equation 12 written
  /// with the sign the paper uses: λ³ − 13.968713 λ² + …).
  Eigen::Vector3d characteristic_polynomial;
  /// Roots of the characteristic equation: the two largest-magnitude (lateral) ones ascending, then
  /// the axial one (smallest magnitude), as λ1, λ2, λ3 are listed in the paper.
  Eigen::Vector3d eigenvalues;
  /// Eigenvectors as columns, in the order of `eigenvalues`, each solved from (M − λ_k I) p = 0 by
  /// eliminating between two of its equations (equation 16; the pair whose solution is best
  /// conditioned), normalised, with its largest component positive; (u, v, w) = Pᵀ (X, Y, Z).
  Eigen::Matrix3d p;
  /// det P before any correction: +1 is a rotation, −1 a reflection.
  double determinant = 0;
  /// True when det P was −1; the second column was then negated so that P is a rotation.
  bool reflection_corrected = false;
};

/// Reduces `quadric` to standard position the paper's way. Throws `GeometryError` when a diagonal
/// coefficient A, B or C is zero (the per-axis completion of the square is then undefined).
RTCAL_EXPORT PaperStandardPosition StandardPositionPaper(const Quadric& quadric);

/// The three real roots, ascending, of the characteristic cubic λ³ + a λ² + b λ + c = 0 given as
/// (a, b, c) (equation 12); trigonometric solution polished by Newton steps. Throws
/// `InvalidArgumentError` when the cubic does not have three real roots (it is then not the
/// characteristic polynomial of a symmetric matrix). Near-double roots, like the paper's λ1 and
/// λ2, move by about δc / |f'(λ)| when c is rounded by δc: the paper carried six decimals.
RTCAL_EXPORT Eigen::Vector3d CharacteristicCubicRoots(const Eigen::Vector3d& abc);

}  // namespace rtcal::surface
