#pragma once

/// \file
/// The modern general-quadric fit: works for any position and size of the surface, refines to
/// orthogonal distances, carries the coefficients' covariance, and says what kind of quadric the
/// data support — and when they cannot tell.
///
/// Steps (each one what the 1959 computation lacked):
/// 1. Coordinates centred on the centroid and scaled to unit RMS radius, so that the monomials are
///    of comparable size (the raw normal equations of Table III span eleven orders of magnitude).
/// 2. Algebraic fit normalised by ‖(A … J)‖ = 1 (the eigenvector of the smallest eigenvalue of the
///    monomials' scatter matrix, summed with step 1 in one pass over the points: 10⁶ points in
///    about 25 ms on two cores). Fixing J = 1 as the paper did cannot represent a surface through
///    the origin — for a dish in its own vertex frame J is exactly 0.
/// 3. Geometric refinement (Levenberg–Marquardt over one pass of the points per iteration, the
///    derivative written out): residual f(p)/‖∇f(p)‖ (the first-order orthogonal
///    distance, exact to second order in distance/curvature radius — far below a millimetre for a
///    reflector), coefficients on the unit sphere (steps in `ceres::SphereManifold<10>`'s tangent
///    space) so the scale gauge is removed.
/// 4. Data snooping on the distances (as in the paraboloid fit).
/// 5. Centre from the full quadratic form (2 M c = −b), axes and eigenvalues of M, and the
///    classification with the eigenvalues' standard errors.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/significance.h"
#include "rtcal/export.h"
#include "rtcal/surface/quadric.h"

namespace rtcal::surface {

enum class QuadricType {
  kEllipsoid,
  kImaginaryEllipsoid,  ///< No real points.
  kHyperboloidOneSheet,
  kHyperboloidTwoSheets,
  kCone,
  kEllipticParaboloid,
  kHyperbolicParaboloid,
  kEllipticCylinder,
  kHyperbolicCylinder,
  kParabolicCylinder,
  kDegenerate,  ///< Planes, lines, points.
};

/// "ellipsoid", "hyperboloid of two sheets", …
RTCAL_EXPORT const char* QuadricTypeName(QuadricType type);

struct QuadricClassification {
  QuadricType type = QuadricType::kDegenerate;  ///< With the eigenvalues as estimated.
  /// Eigenvalues of the quadratic form M (coefficients normalised to unit norm): the two
  /// largest-magnitude ones ascending, then the smallest-magnitude one (the axis of a dish).
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  /// First-order standard errors of `eigenvalues` from the coefficients' covariance.
  Eigen::Vector3d eigenvalue_standard_errors = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< Eigenvectors (columns), same order.
  std::optional<Eigen::Vector3d> centre;               ///< None for paraboloids and cylinders.
  /// Every type the data cannot rule out: each eigenvalue within `sigmas` standard errors of zero
  /// may be negative, zero or positive. More than one entry: the shape alone does not decide.
  std::vector<QuadricType> consistent_types;

  bool Ambiguous() const { return consistent_types.size() > 1; }
};

/// Classifies `quadric`. `covariance` is that of its coefficients (zero: classify exactly, with a
/// relative tolerance of 1e-9 for zero eigenvalues); `sigmas` sets how many standard errors count
/// as "within zero".
RTCAL_EXPORT QuadricClassification ClassifyQuadric(
    const Quadric& quadric,
    const Eigen::Matrix<double, 10, 10>& covariance = Eigen::Matrix<double, 10, 10>::Zero(),
    double sigmas = 3.0);

struct QuadricFitOptions {
  bool geometric_refinement = true;  ///< Off: the normalised algebraic fit only.
  double snooping_alpha = 0.001;     ///< 0: no data snooping (requires geometric refinement).
  /// Of each test or of a round's tests together, as ParaboloidFitOptions::snooping_level.
  SnoopingLevel snooping_level = SnoopingLevel::kPerTest;
  int max_blunders = -1;  ///< Negative: a quarter of the points.
  double classification_sigmas = 3.0;
  /// Threads for the passes over the points; 0: all hardware threads (the same result on any).
  int num_threads = 0;
};

struct QuadricFit {
  /// In the points' frame and unit (metres), coefficients of unit norm.
  Quadric quadric;
  /// Covariance of `quadric.coefficients` (a-posteriori, σ0² scaled); rank 9 (the norm is fixed).
  Eigen::Matrix<double, 10, 10> covariance = Eigen::Matrix<double, 10, 10>::Zero();
  QuadricClassification classification;
  double sigma0_m = 0;              ///< RMS orthogonal distance per degree of freedom.
  int observations = 0;             ///< Points used.
  int redundancy = 0;               ///< observations − 9.
  double test_alpha = 0;            ///< Significance of each test (α, or its Šidák share).
  double critical_value = 0;        ///< Of the snooping test.
  std::vector<double> distances_m;  ///< Signed first-order orthogonal distance per point.
  /// Studentised distances per point; empty without the geometric refinement (which tests).
  std::vector<double> test_values;
  std::vector<std::string> blunders;  ///< Ids set aside, in the order found.
  /// The progress callback asked to stop: the fit of the round reached, snooping unfinished.
  bool cancelled = false;
};

/// Fits a general quadric to `points`. Throws `GeometryError` for fewer than 10 points or points
/// that do not determine a quadric (all on a plane or a conic: the smallest eigenvalue of the
/// scatter matrix is then repeated).
RTCAL_EXPORT QuadricFit FitQuadric(const MeasuredPoints& points,
                                   const QuadricFitOptions& options = {},
                                   const Reporter& reporter = {});

}  // namespace rtcal::surface
