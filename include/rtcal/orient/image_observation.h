#pragma once

/// \file
/// What the orientation solvers read: an image point measured in one image, and the camera that
/// took it. Image coordinates are image-frame metres (after interior orientation; see
/// rtcal/camera/conventions.h), so plate and digital cameras look alike here.

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"

namespace rtcal::orient {

/// A measured image point with its standard error (the same in x and y, uncorrelated).
struct ImagePoint {
  Eigen::Vector2d point_in_image_m = Eigen::Vector2d::Zero();  ///< Image frame, metres.
  double sigma_m = 1e-6;  ///< Standard error of each coordinate, metres, > 0.
};

/// A least-squares outcome shared by the solvers: how the refinement went and the a-posteriori
/// variance factor.
struct LeastSquaresSummary {
  bool converged = false;  ///< The solver met its convergence tolerance.
  int iterations = 0;      ///< Iterations of the refinement.
  int observations = 0;    ///< Scalar observations used.
  int unknowns = 0;        ///< Free parameters estimated.
  int redundancy = 0;      ///< observations − unknowns.
  /// A-posteriori standard error of unit weight, σ0 = sqrt(vᵀPv / redundancy) (dimensionless; 1
  /// when the stated sigmas are right). 0 when the redundancy is 0.
  double sigma0 = 0.0;
  /// Whether σ0² · redundancy lies inside the two-sided χ² acceptance region of
  /// `LeastSquaresOptions::chi_square_alpha` (true when the redundancy is 0).
  bool chi_square_passed = true;
};

/// Controls of the least-squares refinements.
struct LeastSquaresOptions {
  int max_iterations = 100;
  /// Relative change of the cost at which the refinement stops (Ceres' function_tolerance).
  double function_tolerance = 1e-15;
  /// Relative step size at which the refinement stops (Ceres' parameter_tolerance).
  double parameter_tolerance = 1e-14;
  /// Significance level of the two-sided χ² test of σ0 (0.01: 1 %).
  double chi_square_alpha = 0.01;
};

}  // namespace rtcal::orient
