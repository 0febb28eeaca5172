// The analytic Jacobians of the bundle adjustment's observation equations against automatic
// differentiation of the same residuals (or central differences where no template exists).

#include "adjust/cost_functions.h"

#include <random>

#include <gtest/gtest.h>

namespace rtcal::adjust::internal {
namespace {

struct AutoDiffImagePoint {
  Eigen::Vector2d observed;
  double inverse_sigma;
  template <typename T>
  bool operator()(const T* pose, const T* k, const T* x, T* r) const {
    return ImagePointEquation::Residual(pose, k, x, observed, inverse_sigma, r);
  }
};

struct AutoDiffImagePointWithIntrinsics {
  Eigen::Vector2d observed;
  double inverse_sigma;
  template <typename T>
  bool operator()(const T* image, const T* x, T* r) const {
    return ImagePointEquation::Residual(image, image + kPoseSize, x, observed, inverse_sigma, r);
  }
};

struct AutoDiffDistance {
  double observed;
  double inverse_sigma;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    return DistanceCost::Residual(a, b, observed, inverse_sigma, r);
  }
};

/// Evaluates `cost` at `parameters` and returns the residuals and row-major Jacobians.
std::pair<std::vector<double>, std::vector<std::vector<double>>> Evaluate(
    const ceres::CostFunction& cost, const std::vector<std::vector<double>>& parameters) {
  std::vector<const double*> blocks;
  for (const auto& p : parameters) blocks.push_back(p.data());
  std::vector<double> residuals(static_cast<std::size_t>(cost.num_residuals()));
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    jacobians.emplace_back(residuals.size() * parameters[i].size());
  }
  for (auto& j : jacobians) jacobian_pointers.push_back(j.data());
  EXPECT_TRUE(cost.Evaluate(blocks.data(), residuals.data(), jacobian_pointers.data()));
  return {residuals, jacobians};
}

void ExpectSameEvaluation(const ceres::CostFunction& analytic, const ceres::CostFunction& reference,
                          const std::vector<std::vector<double>>& parameters, double tolerance) {
  const auto [r_analytic, j_analytic] = Evaluate(analytic, parameters);
  const auto [r_reference, j_reference] = Evaluate(reference, parameters);
  for (std::size_t i = 0; i < r_analytic.size(); ++i) {
    EXPECT_NEAR(r_analytic[i], r_reference[i], 1e-12 * (1.0 + std::abs(r_reference[i])));
  }
  for (std::size_t b = 0; b < j_analytic.size(); ++b) {
    double scale = 0.0;
    for (const double v : j_reference[b]) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < j_analytic[b].size(); ++i) {
      EXPECT_NEAR(j_analytic[b][i], j_reference[b][i], tolerance * (scale + 1e-300))
          << "block " << b << " entry " << i;
    }
  }
}

TEST(ImagePointCost, AnalyticJacobianMatchesAutomaticDifferentiation) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Quaterniond q(uniform(random), uniform(random), uniform(random), uniform(random));
    q.normalize();
    const Eigen::Vector3d centre(uniform(random), uniform(random), uniform(random));
    // A point in front of the camera: along the camera's z axis, off-axis by up to ±30°.
    const Eigen::Vector3d in_cam(0.4 * uniform(random), 0.3 * uniform(random), 1.0);
    const Eigen::Vector3d point = centre + q.conjugate() * (5.0 * in_cam);
    const std::vector<double> intrinsics = {0.024 * (1.0 + 0.1 * uniform(random)),
                                            1e-4 * uniform(random),
                                            1e-4 * uniform(random),
                                            -200.0 * uniform(random),
                                            3e5 * uniform(random),
                                            -1e8 * uniform(random),
                                            2e-3 * uniform(random),
                                            2e-3 * uniform(random),
                                            1e-4 * uniform(random),
                                            1e-4 * uniform(random)};
    const Eigen::Vector2d observed(0.01 * uniform(random), 0.01 * uniform(random));
    const double sigma = 1e-6;
    const std::vector<double> pose = {q.x(),      q.y(),      q.z(),     q.w(),
                                      centre.x(), centre.y(), centre.z()};
    const std::vector<double> x = {point.x(), point.y(), point.z()};
    const ImagePointCost analytic(observed, sigma);
    const ceres::AutoDiffCostFunction<AutoDiffImagePoint, 2, 7, 10, 3> reference(
        new AutoDiffImagePoint{observed, 1.0 / sigma});
    ExpectSameEvaluation(analytic, reference, {pose, intrinsics, x}, 1e-10);
    // The layout with the interior parameters in the image's block.
    std::vector<double> image = pose;
    image.insert(image.end(), intrinsics.begin(), intrinsics.end());
    const ImagePointWithIntrinsicsCost folded(observed, sigma);
    const ceres::AutoDiffCostFunction<AutoDiffImagePointWithIntrinsics, 2, 17, 3> folded_reference(
        new AutoDiffImagePointWithIntrinsics{observed, 1.0 / sigma});
    ExpectSameEvaluation(folded, folded_reference, {image, x}, 1e-10);
  }
}

