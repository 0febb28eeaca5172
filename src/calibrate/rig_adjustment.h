#pragma once
// The rig's joint adjustment (rtcal/calibrate/board_calibration.h, "The rig").

#include <array>
#include <string>
#include <vector>

#include "rtcal/calibrate/board_calibration.h"

namespace rtcal::calibrate {

// How each interior parameter (CollinearityModel's order) scales when image-plane lengths are
// multiplied by `s`: c, x0, y0 as s, K1 … K3 as s⁻², s⁻⁴, s⁻⁶, P1, P2 as s⁻¹, B1, B2 not.
std::array<double, camera::CollinearityModel::kNumParameters> ParameterScale(double s);

// Logs `text` as a warning and keeps it in `warnings` (when not null).
void Warn(const Reporter& reporter, std::vector<std::string>* warnings, const std::string& text);

// Adjusts the cameras of `views` as one rig, the first camera the reference, from the start
// values and the kept observations of `cameras` (their own calibrations). A camera that never
// saw the board together with the reference is left out with a warning.
RigResult AdjustRig(const std::vector<CameraViews>& views, const std::vector<CameraResult>& cameras,
                    std::vector<std::string>* warnings, const Reporter& reporter);

}  // namespace rtcal::calibrate
