#pragma once

// The bundled wing scenario, read from calib/wing.yaml, cut down for the tests.

#include <map>
#include <string>

#include <Eigen/Core>

#include "rtcal/deflection/wing_simulation.h"

namespace rtcal::deflection::testing {

/// The bundled scenario with only the loads given (id → tip deflection, metres; the first the
/// reference), no dynamic series unless `dynamic`, and seed `seed`.
WingScenario TestScenario(const std::vector<std::pair<std::string, double>>& loads,
                          std::uint64_t seed, bool dynamic = false);

/// The true displacement of every point of epoch k against the reference, from the truths.
std::map<std::string, Eigen::Vector3d> TrueDisplacements(const SimulatedWing& wing,
                                                         std::size_t epoch);

}  // namespace rtcal::deflection::testing
