#include "rtcal/camera/collinearity_model.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <fmt/format.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"

namespace rtcal::camera {

namespace {

constexpr const char* kParameterNames[CollinearityModel::kNumParameters] = {
    "c_m",       "x0_m",     "y0_m",     "k1_per_m2", "k2_per_m4",
    "k3_per_m6", "p1_per_m", "p2_per_m", "b1",        "b2"};

Eigen::Vector2d Distorted(const double* p, const Eigen::Vector2d& ideal) {
  Eigen::Vector2d distorted;
  CollinearityModel::Distort(p, ideal.x(), ideal.y(), &distorted.x(), &distorted.y());
  return distorted;
}

}  // namespace

const char* CollinearityModel::ParameterName(Parameter parameter) noexcept {
  constexpr const char* kNames[kNumParameters] = {"c",  "x0", "y0", "K1", "K2",
                                                  "K3", "P1", "P2", "B1", "B2"};
  return parameter >= 0 && parameter < kNumParameters ? kNames[parameter] : "?";
}

const char* CollinearityModel::MillimetreUnit(Parameter parameter) noexcept {
  constexpr const char* kUnits[kNumParameters] = {"mm",   "mm",   "mm",   "mm⁻²", "mm⁻⁴",
                                                  "mm⁻⁶", "mm⁻¹", "mm⁻¹", "1",    "1"};
  return parameter >= 0 && parameter < kNumParameters ? kUnits[parameter] : "?";
}

double CollinearityModel::MillimetreScale(Parameter parameter) noexcept {
  return std::pow(1e3, PowerOfLength(parameter));
}

const char* UndistortStatusName(UndistortStatus status) noexcept {
  static constexpr const char* kNames[] = {"converged", "not-converged", "outside-valid-region",
                                           "non-finite"};
  return EnumName<UndistortStatus::kNonFinite>(kNames, status, "unknown");
}

CollinearityModel::CollinearityModel() : parameters_{} { parameters_[kC] = 1.0; }

CollinearityModel::CollinearityModel(const ParameterVector& parameters) : parameters_(parameters) {
  for (int i = 0; i < kNumParameters; ++i) {
    if (!std::isfinite(parameters_[i])) {
      throw InvalidArgumentError(fmt::format("collinearity model parameter {}", kParameterNames[i]),
                                 "finite", fmt::format("{}", parameters_[i]));
    }
  }
  if (!(parameters_[kC] > 0.0)) {
    throw InvalidArgumentError("principal distance c_m", "> 0 m",
                               fmt::format("{}", parameters_[kC]));
  }
  if (!(1.0 + parameters_[kB1] > 0.0)) {
    throw InvalidArgumentError("affinity b1", "> -1 (1 + b1 is the x scale of the image axes)",
                               fmt::format("{}", parameters_[kB1]));
  }
}

CollinearityModel CollinearityModel::Ideal(double c_m, double x0_m, double y0_m) {
  ParameterVector parameters{};
  parameters[kC] = c_m;
  parameters[kX0] = x0_m;
  parameters[kY0] = y0_m;
  return CollinearityModel(parameters);
}

std::optional<Eigen::Vector2d> CollinearityModel::ImageFromCam(
    const Eigen::Vector3d& point_in_cam) const {
  Eigen::Vector2d point_in_image;
  if (!ImageFromCam(parameters_.data(), point_in_cam.data(), point_in_image.data())) {
    return std::nullopt;
  }
  return point_in_image;
}

RayResult CollinearityModel::CamFromImage(const Eigen::Vector2d& point_in_image,
                                          const UndistortOptions& options) const {
  const double* p = parameters_.data();
  RayResult result;
  if (!point_in_image.allFinite()) return result;  // status kNonFinite

  // The affinity is linear and triangular: invert it exactly.
  Eigen::Vector2d distorted;
  distorted.y() = point_in_image.y() - p[kY0];
  distorted.x() = (point_in_image.x() - p[kX0] - p[kB2] * distorted.y()) / (1.0 + p[kB1]);

  // Newton's method on distort(ideal) = distorted, started at the distorted point. Its quadratic
  // convergence reaches rounding level in a few steps even where the distortion is hundreds of
  // pixels, which the fixed-point iteration of OpenCV's undistortPoints does not. Each step is
  // halved until the residual decreases, so that an overshoot near a fold cannot run away.
  const double eps = std::numeric_limits<double>::epsilon();
  Eigen::Vector2d ideal = distorted;
  Eigen::Vector2d residual = Distorted(p, ideal) - distorted;
  int iteration = 0;
  while (iteration < options.max_iterations && residual.norm() > 0.0) {
    const Eigen::Matrix2d jacobian = DistortionJacobian(p, ideal.x(), ideal.y());
    if (!(jacobian.determinant() > 0.0)) break;
    Eigen::Vector2d step = jacobian.partialPivLu().solve(residual);
    if (!step.allFinite()) break;
    ++iteration;
    bool improved = false;
    for (int halving = 0; halving < 30; ++halving) {
      const Eigen::Vector2d candidate = ideal - step;
      const Eigen::Vector2d candidate_residual = Distorted(p, candidate) - distorted;
      if (candidate_residual.norm() < residual.norm()) {
        ideal = candidate;
        residual = candidate_residual;
        improved = true;
        break;
      }
      step *= 0.5;
    }
    // No step decreases the residual: it is at rounding level (or the iteration is stuck; the
    // acceptance test below tells which).
    if (!improved || step.norm() <= 4.0 * eps * (ideal.norm() + p[kC])) break;
  }

  result.iterations = iteration;
  result.residual_m = residual.norm();
  result.ray_in_cam = Eigen::Vector3d(ideal.x() / p[kC], ideal.y() / p[kC], 1.0);
  if (!ideal.allFinite() || !std::isfinite(result.residual_m)) {
    result.status = UndistortStatus::kNonFinite;
  } else if (!(DistortionJacobian(p, ideal.x(), ideal.y()).determinant() > 0.0)) {
    // Beyond the fold the mapping reverses orientation: a "solution" there is a second preimage,
    // not the ray the lens imaged.
    result.status = UndistortStatus::kOutsideValidRegion;
  } else if (result.residual_m > options.acceptance_rel * p[kC]) {
    result.status = UndistortStatus::kNotConverged;
  } else {
    result.status = UndistortStatus::kConverged;
  }
  return result;
}

}  // namespace rtcal::camera
