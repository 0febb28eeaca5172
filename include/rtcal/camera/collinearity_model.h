#pragma once

/// \file
/// The collinearity camera model that photogrammetric self-calibration estimates: principal
/// distance, principal point, Brown–Conrady radial and decentring distortion, in-plane affinity and
/// shear. Frames, signs and units: rtcal/camera/conventions.h.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::camera {

/// Why `CollinearityModel::CamFromImage` did or did not find a ray.
enum class UndistortStatus {
  kConverged,           ///< The ray reproduces the image point to rounding.
  kNotConverged,        ///< The iteration limit was reached before the residual vanished.
  kOutsideValidRegion,  ///< The point lies where the distortion folds over (no unique ray).
  kNonFinite,           ///< The input or an intermediate value was not finite.
};

/// A stable lower-case name for `status` ("converged", "not-converged", …).
RTCAL_EXPORT const char* UndistortStatusName(UndistortStatus status) noexcept;

/// Iteration controls of `CollinearityModel::CamFromImage`.
struct UndistortOptions {
  /// Newton iterations at most; strong distortion near the corners needs about 5–10.
  int max_iterations = 50;
  /// A solution counts as converged when distorting it reproduces the distorted image point to
  /// within `acceptance_rel` × c. The iteration itself runs on to rounding level; this bound only
  /// separates a solution from garbage.
  double acceptance_rel = 1e-12;
};

/// The result of `CollinearityModel::CamFromImage`: a ray direction in the camera frame, or the
/// reason there is none. `ray_in_cam` is meaningful only when `ok()`.
struct RayResult {
  UndistortStatus status = UndistortStatus::kNonFinite;
  /// Direction (x_u / c, y_u / c, 1) in the camera frame (dimensionless, not normalised to unit
  /// length; z = 1 so that x and y are the normalised image coordinates).
  Eigen::Vector3d ray_in_cam = Eigen::Vector3d::Zero();
  int iterations = 0;       ///< Newton iterations used.
  double residual_m = 0.0;  ///< |distort(ideal) − distorted| at the end, image-frame metres.

  bool ok() const noexcept { return status == UndistortStatus::kConverged; }
};

/// The collinearity camera model with Brown–Conrady distortion and affinity.
///
/// ## Parameters (this order, everywhere: files list the same names, Ceres blocks use the indices)
/// | index | name | unit | meaning |
/// |---|---|---|---|
/// | 0 | c  | m    | principal distance, > 0 |
/// | 1 | x0 | m    | principal point, image frame x |
/// | 2 | y0 | m    | principal point, image frame y (downward) |
/// | 3 | K1 | m⁻²  | radial distortion |
/// | 4 | K2 | m⁻⁴  | radial distortion |
/// | 5 | K3 | m⁻⁶  | radial distortion |
/// | 6 | P1 | m⁻¹  | decentring distortion (Brown 1966 / Fraser 1997 form, see below) |
/// | 7 | P2 | m⁻¹  | decentring distortion |
/// | 8 | B1 | 1    | affinity: scale difference of image x against y |
/// | 9 | B2 | 1    | shear: non-orthogonality of the image axes |
///
/// ## Projection (camera frame → image frame)
/// For a point (X, Y, Z) in the camera frame with Z > 0:
///
///     x_u = c·X/Z,  y_u = c·Y/Z,  r² = x_u² + y_u²        ideal, relative to (x0, y0)
///     radial = K1·r² + K2·r⁴ + K3·r⁶
///     x_d = x_u·(1 + radial) + P1·(r² + 2·x_u²) + 2·P2·x_u·y_u   distorted
///     y_d = y_u·(1 + radial) + P2·(r² + 2·y_u²) + 2·P1·x_u·y_u
///     x   = x0 + (1 + B1)·x_d + B2·y_d                          image frame
///     y   = y0 + y_d
///
/// Signs: distortion is what the lens *adds* to the ideal image point (barrel distortion has
/// K1 < 0). The affinity acts on the distorted point, as the sensor or comparator axes do.
///
/// Correspondence with OpenCV's model (k1, k2, p1, p2, k3 on normalised coordinates): k1 = K1·c²,
/// k2 = K2·c⁴, k3 = K3·c⁶, and — note the swap — p1 = P2·c, p2 = P1·c; B1 becomes fx ≠ fy and B2
/// has no counterpart (rtcal/camera/opencv.h).
///
/// ## Inverse (image frame → ray)
/// The affinity is inverted in closed form, the distortion by Newton's method. The result says
/// whether it converged (`RayResult`); a point beyond the fold of a strong distortion polynomial,
/// where the mapping is not one-to-one, is reported as `kOutsideValidRegion`, never as a ray.
/// The projection itself evaluates the polynomial for any ray in front of the camera, also for
/// rays so oblique that they land beyond that fold; such image points have no valid inverse, so
/// keep observations inside the format the coefficients were calibrated over.
///
///     CollinearityModel model({0.024, 0, 0, -350.0, 0, 0, 0, 0, 0, 0});
///     std::optional<Eigen::Vector2d> xy = model.ImageFromCam({0.1, -0.2, 3.0});
///     RayResult ray = model.CamFromImage(*xy);        // ray.ok(), ray.ray_in_cam ∥ (0.1, -0.2, 3)
///
/// For Ceres, use the static templates on a raw 10-element parameter block:
///
///     template <typename T> bool operator()(const T* intrinsics, const T* point_in_cam,
///                                           T* residual) const {
///       T xy[2];
///       if (!CollinearityModel::ImageFromCam(intrinsics, point_in_cam, xy)) return false;
///       ...
class RTCAL_EXPORT CollinearityModel {
 public:
  /// Indices into the parameter block.
  enum Parameter : int { kC = 0, kX0, kY0, kK1, kK2, kK3, kP1, kP2, kB1, kB2 };
  static constexpr int kNumParameters = 10;
  using ParameterVector = std::array<double, kNumParameters>;
  /// The parameter's name as files and reports write it: "c", "x0", "y0", "K1", …, "B2".
  static const char* ParameterName(Parameter parameter) noexcept;
  /// The parameter's dimension as a power of length: c, x0, y0 1; K1, K2, K3 −2, −4, −6; P1, P2
  /// −1; B1, B2 0. With image-plane lengths in a unit of u metres (or multiplied by u), the
  /// parameter's value is multiplied by u^−power (by u^power).
  static constexpr int PowerOfLength(Parameter parameter) noexcept {
    constexpr int kPowers[kNumParameters] = {1, 1, 1, -2, -4, -6, -1, -1, 0, 0};
    return kPowers[parameter];
  }
  /// The parameter in the millimetre units camera files and calibration certificates give it:
  /// its unit ("mm", "mm⁻²", "mm⁻⁴", "mm⁻⁶", "mm⁻¹", "1"), and the factor taking the model's SI
  /// value into it (10^(3 · PowerOfLength)).
  static const char* MillimetreUnit(Parameter parameter) noexcept;
  static double MillimetreScale(Parameter parameter) noexcept;

