#pragma once

// Scenarios built in memory for the simulator tests, and the reduction of a simulated project to
// an adjust::Network (what the pipeline does: interior orientation of each plate, pixels to the
// image frame).

#include <set>
#include <string>
#include <utility>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/result.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::test {

/// The 1959 case in small: a Wild P-30 stereo pair over a 40-ft dish with three target rings.
sim::Scenario PlatePairScenario();

/// A convergent digital network (fullframe-24mm) of 8 images around a 12 m dish.
sim::Scenario ConvergentDigitalScenario();

/// Image points of `image` in the image frame (metres): comparator points through the affine
/// interior orientation fitted to the image's fiducials, or pixels through the sensor.
std::vector<Eigen::Vector2d> ImageFramePoints(const io::Project& project,
                                              const io::ProjectImage& image);

/// The project as a network with the truth as start values (cameras held fixed).
adjust::Network NetworkOf(const sim::SimulatedProject& simulated);

/// The image points data snooping removed, as (image id, point id), to compare with the truth's
/// injected blunders.
std::set<std::pair<std::string, std::string>> RemovedImagePoints(
    const adjust::Network& network, const adjust::AdjustmentResult& result);

}  // namespace rtcal::test
