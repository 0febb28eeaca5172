#pragma once

// The bundle adjustment's observation equations as Ceres cost functions with analytic Jacobians.
// Analytic rather than automatic differentiation because the image-point equation is evaluated
// once per observation and iteration and dominates the solve time of large networks; the tests
// check every Jacobian here against ceres::AutoDiffCostFunction of the same templated residual.
// Header-only so that those tests can include it.
//
// Residuals are whitened: (predicted − observed) / σ.

#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/geometry.h"

namespace rtcal::adjust::internal {

using Model = camera::CollinearityModel;

/// A Ceres Jacobian block (row-major) as an Eigen matrix.
template <int Rows, int Cols>
Eigen::Map<Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>>
JacobianBlock(double* data) {
  return Eigen::Map<
      Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>>(data);
}

/// The ambient layout of an image's parameter block: Eigen quaternion cam_from_world (x, y, z, w),
/// projection centre in the world (3) and, for a camera used by this image alone, its interior
/// parameters (10, CollinearityModel order).
constexpr int kPoseSize = 7;
constexpr int kPoseWithIntrinsicsSize = kPoseSize + Model::kNumParameters;

/// The image point equation and its analytic Jacobian on raw pointers; the two layouts share it.
class ImagePointEquation {
 public:
  ImagePointEquation(const Eigen::Vector2d& observed_m, double sigma_m)
      : observed_(observed_m), inverse_sigma_(1.0 / sigma_m) {}

  /// The same residual as a template, for automatic differentiation in the tests.
  template <typename T>
  static bool Residual(const T* pose, const T* intrinsics, const T* point,
                       const Eigen::Vector2d& observed, double inverse_sigma, T* residual) {
    const Eigen::Map<const Eigen::Quaternion<T>> cam_from_world(pose);
    const Eigen::Matrix<T, 3, 1> offset(point[0] - pose[4], point[1] - pose[5], point[2] - pose[6]);
    const Eigen::Matrix<T, 3, 1> in_cam = cam_from_world * offset;
    T xy[2];
    if (!Model::ImageFromCam(intrinsics, in_cam.data(), xy)) return false;
    residual[0] = (xy[0] - T(observed.x())) * T(inverse_sigma);
    residual[1] = (xy[1] - T(observed.y())) * T(inverse_sigma);
    return true;
  }

  /// Residuals and, where the pointers are not null, the row-major Jacobians: `d_pose` 2 × 7
  /// with row stride `pose_stride`, `d_intrinsics` 2 × 10 with row stride `intrinsics_stride`,
  /// `d_point` 2 × 3.
  bool Evaluate(const double* pose, const double* k, const double* point, double* residuals,
                double* d_pose, int pose_stride, double* d_intrinsics, int intrinsics_stride,
                double* d_point) const {
    using Stride = Eigen::OuterStride<>;
    const Eigen::Vector3d v(point[0] - pose[4], point[1] - pose[5], point[2] - pose[6]);
    const Eigen::Map<const Eigen::Quaterniond> cam_from_world(pose);
    const Eigen::Matrix3d rotation = cam_from_world.toRotationMatrix();
    const bool any_jacobian = d_pose != nullptr || d_intrinsics != nullptr || d_point != nullptr;
    Eigen::Vector2d image;
    Eigen::Matrix<double, 2, 3> image_from_cam;
    Eigen::Matrix<double, 2, Model::kNumParameters> image_from_intrinsics;
    if (!Model::ImageFromCamWithJacobian(k, rotation * v, &image,
                                         any_jacobian ? &image_from_cam : nullptr,
                                         d_intrinsics ? &image_from_intrinsics : nullptr)) {
      return false;
    }
    residuals[0] = (image.x() - observed_.x()) * inverse_sigma_;
    residuals[1] = (image.y() - observed_.y()) * inverse_sigma_;
    if (!any_jacobian) return true;
    image_from_cam *= inverse_sigma_;  // whitened
    const Eigen::Matrix<double, 2, 3> image_from_world = image_from_cam * rotation;

    if (d_pose != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, kPoseSize, Eigen::RowMajor>, 0, Stride> d(
          d_pose, Stride(pose_stride));
      // d(R v)/dq for a unit quaternion q = (u, w): R v = v + 2w (u × v) + 2 u × (u × v).
      const Eigen::Vector3d u(pose[0], pose[1], pose[2]);
      const double w = pose[3];
      Eigen::Matrix<double, 3, 4> rotated_from_q;
      rotated_from_q.leftCols<3>() =
          -2.0 * w * Skew(v) + 2.0 * (u.dot(v) * Eigen::Matrix3d::Identity() + u * v.transpose() -
                                      2.0 * v * u.transpose());
      rotated_from_q.col(3) = 2.0 * u.cross(v);
      d.leftCols<4>() = image_from_cam * rotated_from_q;
      d.rightCols<3>() = -image_from_world;
    }
    if (d_intrinsics != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, Model::kNumParameters, Eigen::RowMajor>, 0, Stride> d(
          d_intrinsics, Stride(intrinsics_stride));
      d = image_from_intrinsics * inverse_sigma_;
    }
    if (d_point != nullptr) JacobianBlock<2, 3>(d_point) = image_from_world;
    return true;
  }

  const Eigen::Vector2d& observed() const { return observed_; }
  double inverse_sigma() const { return inverse_sigma_; }