  /// The normalised ideal camera: c = 1 m, no distortion. Mostly a placeholder to assign to.
  CollinearityModel();
  /// Takes the parameters in the documented order and units. Throws `InvalidArgumentError` when a
  /// value is not finite, c ≤ 0 or 1 + B1 ≤ 0.
  explicit CollinearityModel(const ParameterVector& parameters);

  /// A distortion-free camera with principal distance `c_m` and principal point (x0_m, y0_m).
  static CollinearityModel Ideal(double c_m, double x0_m = 0.0, double y0_m = 0.0);

  const ParameterVector& parameters() const noexcept { return parameters_; }
  /// The parameter block, for Ceres and the static templates.
  const double* data() const noexcept { return parameters_.data(); }
  double c_m() const noexcept { return parameters_[kC]; }
  Eigen::Vector2d principal_point_m() const { return {parameters_[kX0], parameters_[kY0]}; }
  /// Whether B1 = B2 = 0.
  bool HasAffinity() const noexcept { return parameters_[kB1] != 0.0 || parameters_[kB2] != 0.0; }

  /// Applies radial and decentring distortion to an ideal point relative to the principal point
  /// (image-frame metres): (x_u, y_u) → (x_d, y_d) as in the class comment.
  template <typename T>
  static void Distort(const T* parameters, const T& x_u, const T& y_u, T* x_d, T* y_d) {
    const T r2 = x_u * x_u + y_u * y_u;
    const T radial = r2 * (parameters[kK1] + r2 * (parameters[kK2] + r2 * parameters[kK3]));
    const T p1 = parameters[kP1];
    const T p2 = parameters[kP2];
    *x_d = x_u * (T(1) + radial) + p1 * (r2 + T(2) * x_u * x_u) + T(2) * p2 * x_u * y_u;
    *y_d = y_u * (T(1) + radial) + p2 * (r2 + T(2) * y_u * y_u) + T(2) * p1 * x_u * y_u;
  }

  /// Projects `point_in_cam` (camera frame, any length unit) to `point_in_image` (image-frame
  /// metres). Returns false, leaving the output untouched, when the point is not in front of the
  /// camera (Z ≤ 0). Works with `ceres::Jet` (only arithmetic and comparisons).
  template <typename T>
  static bool ImageFromCam(const T* parameters, const T* point_in_cam, T* point_in_image) {
    if (!(point_in_cam[2] > T(0))) return false;
    const T scale = parameters[kC] / point_in_cam[2];
    const T x_u = scale * point_in_cam[0];
    const T y_u = scale * point_in_cam[1];
    T x_d;
    T y_d;
    Distort(parameters, x_u, y_u, &x_d, &y_d);
    point_in_image[0] = parameters[kX0] + (T(1) + parameters[kB1]) * x_d + parameters[kB2] * y_d;
    point_in_image[1] = parameters[kY0] + y_d;
    return true;
  }

