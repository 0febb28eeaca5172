#pragma once

// The deflection module's free networks: an epoch's image measurements alone, datum by inner
// constraints over chosen control points (deflection_analysis.h explains why).

#include <string>
#include <vector>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/io/project.h"

namespace rtcal::deflection {

/// `network` without its control and check points and without the observations its adjustment's
/// data snooping `removed`, the control points' start values set to their known coordinates (so
/// that inner constraints over them give every epoch one S-system). A point then on fewer than
/// two rays (image points or theodolite sightings) is undetermined in a free network: it leaves the network with its last
/// observation, and its id is added to `dropped_points`.
adjust::Network FreeNetworkOf(const adjust::Network& network,
                              const std::vector<io::ProjectControlPoint>& control,
                              const std::vector<adjust::RemovedObservation>& removed,
                              std::vector<std::string>& dropped_points);

/// Adjusts `network` as a free network with inner constraints over `datum_points`, with the
/// solver settings of `options` but no data snooping and no variance components (vᵀPv must come
/// from the same observations in every adjustment compared), the covariance only when asked.
adjust::AdjustmentResult AdjustFreeNetwork(const adjust::Network& network,
                                           const std::vector<std::string>& datum_points,
                                           const adjust::AdjustmentOptions& options,
                                           bool covariance);

}  // namespace rtcal::deflection