TEST(ImagePointCost, PointBehindTheCameraHasNoResidual) {
  const ImagePointCost cost({0.0, 0.0}, 1e-6);
  const std::vector<double> pose = {0, 0, 0, 1, 0, 0, 0}, x = {0, 0, -1};
  const std::vector<double> k = {0.024, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const double* blocks[] = {pose.data(), k.data(), x.data()};
  double residuals[2];
  EXPECT_FALSE(cost.Evaluate(blocks, residuals, nullptr));
}

TEST(DistanceCost, AnalyticJacobianMatchesAutomaticDifferentiation) {
  const DistanceCost analytic(30.48, 5e-4);
  const ceres::AutoDiffCostFunction<AutoDiffDistance, 1, 3, 3> reference(
      new AutoDiffDistance{30.48, 1.0 / 5e-4});
  ExpectSameEvaluation(analytic, reference, {{1.0, 2.0, 3.0}, {20.0, -15.0, 4.5}}, 1e-12);
}

struct TheodoliteByFormula {
  double direction, zenith, sd, sz;
  bool operator()(const double* station, const double* target, const double* orientation,
                  double* r) const {
    const double dx = target[0] - station[0];
    const double dy = target[1] - station[1];
    const double dz = target[2] - station[2];
    r[0] = WrappedAngle(std::atan2(dx, dy) - orientation[0] - direction) / sd;
    r[1] = (std::atan2(std::hypot(dx, dy), dz) - zenith) / sz;
    return true;
  }
};

TEST(TheodoliteCost, AnalyticJacobianMatchesCentralDifferences) {
  const double sd = 1.0 / 206265.0;
  const double sz = 2.0 / 206265.0;
  const TheodoliteCost analytic(0.3, 1.4, sd, sz);
  const ceres::NumericDiffCostFunction<TheodoliteByFormula, ceres::RIDDERS, 2, 3, 3, 1> reference(
      new TheodoliteByFormula{0.3, 1.4, sd, sz});
  ExpectSameEvaluation(analytic, reference, {{10.0, -4.0, 1.5}, {-30.0, 80.0, 12.0}, {0.25}}, 1e-8);
}

TEST(TheodoliteCost, DirectionResidualWrapsAroundTheCircle) {
  // Observed just below 2π, predicted just above 0: the residual is small, not ≈ 2π.
  const TheodoliteCost cost(2.0 * M_PI - 1e-5, M_PI / 2.0, 1e-5, 1e-5);
  const std::vector<double> station = {0, 0, 0}, target = {1e-5, 1.0, 0.0}, orientation = {0.0};
  const double* blocks[] = {station.data(), target.data(), orientation.data()};
  double residuals[2];
  ASSERT_TRUE(cost.Evaluate(blocks, residuals, nullptr));
  EXPECT_NEAR(residuals[0], 2.0, 1e-6);
}

}  // namespace
}  // namespace rtcal::adjust::internal
