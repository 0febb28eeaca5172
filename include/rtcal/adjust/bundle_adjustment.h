#pragma once

/// \file
/// The bundle adjustment: a rigorous least-squares adjustment of a photogrammetric network on
/// Ceres, with its statistics and precision.
///
///     AdjustmentOptions options;
///     options.datum.kind = DatumKind::kInnerConstraints;
///     options.data_snooping.enabled = true;
///     AdjustmentResult result = AdjustBundle(network, options, reporter);
///     result.statistics.sigma0;           // ≈ 1 when the sigmas are right
///     result.points[i].StandardErrors();  // a priori, metres
///
/// ## What it does
/// 1. Checks the network: ids unique and resolved, sigmas positive, every point determinable
///    (measured in ≥ 2 images, or in one image with control or a theodolite fixing the rest).
/// 2. Builds the Ceres problem: one block per image (quaternion × projection centre in the
///    world), the free interior parameters of each camera on a subset manifold (in the image's
///    block when the camera has one image), points, station orientations; analytic Jacobians
///    (verified against automatic differentiation in the tests).
/// 3. Checks the rank of the reduced (Schur-complement) normal matrix and throws
///    `RankDefectError` naming what the observations leave undetermined, unless the datum is
///    a free network, whose defect is removed by inner constraints.
/// 4. Solves (Levenberg–Marquardt), optionally under a robust loss; repeats for data snooping
///    and variance-component estimation.
/// 5. Computes the covariance through the reduced system: Σ_cc = S⁻¹ for cameras and images, and
///    per point V⁻¹ + V⁻¹WᵀΣ_ccWV⁻¹ — never a dense inverse of the whole normal matrix; then
///    redundancy numbers, w-tests, σ0 and the χ² test.
///
/// Progress: stage "bundle adjustment", one report per iteration (cost, step, time); cancelling
/// stops the solver and returns the estimates reached with `solver.cancelled` set and no
/// covariance.
///
/// Thread safety: none shared; concurrent calls on different networks are fine.

#include <string>
#include <vector>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/options.h"
#include "rtcal/adjust/result.h"
#include "rtcal/core/error.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"

namespace rtcal::adjust {

/// The observations do not determine every parameter: the reduced normal matrix has `defect`
/// more null directions than the datum removes. `undetermined()` names, for each null
/// direction, what moves along it ("datum: translation x", "point P7", "camera p30 K3", …).
class RTCAL_EXPORT RankDefectError : public GeometryError {
 public:
  RankDefectError(int defect, std::vector<std::string> undetermined);
  int defect() const noexcept { return defect_; }
  const std::vector<std::string>& undetermined() const noexcept { return undetermined_; }

 private:
  int defect_;
  std::vector<std::string> undetermined_;
};

/// Adjusts `network` as the file comment describes. Throws `InvalidArgumentError` for a
/// malformed network (message names the element and field), `RankDefectError` for an
/// undetermined one, `SolveError` when the solver fails (non-finite cost).
RTCAL_EXPORT AdjustmentResult AdjustBundle(const Network& network,
                                           const AdjustmentOptions& options = {},
                                           const Reporter& reporter = {});

}  // namespace rtcal::adjust
