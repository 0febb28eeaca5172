#pragma once

// Writing the files of a photograph project in a test: a digital camera's calibration file and
// the YAML text helpers both the calibration and the end-to-end tests use.

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"

namespace rtcal::targets::testing {

// A calibration file (camera_calibration.h schema) for `model` on `sensor`, lengths in mm.
inline void WriteCameraFile(const std::filesystem::path& path, const std::string& name,
                            const camera::CollinearityModel& model,
                            const camera::DigitalSensor& sensor) {
  using P = camera::CollinearityModel;
  const auto& p = model.parameters();
  std::ofstream(path) << fmt::format(
      "format: rtcal-camera\nversion: 1\nname: {}\nkind: digital\n"
      "units: {{length: mm, pixel_pitch: um}}\nimage_frame: x-right-y-down\n"
      "lens: {{f_number: 8}}\n"
      "interior: {{status: nominal, c: {:.17g}, x0: {:.17g}, y0: {:.17g}}}\n"
      "distortion: {{status: nominal, k1: {:.17g}, k2: {:.17g}, k3: {:.17g}, p1: {:.17g}, "
      "p2: {:.17g}, b1: {:.17g}, b2: {:.17g}}}\n"
      "sensor: {{width_px: {}, height_px: {}, pixel_pitch: {{x: {:.17g}, y: {:.17g}}}}}\n",
      name, p[P::kC] * 1e3, p[P::kX0] * 1e3, p[P::kY0] * 1e3, p[P::kK1] * 1e-6, p[P::kK2] * 1e-12,
      p[P::kK3] * 1e-18, p[P::kP1] * 1e-3, p[P::kP2] * 1e-3, p[P::kB1], p[P::kB2],
      sensor.width_px(), sensor.height_px(), sensor.pitch_x_m() * 1e6, sensor.pitch_y_m() * 1e6);
}

}  // namespace rtcal::targets::testing
