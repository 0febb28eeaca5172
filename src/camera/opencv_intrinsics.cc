// The numeric half of rtcal/camera/opencv.h; needs no OpenCV.
#include "rtcal/camera/opencv_intrinsics.h"

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::camera {

OpenCvIntrinsics OpenCvIntrinsicsFrom(const CollinearityModel& model, const DigitalSensor& sensor) {
  using M = CollinearityModel;
  const M::ParameterVector& p = model.parameters();
  if (p[M::kB2] != 0.0) {
    throw InvalidArgumentError(
        "shear b2", "0 for OpenCV's model (its projection ignores the camera matrix's skew)",
        fmt::format("{}", p[M::kB2]));
  }
  const double c = p[M::kC];
  const Eigen::Vector2d centre = sensor.centre_px();
  OpenCvIntrinsics in;
  in.fx_px = (1.0 + p[M::kB1]) * c / sensor.pitch_x_m();
  in.fy_px = c / sensor.pitch_y_m();
  in.cx_px = centre.x() + p[M::kX0] / sensor.pitch_x_m();
  in.cy_px = centre.y() + p[M::kY0] / sensor.pitch_y_m();
  // OpenCV's p1 multiplies (r² + 2y²) in y, which is Brown's P2, and vice versa.
  in.dist_coeffs = {p[M::kK1] * c * c, p[M::kK2] * std::pow(c, 4), p[M::kP2] * c, p[M::kP1] * c,
                    p[M::kK3] * std::pow(c, 6)};
  return in;
}

CollinearityModel ModelFromOpenCvIntrinsics(const OpenCvIntrinsics& in,
                                            const DigitalSensor& sensor) {
  for (const double f : {in.fx_px, in.fy_px}) {
    if (!(f > 0.0) || !std::isfinite(f)) {
      throw InvalidArgumentError("OpenCV focal length fx, fy", "finite and > 0 px",
                                 fmt::format("{}", f));
    }
  }
  using M = CollinearityModel;
  const double c = in.fy_px * sensor.pitch_y_m();
  const Eigen::Vector2d centre = sensor.centre_px();
  const auto& d = in.dist_coeffs;
  M::ParameterVector p{};
  p[M::kC] = c;
  p[M::kX0] = (in.cx_px - centre.x()) * sensor.pitch_x_m();
  p[M::kY0] = (in.cy_px - centre.y()) * sensor.pitch_y_m();
  p[M::kK1] = d[0] / (c * c);
  p[M::kK2] = d[1] / std::pow(c, 4);
  p[M::kK3] = d[4] / std::pow(c, 6);
  p[M::kP1] = d[3] / c;
  p[M::kP2] = d[2] / c;
  p[M::kB1] = in.fx_px * sensor.pitch_x_m() / c - 1.0;
  return CollinearityModel(p);  // validates finiteness
}

}  // namespace rtcal::camera
