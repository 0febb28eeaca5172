#include "rtcal/camera/digital_sensor.h"

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::camera {

DigitalSensor::DigitalSensor(int width_px, int height_px, double pitch_x_m, double pitch_y_m)
    : width_px_(width_px), height_px_(height_px), pitch_x_m_(pitch_x_m), pitch_y_m_(pitch_y_m) {
  if (width_px < 1 || height_px < 1) {
    throw InvalidArgumentError("sensor size width_px × height_px", ">= 1 × 1",
                               fmt::format("{} × {}", width_px, height_px));
  }
  for (const double pitch : {pitch_x_m, pitch_y_m}) {
    if (!(pitch > 0.0) || !std::isfinite(pitch)) {
      throw InvalidArgumentError("pixel pitch", "finite and > 0 m", fmt::format("{}", pitch));
    }
  }
}

}  // namespace rtcal::camera
