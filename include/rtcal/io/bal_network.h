#pragma once

/// \file
/// A BAL problem (bal_file.h) as an rtcal network, and the adjusted network back as a BAL problem:
/// the bridge between the benchmark's file format and rtcal's adjustment. Part of io's formats,
/// not of its file toolkit: it needs the adjust module's network.

#include <vector>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/result.h"
#include "rtcal/export.h"
#include "rtcal/io/bal_file.h"

namespace rtcal::io {

/// A BAL problem as an rtcal network, and how the two correspond.
struct BalNetwork {
  adjust::Network network;
  /// Observations left out because their point lies behind (or in the plane of) their camera,
  /// P.z ≥ 0; rtcal's collinearity model has no projection for them.
  int dropped_behind_camera = 0;
  /// Points left out because fewer than two observations in front of a camera remained (an
  /// adjustment could not determine them); their remaining observations are left out too and
  /// counted here, not in `dropped_behind_camera`.
  int dropped_points = 0;
  int dropped_observations_of_dropped_points = 0;
  /// For each network point, its index in `BalProblem::points`.
  std::vector<int> point_index;
  /// For each network image point, its index in `BalProblem::observations`.
  std::vector<int> observation_index;
};

/// Converts `problem` into an rtcal network:
/// - one `adjust::Camera` ("c0", "c1", … by BAL index) per BAL camera with the collinearity model
///   c = f, K1 = k1/f², K2 = k2/f⁴ and every other parameter 0, free parameters {kC, kK1, kK2};
/// - one `adjust::Image` per BAL camera, id equal to its camera's id, with the pose converted to
///   rtcal's camera frame (z into the scene, y down; rtcal/camera/conventions.h): BAL's frame is
///   rtcal's rotated by 180° about x, M = diag(1, −1, −1), so R' = M·R and t' = M·t;
/// - one `adjust::ObjectPoint` ("p0", "p1", … by BAL index) per point;
/// - one image point per observation in front of its camera, with y negated (rtcal's image y points
///   down) and sigma 1, so that rtcal's cost ½·Σ(v/σ)² is BAL's cost over the same observations.
///
/// Units: the network's "metres" are BAL's units. Image coordinates, the principal distance and
/// the sigmas are in pixels, used as the model's length unit (K1 in px⁻², K2 in px⁻⁴); object
/// coordinates are in the problem's own unit. rtcal's projection then reproduces BAL's exactly
/// (x_rtcal = x_BAL, y_rtcal = −y_BAL) for every point in front of its camera.
///
/// The network has no control: adjust it as a free network (`DatumKind::kInnerConstraints`).
/// Throws `InvalidArgumentError` when a camera's focal length is not > 0 (rtcal's model needs
/// c > 0) or an index is out of range (a problem not from `ReadBalProblem`).
RTCAL_EXPORT BalNetwork ToNetwork(const BalProblem& problem);

/// `problem` with the adjusted cameras and points of `result` (an adjustment of
/// `converted.network`, `converted` = `ToNetwork(problem)`), converted back to BAL's conventions;
/// dropped points keep their values. Observations are unchanged, so `BalCost` of the result is
/// BAL's cost of rtcal's solution (over every observation, the dropped ones included). Throws
/// `InvalidArgumentError` when `result` does not have the network's cameras, images and points.
RTCAL_EXPORT BalProblem FromAdjustment(const BalProblem& problem, const BalNetwork& converted,
                                       const adjust::AdjustmentResult& result);

}  // namespace rtcal::io