 private:
  Eigen::Vector2d observed_;
  double inverse_sigma_;
};

/// Image point. Parameter blocks: the image's pose (7) or pose with interior parameters (17, when
/// `kWithIntrinsics`), the interior parameters (10, only when not `kWithIntrinsics`), the object
/// point (3). One block per image keeps the reduced system as coarse as the camera model allows,
/// which is what Ceres' Schur elimination is fastest on.
template <bool kWithIntrinsics>
class ImagePointCostT final
    : public std::conditional_t<kWithIntrinsics,
                                ceres::SizedCostFunction<2, kPoseWithIntrinsicsSize, 3>,
                                ceres::SizedCostFunction<2, kPoseSize, Model::kNumParameters, 3>> {
 public:
  ImagePointCostT(const Eigen::Vector2d& observed_m, double sigma_m)
      : equation_(observed_m, sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const auto jacobian = [jacobians](int i) { return jacobians ? jacobians[i] : nullptr; };
    if constexpr (kWithIntrinsics) {
      double* d_image = jacobian(0);
      return equation_.Evaluate(parameters[0], parameters[0] + kPoseSize, parameters[1], residuals,
                                d_image, kPoseWithIntrinsicsSize,
                                d_image ? d_image + kPoseSize : nullptr, kPoseWithIntrinsicsSize,
                                jacobian(1));
    } else {
      return equation_.Evaluate(parameters[0], parameters[1], parameters[2], residuals, jacobian(0),
                                kPoseSize, jacobian(1), Model::kNumParameters, jacobian(2));
    }
  }

 private:
  ImagePointEquation equation_;
};

using ImagePointCost = ImagePointCostT<false>;
using ImagePointWithIntrinsicsCost = ImagePointCostT<true>;

/// One weighted coordinate of a control point: parameter block the point (3).
class ControlCoordinateCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  ControlCoordinateCost(int axis, double observed_m, double sigma_m)
      : axis_(axis), observed_(observed_m), inverse_sigma_(1.0 / sigma_m) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = (parameters[0][axis_] - observed_) * inverse_sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int i = 0; i < 3; ++i) jacobians[0][i] = i == axis_ ? inverse_sigma_ : 0.0;
    }
    return true;
  }

 private:
  int axis_;
  double observed_;
  double inverse_sigma_;
};

/// A distance between two points: parameter blocks point a (3), point b (3).
class DistanceCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  DistanceCost(double observed_m, double sigma_m)
      : observed_(observed_m), inverse_sigma_(1.0 / sigma_m) {}

  template <typename T>
  static bool Residual(const T* a, const T* b, double observed, double inverse_sigma, T* residual) {
    using std::sqrt;
    const T dx = a[0] - b[0];
    const T dy = a[1] - b[1];
    const T dz = a[2] - b[2];
    residual[0] = (sqrt(dx * dx + dy * dy + dz * dz) - T(observed)) * T(inverse_sigma);
    return true;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> a(parameters[0]);
    const Eigen::Map<const Eigen::Vector3d> b(parameters[1]);
    const Eigen::Vector3d difference = a - b;
    const double length = difference.norm();
    if (!(length > 0.0)) return false;
    residuals[0] = (length - observed_) * inverse_sigma_;
    if (jacobians == nullptr) return true;
    const Eigen::Vector3d direction = difference * (inverse_sigma_ / length);
    if (jacobians[0] != nullptr) JacobianBlock<1, 3>(jacobians[0]) = direction.transpose();
    if (jacobians[1] != nullptr) JacobianBlock<1, 3>(jacobians[1]) = -direction.transpose();
    return true;
  }

 private:
  double observed_;
  double inverse_sigma_;
};

/// A horizontal direction and a zenith angle from a theodolite: parameter blocks station point (3),
/// target point (3), circle orientation (1). See rtcal/adjust/network.h for the angles' sense.
class TheodoliteCost final : public ceres::SizedCostFunction<2, 3, 3, 1> {
 public:
  TheodoliteCost(double direction_rad, double zenith_rad, double sigma_direction_rad,
                 double sigma_zenith_rad)
      : direction_(direction_rad),
        zenith_(zenith_rad),
        inverse_sigma_direction_(1.0 / sigma_direction_rad),
        inverse_sigma_zenith_(1.0 / sigma_zenith_rad) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> station(parameters[0]);
    const Eigen::Map<const Eigen::Vector3d> target(parameters[1]);
    const double orientation = parameters[2][0];
    const Eigen::Vector3d d = target - station;
    const double horizontal = std::sqrt(d.x() * d.x() + d.y() * d.y());
    if (!(horizontal > 0.0)) return false;  // a plumb line has no azimuth
    const double azimuth = AzimuthElevationOf(d).x();
    const double zenith = std::atan2(horizontal, d.z());
    residuals[0] = WrappedAngle(azimuth - orientation - direction_) * inverse_sigma_direction_;
    residuals[1] = (zenith - zenith_) * inverse_sigma_zenith_;
    if (jacobians == nullptr) return true;
    // The zenith angle is π/2 − elevation.
    Eigen::Matrix<double, 2, 3> angles_from_target = AzimuthElevationJacobian(d);
    angles_from_target.row(1) = -angles_from_target.row(1);
    angles_from_target.row(0) *= inverse_sigma_direction_;
    angles_from_target.row(1) *= inverse_sigma_zenith_;
    if (jacobians[0] != nullptr) {
      JacobianBlock<2, 3>(jacobians[0]) = -angles_from_target;
    }
    if (jacobians[1] != nullptr) {
      JacobianBlock<2, 3>(jacobians[1]) = angles_from_target;
    }
    if (jacobians[2] != nullptr) {
      jacobians[2][0] = -inverse_sigma_direction_;
      jacobians[2][1] = 0.0;
    }
    return true;
  }

 private:
  double direction_;
  double zenith_;
  double inverse_sigma_direction_;
  double inverse_sigma_zenith_;
};

}  // namespace rtcal::adjust::internal
