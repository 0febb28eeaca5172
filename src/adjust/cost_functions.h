#pragma once

// The bundle adjustment's observation equations as Ceres cost functions with analytic Jacobians.
// Analytic rather than automatic differentiation because the image-point equation is evaluated
// once per observation and iteration and dominates the solve time of large networks; the tests
// check every Jacobian here against ceres::AutoDiffCostFunction of the same templated residual.
// Header-only so that those tests can include it.
//
// Residuals are whitened: (predicted − observed) / σ.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include "rtcal/camera/collinearity_model.h"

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

/// Image point. Parameter blocks: the image's pose (7) or pose with interior parameters (17, when
/// `kWithIntrinsics`), the interior parameters (10, only when not `kWithIntrinsics`), the object
/// point (3). One block per image keeps the reduced system as coarse as the camera model allows,
/// which is what Ceres' Schur elimination is fastest on.
template <bool kWithIntrinsics>
class ImagePointCostT;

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
    const Eigen::Vector3d p = rotation * v;
    if (!(p.z() > 0.0)) return false;

    const double inverse_z = 1.0 / p.z();
    const double c = k[Model::kC];
    const double nx = p.x() * inverse_z;
    const double ny = p.y() * inverse_z;
    const double xu = c * nx;
    const double yu = c * ny;
    const double r2 = xu * xu + yu * yu;
    const double k1 = k[Model::kK1];
    const double k2 = k[Model::kK2];
    const double k3 = k[Model::kK3];
    const double p1 = k[Model::kP1];
    const double p2 = k[Model::kP2];
    const double b1 = k[Model::kB1];
    const double b2 = k[Model::kB2];
    const double radial = r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = xu * (1.0 + radial) + p1 * (r2 + 2.0 * xu * xu) + 2.0 * p2 * xu * yu;
    const double yd = yu * (1.0 + radial) + p2 * (r2 + 2.0 * yu * yu) + 2.0 * p1 * xu * yu;
    residuals[0] = (k[Model::kX0] + (1.0 + b1) * xd + b2 * yd - observed_.x()) * inverse_sigma_;
    residuals[1] = (k[Model::kY0] + yd - observed_.y()) * inverse_sigma_;
    if (d_pose == nullptr && d_intrinsics == nullptr && d_point == nullptr) return true;

    // d(x, y)/d(x_d, y_d): the affinity, whitened.
    Eigen::Matrix2d affinity;
    affinity << (1.0 + b1) * inverse_sigma_, b2 * inverse_sigma_, 0.0, inverse_sigma_;
    // d(x_d, y_d)/d(x_u, y_u).
    const double radial_slope = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);  // d radial / d r²
    Eigen::Matrix2d distortion;
    distortion(0, 0) = 1.0 + radial + 2.0 * xu * xu * radial_slope + 6.0 * p1 * xu + 2.0 * p2 * yu;
    distortion(0, 1) = 2.0 * xu * yu * radial_slope + 2.0 * p1 * yu + 2.0 * p2 * xu;
    distortion(1, 0) = distortion(0, 1);
    distortion(1, 1) = 1.0 + radial + 2.0 * yu * yu * radial_slope + 6.0 * p2 * yu + 2.0 * p1 * xu;
    const Eigen::Matrix2d image_from_ideal = affinity * distortion;
    // d(x_u, y_u)/dp.
    Eigen::Matrix<double, 2, 3> ideal_from_cam;
    ideal_from_cam << c * inverse_z, 0.0, -xu * inverse_z, 0.0, c * inverse_z, -yu * inverse_z;
    const Eigen::Matrix<double, 2, 3> image_from_cam = image_from_ideal * ideal_from_cam;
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
      d.col(Model::kC) = image_from_ideal * Eigen::Vector2d(nx, ny);
      d.col(Model::kX0) << inverse_sigma_, 0.0;
      d.col(Model::kY0) << 0.0, inverse_sigma_;
      const double r4 = r2 * r2;
      d.col(Model::kK1) = affinity * Eigen::Vector2d(xu * r2, yu * r2);
      d.col(Model::kK2) = affinity * Eigen::Vector2d(xu * r4, yu * r4);
      d.col(Model::kK3) = affinity * Eigen::Vector2d(xu * r4 * r2, yu * r4 * r2);
      d.col(Model::kP1) = affinity * Eigen::Vector2d(r2 + 2.0 * xu * xu, 2.0 * xu * yu);
      d.col(Model::kP2) = affinity * Eigen::Vector2d(2.0 * xu * yu, r2 + 2.0 * yu * yu);
      d.col(Model::kB1) << xd * inverse_sigma_, 0.0;
      d.col(Model::kB2) << yd * inverse_sigma_, 0.0;
    }
    if (d_point != nullptr) JacobianBlock<2, 3>(d_point) = image_from_world;
    return true;
  }

  const Eigen::Vector2d& observed() const { return observed_; }
  double inverse_sigma() const { return inverse_sigma_; }

 private:
  static Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
    Eigen::Matrix3d s;
    s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    return s;
  }

  Eigen::Vector2d observed_;
  double inverse_sigma_;
};

/// Image point of an image whose camera is shared: blocks pose (7), interior parameters (10),
/// point (3).
template <>
class ImagePointCostT<false> final
    : public ceres::SizedCostFunction<2, kPoseSize, Model::kNumParameters, 3> {
 public:
  ImagePointCostT(const Eigen::Vector2d& observed_m, double sigma_m)
      : equation_(observed_m, sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const auto jacobian = [jacobians](int i) { return jacobians ? jacobians[i] : nullptr; };
    return equation_.Evaluate(parameters[0], parameters[1], parameters[2], residuals, jacobian(0),
                              kPoseSize, jacobian(1), Model::kNumParameters, jacobian(2));
  }

 private:
  ImagePointEquation equation_;
};

/// Image point of an image with a camera of its own: blocks pose and interior parameters (17),
/// point (3).
template <>
class ImagePointCostT<true> final : public ceres::SizedCostFunction<2, kPoseWithIntrinsicsSize, 3> {
 public:
  ImagePointCostT(const Eigen::Vector2d& observed_m, double sigma_m)
      : equation_(observed_m, sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double* d_image = jacobians ? jacobians[0] : nullptr;
    return equation_.Evaluate(parameters[0], parameters[0] + kPoseSize, parameters[1], residuals,
                              d_image, kPoseWithIntrinsicsSize,
                              d_image ? d_image + kPoseSize : nullptr, kPoseWithIntrinsicsSize,
                              jacobians ? jacobians[1] : nullptr);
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

/// The angle a − b wrapped into (−π, π].
inline double WrapAngle(double angle) { return std::remainder(angle, 2.0 * M_PI); }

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
    const double horizontal2 = d.x() * d.x() + d.y() * d.y();
    const double horizontal = std::sqrt(horizontal2);
    const double length2 = horizontal2 + d.z() * d.z();
    if (!(horizontal > 0.0)) return false;  // a plumb line has no azimuth
    const double azimuth = std::atan2(d.x(), d.y());
    const double zenith = std::atan2(horizontal, d.z());
    residuals[0] = WrapAngle(azimuth - orientation - direction_) * inverse_sigma_direction_;
    residuals[1] = (zenith - zenith_) * inverse_sigma_zenith_;
    if (jacobians == nullptr) return true;
    Eigen::Matrix<double, 2, 3> angles_from_target;
    angles_from_target.row(0) << d.y() / horizontal2, -d.x() / horizontal2, 0.0;
    angles_from_target.row(1) << d.z() * d.x() / (horizontal * length2),
        d.z() * d.y() / (horizontal * length2), -horizontal / length2;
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
