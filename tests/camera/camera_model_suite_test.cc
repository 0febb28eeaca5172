// The one suite every camera model passes: round trips, Jacobians, behind-camera points.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include <ceres/autodiff_cost_function.h>
#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/error.h"

#include "camera_cases.h"

namespace rtcal::camera {
namespace {

using testing::AllCameraCases;
using testing::CameraCase;
using testing::ModelFromMm;

// Round trips must close to 1e-10 of a pixel (digital) or of a millimetre (plate): the issue's
// bound, some thousand times the rounding of the coordinates involved.
constexpr double kRoundTripTolerance = 1e-10;
// Autodiff against Ridders' numeric differentiation (Richardson-extrapolated central
// differences), relative to the Jacobian column.
constexpr double kJacobianRelTolerance = 1e-6;

class CameraModelSuite : public ::testing::TestWithParam<CameraCase> {};

TEST_P(CameraModelSuite, ImageToRayToImageClosesOverTheWholeFormat) {
  const CameraCase& camera = GetParam();
  double worst = 0.0;
  for (const Eigen::Vector2d& measurement : camera.MeasurementGrid()) {
    const RayResult ray = camera.model.CamFromImage(camera.ImageFromMeasurement(measurement));
    ASSERT_TRUE(ray.ok()) << "at " << measurement.transpose() << ": "
                          << UndistortStatusName(ray.status);
    const std::optional<Eigen::Vector2d> back = camera.model.ImageFromCam(ray.ray_in_cam);
    ASSERT_TRUE(back.has_value());
    const double error = (camera.MeasurementFromImage(*back) - measurement).norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, kRoundTripTolerance) << "at " << measurement.transpose();
  }
  std::cout << "[ measured ] " << camera.name << ": image -> ray -> image max error " << worst
            << (camera.sensor ? " px" : " mm") << '\n';
}

TEST_P(CameraModelSuite, RayToImageToRayClosesOverTheWholeFormat) {
  const CameraCase& camera = GetParam();
  for (const Eigen::Vector2d& measurement : camera.MeasurementGrid(11, 7)) {
    // Rays through the ideal (undistorted) grid positions, at several depths.
    const Eigen::Vector2d ideal =
        camera.ImageFromMeasurement(measurement) - camera.model.principal_point_m();
    for (const double depth : {0.5, 3.0, 40.0}) {
      const Eigen::Vector3d point_in_cam =
          depth *
          Eigen::Vector3d(ideal.x() / camera.model.c_m(), ideal.y() / camera.model.c_m(), 1.0);
      const std::optional<Eigen::Vector2d> image = camera.model.ImageFromCam(point_in_cam);
      ASSERT_TRUE(image.has_value());
      const RayResult ray = camera.model.CamFromImage(*image);
      ASSERT_TRUE(ray.ok()) << UndistortStatusName(ray.status);
      // Normalised image coordinates, compared as an angle of about 1e-13 rad.
      EXPECT_LT((ray.ray_in_cam - point_in_cam / depth).norm(), 1e-13);
    }
  }
}

TEST_P(CameraModelSuite, PrincipalPointIsTheOpticalAxis) {
  const CameraCase& camera = GetParam();
  const RayResult ray = camera.model.CamFromImage(camera.model.principal_point_m());
  ASSERT_TRUE(ray.ok());
  EXPECT_LT((ray.ray_in_cam - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST_P(CameraModelSuite, PointsBehindOrInThePlaneOfTheCameraDoNotProject) {
  const CameraCase& camera = GetParam();
  for (const Eigen::Vector3d& point_in_cam :
       {Eigen::Vector3d(0.1, 0.2, -3.0), Eigen::Vector3d(0.0, 0.0, -1e-9),
        Eigen::Vector3d(1.0, 1.0, 0.0)}) {
    EXPECT_FALSE(camera.model.ImageFromCam(point_in_cam).has_value()) << point_in_cam.transpose();
    ceres::Jet<double, 3> point[3];
    for (int i = 0; i < 3; ++i) point[i] = ceres::Jet<double, 3>(point_in_cam[i], i);
    ceres::Jet<double, 3> params[CollinearityModel::kNumParameters];
    for (int i = 0; i < CollinearityModel::kNumParameters; ++i)
      params[i].a = camera.model.data()[i];
    ceres::Jet<double, 3> image[2];
    EXPECT_FALSE(CollinearityModel::ImageFromCam(params, point, image));
  }
}

// The projection as a Ceres functor, differentiated both ways by Ceres itself. The parameters
// enter scaled to their natural size at this principal distance (x0 in units of c, K1 in c⁻², …),
// so that the finite-difference steps, relative to each value or absolute for a zero, suit every
// parameter; K2 in m⁻⁴ next to x0 in m would otherwise get steps 1e12 apart in effect.
struct ScaledProjection {
  std::array<double, CollinearityModel::kNumParameters> scale;  // parameter = scale · scaled

  explicit ScaledProjection(double c_m) {
    scale = {c_m,     c_m, c_m, std::pow(c_m, -2), std::pow(c_m, -4), std::pow(c_m, -6), 1 / c_m,
             1 / c_m, 1.0, 1.0};
  }
  template <typename T>
  bool operator()(const T* scaled, const T* point_in_cam, T* point_in_image) const {
    T parameters[CollinearityModel::kNumParameters];
    for (int i = 0; i < CollinearityModel::kNumParameters; ++i) {
      parameters[i] = scaled[i] * T(scale[i]);
    }
    return CollinearityModel::ImageFromCam(parameters, point_in_cam, point_in_image);
  }
};

TEST_P(CameraModelSuite, AutodiffJacobiansAgreeWithNumericDifferentiation) {
  const CameraCase& camera = GetParam();
  constexpr int kN = CollinearityModel::kNumParameters;
  const ScaledProjection functor(camera.model.c_m());
  const auto autodiff = std::make_unique<ceres::AutoDiffCostFunction<ScaledProjection, 2, kN, 3>>(
      new ScaledProjection(functor));
  const auto numeric =
      std::make_unique<ceres::NumericDiffCostFunction<ScaledProjection, ceres::RIDDERS, 2, kN, 3>>(
          new ScaledProjection(functor));
  std::array<double, kN> scaled;
  for (int i = 0; i < kN; ++i) scaled[i] = camera.model.data()[i] / functor.scale[i];
  double worst = 0.0;
  for (const Eigen::Vector2d& measurement : camera.MeasurementGrid(5, 4)) {
    const RayResult ray = camera.model.CamFromImage(camera.ImageFromMeasurement(measurement));
    ASSERT_TRUE(ray.ok());
    const Eigen::Vector3d point_in_cam = 7.5 * ray.ray_in_cam;
    const double* blocks[2] = {scaled.data(), point_in_cam.data()};
    Eigen::Matrix<double, 2, kN, Eigen::RowMajor> j_params[2];
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> j_point[2];
    Eigen::Vector2d residuals[2];
    double* auto_jacobians[2] = {j_params[0].data(), j_point[0].data()};
    double* numeric_jacobians[2] = {j_params[1].data(), j_point[1].data()};
    ASSERT_TRUE(autodiff->Evaluate(blocks, residuals[0].data(), auto_jacobians));
    ASSERT_TRUE(numeric->Evaluate(blocks, residuals[1].data(), numeric_jacobians));
    EXPECT_LT((residuals[0] - residuals[1]).norm(), 1e-15);
    // Column by column, relative to the column's length; a column that is zero by construction
    // (e.g. d/dB2 on the x axis) is compared against a floor far below every other column.
    auto check = [&worst](const auto& a, const auto& n, const char* block) {
      const double floor = 1e-9 * a.norm();
      for (int col = 0; col < a.cols(); ++col) {
        const double scale = std::max(a.col(col).norm(), floor);
        const double rel = (a.col(col) - n.col(col)).norm() / scale;
        worst = std::max(worst, rel);
        EXPECT_LT(rel, kJacobianRelTolerance) << block << " column " << col;
      }
    };
    check(j_params[0], j_params[1], "parameters");
    check(j_point[0], j_point[1], "point");
  }
  std::cout << "[ measured ] " << camera.name << ": autodiff vs Ridders max relative deviation "
            << worst << '\n';
}

// The analytic projection Jacobian (what the bundle adjustment's cost functions use) against
// automatic differentiation of the templated projection, and the distortion Jacobian the ray
// inversion's Newton steps use against that of Distort.
TEST_P(CameraModelSuite, AnalyticJacobiansAgreeWithAutodiff) {
  const CameraCase& camera = GetParam();
  constexpr int kN = CollinearityModel::kNumParameters;
  using Jet = ceres::Jet<double, kN + 3>;
  for (const Eigen::Vector2d& measurement : camera.MeasurementGrid(5, 4)) {
    const RayResult ray = camera.model.CamFromImage(camera.ImageFromMeasurement(measurement));
    ASSERT_TRUE(ray.ok());
    const Eigen::Vector3d point_in_cam = 7.5 * ray.ray_in_cam;
    Jet parameters[kN];
    for (int i = 0; i < kN; ++i) parameters[i] = Jet(camera.model.data()[i], i);
    Jet point[3];
    for (int i = 0; i < 3; ++i) point[i] = Jet(point_in_cam[i], kN + i);
    Jet image[2];
    ASSERT_TRUE(CollinearityModel::ImageFromCam(parameters, point, image));
    Eigen::Vector2d analytic;
    Eigen::Matrix<double, 2, 3> image_from_cam;
    Eigen::Matrix<double, 2, kN> image_from_parameters;
    ASSERT_TRUE(CollinearityModel::ImageFromCamWithJacobian(
        camera.model.data(), point_in_cam, &analytic, &image_from_cam, &image_from_parameters));
    for (int row = 0; row < 2; ++row) {
      EXPECT_NEAR(analytic[row], image[row].a, 1e-15);
      const Eigen::Matrix<double, 1, kN + 3> autodiff = image[row].v.transpose();
      const double scale = autodiff.norm();
      EXPECT_LT((image_from_parameters.row(row) - autodiff.head<kN>()).norm(), 1e-12 * scale);
      EXPECT_LT((image_from_cam.row(row) - autodiff.tail<3>()).norm(), 1e-12 * scale);
    }
    const Eigen::Vector2d ideal = camera.model.c_m() * point_in_cam.head<2>() / point_in_cam.z();
    using Jet2 = ceres::Jet<double, 2>;
    Jet2 distorted[2];
    const auto& p = camera.model.parameters();
    Jet2 constants[kN];
    for (int i = 0; i < kN; ++i) constants[i] = Jet2(p[static_cast<std::size_t>(i)]);
    CollinearityModel::Distort(constants, Jet2(ideal.x(), 0), Jet2(ideal.y(), 1), &distorted[0],
                               &distorted[1]);
    const Eigen::Matrix2d jacobian =
        CollinearityModel::DistortionJacobian(camera.model.data(), ideal.x(), ideal.y());
    for (int row = 0; row < 2; ++row) {
      EXPECT_LT((jacobian.row(row) - distorted[row].v.transpose()).norm(), 1e-13);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cameras, CameraModelSuite, ::testing::ValuesIn(AllCameraCases()),
                         testing::CaseName);

TEST(CollinearityModel, ProjectionFollowsTheDocumentedConvention) {
  // A point right of and below the axis images right of and below the principal point (x right,
  // y down, c > 0: no sign flip in this frame).
  const CollinearityModel model = CollinearityModel::Ideal(0.165, 0.001, -0.002);
  const Eigen::Vector2d image = *model.ImageFromCam({1.0, 2.0, 10.0});
  EXPECT_NEAR(image.x(), 0.001 + 0.165 * 0.1, 1e-15);
  EXPECT_NEAR(image.y(), -0.002 + 0.165 * 0.2, 1e-15);
}

TEST(CollinearityModel, BarrelDistortionMovesPointsInwards) {
  const CollinearityModel barrel = ModelFromMm(20.0, 0, 0, -2.0e-4, 0, 0, 0, 0, 0, 0);
  const CollinearityModel ideal = CollinearityModel::Ideal(0.020);
  const Eigen::Vector3d point_in_cam(0.6, 0.4, 1.0);
  EXPECT_LT(barrel.ImageFromCam(point_in_cam)->norm(), ideal.ImageFromCam(point_in_cam)->norm());
}

TEST(CollinearityModel, ReportsPointsBeyondTheFoldInsteadOfARay) {
  // r(1 + K1 r²) peaks at r = 1/sqrt(−3 K1) ≈ 40.8 mm, at r_d ≈ 27.2 mm: farther out no ray maps
  // there, and Newton must say so rather than return a second preimage.
  const CollinearityModel barrel = ModelFromMm(20.0, 0, 0, -2.0e-4, 0, 0, 0, 0, 0, 0);
  const RayResult beyond = barrel.CamFromImage({0.030, 0.0});
  EXPECT_FALSE(beyond.ok());
  EXPECT_TRUE(beyond.status == UndistortStatus::kOutsideValidRegion ||
              beyond.status == UndistortStatus::kNotConverged)
      << UndistortStatusName(beyond.status);
  const RayResult inside = barrel.CamFromImage({0.020, 0.0});
  EXPECT_TRUE(inside.ok());
}

TEST(CollinearityModel, ReportsAnIterationLimitAndNonFiniteInput) {
  const CollinearityModel barrel = ModelFromMm(20.0, 0, 0, -2.0e-4, 0, 0, 0, 0, 0, 0);
  UndistortOptions one_step;
  one_step.max_iterations = 1;
  EXPECT_EQ(barrel.CamFromImage({0.018, 0.012}, one_step).status, UndistortStatus::kNotConverged);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(barrel.CamFromImage({nan, 0.0}).status, UndistortStatus::kNonFinite);
}

TEST(CollinearityModel, RejectsParametersOutsideTheirDomain) {
  CollinearityModel::ParameterVector p{};
  p[CollinearityModel::kC] = -0.165;
  EXPECT_THROW(CollinearityModel{p}, InvalidArgumentError);
  p[CollinearityModel::kC] = 0.165;
  p[CollinearityModel::kK2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CollinearityModel{p}, InvalidArgumentError);
  p[CollinearityModel::kK2] = 0.0;
  p[CollinearityModel::kB1] = -1.0;
  EXPECT_THROW(CollinearityModel{p}, InvalidArgumentError);
  try {
    CollinearityModel::Ideal(0.0);
    FAIL() << "c = 0 accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_STREQ(e.what(), "principal distance c_m must be > 0 m, got 0");
  }
}

TEST(DigitalSensor, MapsPixelCentresToTheMetricImageFrame) {
  const DigitalSensor sensor(8256, 5504, 4.35e-6, 4.35e-6);
  EXPECT_NEAR(sensor.width_m(), 8256 * 4.35e-6, 1e-15);
  // The array's centre is the image-frame origin; the top-left pixel centre is half a pixel in
  // from the corner.
  EXPECT_LT(sensor.ImageFromPixel(sensor.centre_px()).norm(), 1e-18);
  const Eigen::Vector2d corner = sensor.ImageFromPixel({-0.5, -0.5});
  EXPECT_NEAR(corner.x(), -0.5 * sensor.width_m(), 1e-15);
  EXPECT_NEAR(corner.y(), -0.5 * sensor.height_m(), 1e-15);
  const Eigen::Vector2d pixel(1234.25, 4321.75);
  EXPECT_LT((sensor.PixelFromImage(sensor.ImageFromPixel(pixel)) - pixel).norm(), 1e-11);
  EXPECT_THROW(DigitalSensor(0, 10, 1e-6, 1e-6), InvalidArgumentError);
  EXPECT_THROW(DigitalSensor(10, 10, -1e-6, 1e-6), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::camera
