#pragma once
// The rig's joint adjustment (rtcal/calibrate/board_calibration.h, "The rig").

#include <string>
#include <vector>

#include "rtcal/calibrate/board_calibration.h"

namespace rtcal::calibrate {

// Adjusts the cameras of `views` as one rig, the first camera the reference, from the start
// values and the kept observations of `cameras` (their own calibrations). A camera that never
// saw the board together with the reference is left out with a warning.
RigResult AdjustRig(const std::vector<CameraViews>& views, const std::vector<CameraResult>& cameras,
                    std::vector<std::string>* warnings, const Reporter& reporter);

}  // namespace rtcal::calibrate