  /// ∂(x_d, y_d)/∂(x_u, y_u) of `Distort` at (x_u, y_u). Written out rather than taken from
  /// ceres::Jet so that the library does not depend on Ceres; the tests check it against
  /// automatic differentiation.
  static Eigen::Matrix2d DistortionJacobian(const double* parameters, double x_u, double y_u) {
    const double r2 = x_u * x_u + y_u * y_u;
    const double radial = r2 * (parameters[kK1] + r2 * (parameters[kK2] + r2 * parameters[kK3]));
    const double radial_slope =  // d radial / d r²
        parameters[kK1] + r2 * (2.0 * parameters[kK2] + 3.0 * r2 * parameters[kK3]);
    const double p1 = parameters[kP1];
    const double p2 = parameters[kP2];
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) =
        1.0 + radial + 2.0 * x_u * x_u * radial_slope + 6.0 * p1 * x_u + 2.0 * p2 * y_u;
    jacobian(0, 1) = 2.0 * x_u * y_u * radial_slope + 2.0 * p1 * y_u + 2.0 * p2 * x_u;
    jacobian(1, 0) = 2.0 * x_u * y_u * radial_slope + 2.0 * p2 * x_u + 2.0 * p1 * y_u;
    jacobian(1, 1) =
        1.0 + radial + 2.0 * y_u * y_u * radial_slope + 6.0 * p2 * y_u + 2.0 * p1 * x_u;
    return jacobian;
  }

  /// `ImageFromCam` with its first derivatives, for analytic Jacobians: where not null,
  /// `image_from_cam` = ∂point_in_image/∂point_in_cam and `image_from_parameters` =
  /// ∂point_in_image/∂parameters (this class's parameter order). Returns false, leaving the
  /// outputs untouched, when the point is not in front of the camera (Z ≤ 0).
  static bool ImageFromCamWithJacobian(
      const double* parameters, const Eigen::Vector3d& point_in_cam,
      Eigen::Vector2d* point_in_image, Eigen::Matrix<double, 2, 3>* image_from_cam,
      Eigen::Matrix<double, 2, kNumParameters>* image_from_parameters = nullptr) {
    if (!(point_in_cam.z() > 0.0)) return false;
    const double inverse_z = 1.0 / point_in_cam.z();
    const double c = parameters[kC];
    const double nx = point_in_cam.x() * inverse_z;  // normalised image coordinates
    const double ny = point_in_cam.y() * inverse_z;
    const double x_u = c * nx;
    const double y_u = c * ny;
    double x_d;
    double y_d;
    Distort(parameters, x_u, y_u, &x_d, &y_d);
    const double b1 = parameters[kB1];
    const double b2 = parameters[kB2];
    *point_in_image << parameters[kX0] + (1.0 + b1) * x_d + b2 * y_d, parameters[kY0] + y_d;
    if (image_from_cam == nullptr && image_from_parameters == nullptr) return true;

    Eigen::Matrix2d image_from_distorted;  // the affinity
    image_from_distorted << 1.0 + b1, b2, 0.0, 1.0;
    const Eigen::Matrix2d image_from_ideal =
        image_from_distorted * DistortionJacobian(parameters, x_u, y_u);
    if (image_from_cam != nullptr) {
      Eigen::Matrix<double, 2, 3> ideal_from_cam;
      ideal_from_cam << c * inverse_z, 0.0, -x_u * inverse_z, 0.0, c * inverse_z, -y_u * inverse_z;
      *image_from_cam = image_from_ideal * ideal_from_cam;
    }
    if (image_from_parameters != nullptr) {
      Eigen::Matrix<double, 2, kNumParameters>& d = *image_from_parameters;
      const double r2 = x_u * x_u + y_u * y_u;
      const double r4 = r2 * r2;
      d.col(kC) = image_from_ideal * Eigen::Vector2d(nx, ny);
      d.col(kX0) << 1.0, 0.0;
      d.col(kY0) << 0.0, 1.0;
      d.col(kK1) = image_from_distorted * Eigen::Vector2d(x_u * r2, y_u * r2);
      d.col(kK2) = image_from_distorted * Eigen::Vector2d(x_u * r4, y_u * r4);
      d.col(kK3) = image_from_distorted * Eigen::Vector2d(x_u * r4 * r2, y_u * r4 * r2);
      d.col(kP1) = image_from_distorted * Eigen::Vector2d(r2 + 2.0 * x_u * x_u, 2.0 * x_u * y_u);
      d.col(kP2) = image_from_distorted * Eigen::Vector2d(2.0 * x_u * y_u, r2 + 2.0 * y_u * y_u);
      d.col(kB1) << x_d, 0.0;
      d.col(kB2) << y_d, 0.0;
    }
    return true;
  }

  /// `ImageFromCam` for this model's parameters; empty when the point is not in front (Z ≤ 0).
  std::optional<Eigen::Vector2d> ImageFromCam(const Eigen::Vector3d& point_in_cam) const;

  /// The ray through `point_in_image` (image-frame metres), or why there is none.
  RayResult CamFromImage(const Eigen::Vector2d& point_in_image,
                         const UndistortOptions& options = {}) const;

 private:
  ParameterVector parameters_;
};

}  // namespace rtcal::camera
