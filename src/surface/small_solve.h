#pragma once

// One Ceres solve of a small dense surface problem, to full precision (private header).

#include <string>

namespace ceres {
class Problem;
}

namespace rtcal::surface::internal {

// Solves with dense QR and tight tolerances (the problems have ≤ 10 parameters, so precision is
// cheap and the statistics need the exact minimum). Returns the iterations taken; throws
// SolveError naming `what` when Ceres reports no usable solution.
int SolveSmallProblem(ceres::Problem& problem, const std::string& what);

}  // namespace rtcal::surface::internal
