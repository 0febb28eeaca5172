#pragma once

// The cameras every camera test runs over: each calibration file under calib/cameras/ and
// synthetic models that stress one part of the collinearity model each (strong barrel and
// pincushion distortion near the corners, decentring, affinity and shear, a large plate format).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/units.h"

namespace rtcal::camera::testing {

struct CameraCase {
  std::string name;
  CollinearityModel model;
  std::optional<DigitalSensor> sensor;  // digital: measurements in pixels; plate: image-frame mm
  Eigen::Vector2d format_size_m = Eigen::Vector2d::Zero();

  // The unit round-trip tolerances are stated in: one pixel, or one millimetre on a plate.
  double MeasurementUnitM() const { return sensor ? sensor->pitch_x_m() : kMillimetre; }

  Eigen::Vector2d ImageFromMeasurement(const Eigen::Vector2d& measurement) const {
    return sensor ? sensor->ImageFromPixel(measurement)
                  : Eigen::Vector2d(measurement * kMillimetre);
  }
  Eigen::Vector2d MeasurementFromImage(const Eigen::Vector2d& point_in_image) const {
    return sensor ? sensor->PixelFromImage(point_in_image)
                  : Eigen::Vector2d(point_in_image / kMillimetre);
  }

  // An n_x × n_y grid of measurements spanning the whole image area, corners included: pixel
  // centres 0 … W−1 for a sensor, ±format/2 for a plate.
  std::vector<Eigen::Vector2d> MeasurementGrid(int n_x = 21, int n_y = 15) const {
    Eigen::Vector2d low;
    Eigen::Vector2d high;
    if (sensor) {
      low = Eigen::Vector2d::Zero();
      high = Eigen::Vector2d(sensor->width_px() - 1, sensor->height_px() - 1);
    } else {
      high = 0.5 * format_size_m / kMillimetre;
      low = -high;
    }
    std::vector<Eigen::Vector2d> grid;
    for (int j = 0; j < n_y; ++j) {
      for (int i = 0; i < n_x; ++i) {
        const Eigen::Vector2d t(static_cast<double>(i) / (n_x - 1),
                                static_cast<double>(j) / (n_y - 1));
        grid.push_back(low + t.cwiseProduct(high - low));
      }
    }
    return grid;
  }
};

// gtest prints the case by name rather than as bytes.
inline void PrintTo(const CameraCase& camera, std::ostream* os) { *os << camera.name; }

// A gtest-safe test name for a case ("file_wild-p30" → "file_wild_p30").
inline std::string CaseName(const ::testing::TestParamInfo<CameraCase>& param_info) {
  std::string name = param_info.param.name;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

inline std::vector<std::string> CalibrationFiles() {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RTCAL_SOURCE_DIR) + "/calib/cameras")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Millimetre-based coefficients, as a calibration report would state them, converted to SI.
inline CollinearityModel ModelFromMm(double c, double x0, double y0, double k1, double k2,
                                     double k3, double p1, double p2, double b1, double b2) {
  const double mm = kMillimetre;
  return CollinearityModel({c * mm, x0 * mm, y0 * mm, k1 / (mm * mm), k2 / std::pow(mm, 4),
                            k3 / std::pow(mm, 6), p1 / mm, p2 / mm, b1, b2});
}

inline std::vector<CameraCase> AllCameraCases() {
  std::vector<CameraCase> cases;
  for (const std::string& file : CalibrationFiles()) {
    const CameraCalibration calibration = LoadCameraCalibration(file);
    cases.push_back({"file_" + calibration.name, calibration.model, calibration.sensor,
                     calibration.format_size_m()});
  }
  // A 24 MP full-frame sensor of 6 µm pixels for the synthetic digital cases.
  const DigitalSensor sensor(6000, 4000, 6e-6, 6e-6);
  const Eigen::Vector2d sensor_size(sensor.width_m(), sensor.height_m());
  cases.push_back({"pinhole", CollinearityModel::Ideal(0.035), sensor, sensor_size});
  // About −2 mm (−330 px) at the corners of a 20 mm lens; the fold is far beyond them.
  cases.push_back({"barrel_strong", ModelFromMm(20.0, 0.1, -0.08, -2.0e-4, 0, 0, 0, 0, 0, 0),
                   sensor, sensor_size});
  cases.push_back({"pincushion_strong",
                   ModelFromMm(28.0, -0.05, 0.12, 1.5e-4, 2.0e-7, 1.0e-10, 0, 0, 0, 0), sensor,
                   sensor_size});
  cases.push_back({"decentring", ModelFromMm(24.0, 0.02, 0.03, -5e-5, 0, 0, 3.0e-5, -2.0e-5, 0, 0),
                   sensor, sensor_size});
  cases.push_back({"affinity_shear",
                   ModelFromMm(24.0, 0.02, 0.03, -5e-5, 1e-8, 0, 1e-6, 1e-6, 2.0e-4, -3.0e-4),
                   sensor, sensor_size});
  // A 230 × 230 mm plate of a 152 mm wide-angle film camera with every term.
  cases.push_back({"plate_wide_full",
                   ModelFromMm(152.0, 0.01, -0.02, 4e-9, -1e-13, 2e-18, 5e-7, -4e-7, 3e-5, 2e-5),
                   std::nullopt, Eigen::Vector2d(0.23, 0.23)});
  return cases;
}

}  // namespace rtcal::camera::testing
