#pragma once

/// \file
/// OpenCV's pinhole intrinsics as plain numbers, and their exact conversion to and from the
/// collinearity model. The correspondence and its one gap (the shear B2) are written in
/// rtcal/camera/opencv.h, which wraps these functions in `cv::Mat`s; this header needs no OpenCV.

#include <array>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/export.h"

namespace rtcal::camera {

/// OpenCV's intrinsics as plain numbers: fx, fy, cx, cy in pixels; k1, k2, p1, p2, k3 unitless.
struct OpenCvIntrinsics {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  /// k1, k2, p1, p2, k3: OpenCV's order of `distCoeffs`.
  std::array<double, 5> dist_coeffs{};
};

/// The OpenCV intrinsics equal to `model` on `sensor`. Throws `InvalidArgumentError` when the
/// model has shear (B2 ≠ 0), which OpenCV cannot represent.
RTCAL_EXPORT OpenCvIntrinsics OpenCvIntrinsicsFrom(const CollinearityModel& model,
                                                   const DigitalSensor& sensor);

/// The model equal to `intrinsics` on `sensor` (whose pitch fixes the metric scale). Throws
/// `InvalidArgumentError` when fx, fy are not positive and finite or a coefficient is not finite.
RTCAL_EXPORT CollinearityModel ModelFromOpenCvIntrinsics(const OpenCvIntrinsics& intrinsics,
                                                         const DigitalSensor& sensor);

}  // namespace rtcal::camera
