#pragma once

// The deflection module's free networks: an epoch's image measurements alone, datum by inner
// constraints over chosen control points (deflection_analysis.h explains why).

#include <string>
#include <vector>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/io/project.h"

namespace rtcal::deflection {

/// `network` without its control and check points, the control points' start values set to
/// their known coordinates (so that inner constraints over them give every epoch one S-system).
adjust::Network FreeNetworkOf(const adjust::Network& network,
                              const std::vector<io::ProjectControlPoint>& control);

/// Adjusts `network` as a free network with inner constraints over `datum_points`, with the
/// solver settings of `options` but no data snooping and no variance components (vᵀPv must come
/// from the same observations in every adjustment compared), the covariance only when asked.
adjust::AdjustmentResult AdjustFreeNetwork(const adjust::Network& network,
                                           const std::vector<std::string>& datum_points,
                                           const adjust::AdjustmentOptions& options,
                                           bool covariance);

}  // namespace rtcal::deflection
