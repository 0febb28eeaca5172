// Monte Carlo check of the resection's covariance: the scatter of the resected rotation and
// centre over seeded trials against the covariance Resect predicts — in particular that the
// rotation block is in radians of rotation (not Ceres' half-angle quaternion tangent).

#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rtcal/core/statistics.h"
#include "rtcal/orient/resection.h"

namespace rtcal::orient {
namespace {

TEST(ResectionMonteCarlo, RotationAndCentreScatterMatchesCovariance) {
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const camera::CollinearityModel camera = camera::CollinearityModel::Ideal(0.024);
  const Eigen::Matrix3d cam_from_world =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).matrix();
  const Eigen::Vector3d centre(10.0, 20.0, 5.0);
  std::vector<Eigen::Vector3d> control;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d ray((uniform(engine) - 0.5) * 0.8, (uniform(engine) - 0.5) * 0.6, 1.0);
    control.push_back(centre + (300.0 + 900.0 * uniform(engine)) *
                                   (cam_from_world.transpose() * ray.normalized()));
  }
  constexpr int kTrials = 300;
  constexpr double kSigma_m = 1e-6;
  Eigen::Matrix<double, 6, 1> normalised_square_sum = Eigen::Matrix<double, 6, 1>::Zero();
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<ResectionPoint> points;
    for (const Eigen::Vector3d& p : control) {
      ResectionPoint r;
      r.point_in_world = p;
      r.image.point_in_image_m = *camera.ImageFromCam(cam_from_world * (p - centre)) +
                                 kSigma_m * Eigen::Vector2d(gaussian(engine), gaussian(engine));
      r.image.sigma_m = kSigma_m;
      points.push_back(r);
    }
    const ResectionResult result = Resect(camera, points);
    // The error as the header defines it: R̂ = exp([δ]×)·R.
    const Eigen::AngleAxisd error(result.cam_from_world.rotation.toRotationMatrix() *
                                  cam_from_world.transpose());
    Eigen::Matrix<double, 6, 1> e;
    e << error.angle() * error.axis(), result.centre_in_world - centre;
    normalised_square_sum += e.cwiseAbs2().cwiseQuotient(result.covariance.diagonal());
  }
  // Each parameter's mean normalised square against its χ² interval (two-sided 0.1 % each).
  const double low = ChiSquareQuantile(0.0005, kTrials) / kTrials;
  const double high = ChiSquareQuantile(0.9995, kTrials) / kTrials;
  for (int k = 0; k < 6; ++k) {
    const double mean = normalised_square_sum[k] / kTrials;
    EXPECT_GT(mean, low) << "parameter " << k;
    EXPECT_LT(mean, high) << "parameter " << k;
  }
}

}  // namespace
}  // namespace rtcal::orient
