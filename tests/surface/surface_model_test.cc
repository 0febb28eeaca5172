// The surface fits' analytic derivatives against automatic differentiation of the templated
// models (the private headers paraboloid_model.h and quadric_distance.h).

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "surface/paraboloid_model.h"
#include "surface/quadric_distance.h"

namespace rtcal::surface::internal {
namespace {

using Jet4 = ceres::Jet<double, 4>;

// Points about a 12 m, f = 4.8 m dish: near the surface, well off it, on the axis, and beyond
// the evolute (z > 2f near the axis), where the normal deviation falls back to axial/secant.
std::vector<Eigen::Vector3d> DishFramePoints(double f) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 200; ++k) {
    const double x = 6 * unit(rng), y = 6 * unit(rng);
    const double off = k % 4 == 0 ? 0.5 * unit(rng) : 0.01 * unit(rng);
    points.emplace_back(x, y, (x * x + y * y) / (4 * f) + off);
  }
  points.emplace_back(0, 0, 0.003);
  points.emplace_back(0.01, -0.02, 2.5 * f);
  points.emplace_back(0.3, 0.1, 3 * f);
  return points;
}

void ExpectMatches(const DeviationDerivatives& analytic, const Jet4& automatic, double tolerance) {
  EXPECT_NEAR(analytic.value, automatic.a, tolerance);
  EXPECT_NEAR(analytic.by_x, automatic.v[0], tolerance);
  EXPECT_NEAR(analytic.by_y, automatic.v[1], tolerance);
  EXPECT_NEAR(analytic.by_z, automatic.v[2], tolerance);
  EXPECT_NEAR(analytic.by_focal, automatic.v[3], tolerance);
}

TEST(ParaboloidModel, AnalyticDerivativesMatchAutomaticDifferentiation) {
  const double f = 4.8;
  int beyond_evolute = 0;
  for (const Eigen::Vector3d& p : DishFramePoints(f)) {
    SCOPED_TRACE(::testing::Message() << "point " << p.transpose());
    const auto d = DeviationInDish(Jet4(p.x(), 0), Jet4(p.y(), 1), Jet4(p.z(), 2), Jet4(f, 3));
    ExpectMatches(NormalDeviationDerivatives(p.x(), p.y(), p.z(), f), d.normal, 1e-12);
    ExpectMatches(AxialDeviationDerivatives(p.x(), p.y(), p.z(), f), d.axial, 1e-12);
    double s = 0;
    if (!SolveFootScale(p.x() * p.x() + p.y() * p.y(), p.z(), f, &s)) ++beyond_evolute;
  }
  EXPECT_EQ(beyond_evolute, 2) << "the fall-back branch must be exercised";
}

TEST(QuadricDistance, AnalyticDerivativeMatchesAutomaticDifferentiation) {
  using Jet10 = ceres::Jet<double, 10>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int k = 0; k < 100; ++k) {
    Eigen::Matrix<double, 10, 1> c;
    for (int i = 0; i < 10; ++i) c[i] = unit(rng);
    const Eigen::Vector3d p(2 * unit(rng), 2 * unit(rng), 2 * unit(rng));
    Jet10 jets[10];
    for (int i = 0; i < 10; ++i) jets[i] = Jet10(c[i], i);
    const Jet10 automatic = QuadricDistance(jets, p);
    Eigen::Matrix<double, 10, 1> analytic;
    const double value = QuadricDistanceWithDerivative(c, p, &analytic);
    const double scale = std::max(1.0, std::abs(automatic.a));
    EXPECT_NEAR(value, automatic.a, 1e-12 * scale);
    for (int i = 0; i < 10; ++i) {
      EXPECT_NEAR(analytic[i], automatic.v[i],
                  1e-10 * std::max(1.0, automatic.v.cwiseAbs().maxCoeff()))
          << "coefficient " << i;
    }
    EXPECT_EQ(QuadricDistanceWithDerivative(c, p, nullptr), value);
  }
}

}  // namespace
}  // namespace rtcal::surface::internal
