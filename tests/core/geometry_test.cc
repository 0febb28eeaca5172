#include "rtcal/core/geometry.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal {
namespace {

TEST(Centroid, IsTheMeanAndTheScatterIsAboutIt) {
  const std::vector<Eigen::Vector3d> points{{1, 0, 0}, {-1, 0, 0}, {0, 2, 0}, {0, -2, 0}};
  const Eigen::Vector3d shift(10, -20, 30);
  std::vector<Eigen::Vector3d> shifted;
  for (const Eigen::Vector3d& p : points) shifted.push_back(p + shift);
  EXPECT_LT((Centroid(shifted) - shift).norm(), 1e-14);
  // Σ (p − c)(p − c)ᵀ: 2 along x, 8 along y, nothing along z, wherever the points are.
  const Eigen::Matrix3d expected = Eigen::Vector3d(2, 8, 0).asDiagonal();
  EXPECT_LT((ScatterAboutCentroid(points) - expected).norm(), 1e-14);
  EXPECT_LT((ScatterAboutCentroid(shifted) - expected).norm(), 1e-12);
}

TEST(Skew, IsTheCrossProductMatrix) {
  const Eigen::Vector3d a(0.3, -1.7, 2.2);
  const Eigen::Vector3d b(-4.0, 0.5, 1.25);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_EQ((Skew(a) + Skew(a).transpose()).norm(), 0.0);
  using Jet = ceres::Jet<double, 1>;
  const Eigen::Matrix<Jet, 3, 1> a_jet(Jet(a.x(), 0), Jet(a.y()), Jet(a.z()));
  const Eigen::Matrix<Jet, 3, 1> product = Skew(a_jet) * b.cast<Jet>();
  // d(a × b)/da_x = e_x × b.
  const Eigen::Vector3d expected = Eigen::Vector3d::UnitX().cross(b);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(product[i].v[0], expected[i]);
}

TEST(NearestPointToRays, MeetsIntersectingRaysAndSplitsSkewOnes) {
  // Three rays through (1, 2, 3).
  const Eigen::Vector3d point(1.0, 2.0, 3.0);
  const std::vector<Eigen::Vector3d> origins = {{0, 0, 0}, {10, 0, 0}, {0, -5, 8}};
  std::vector<Eigen::Vector3d> directions;
  for (const Eigen::Vector3d& o : origins) directions.push_back((point - o).normalized());
  EXPECT_LT((NearestPointToRays(origins, directions) - point).norm(), 1e-13);
  // Two skew lines, the x axis and the line z = 2 along y: the midpoint of their common normal.
  const Eigen::Vector3d midpoint = NearestPointToRays(
      {{5, 0, 0}, {0, -3, 2}}, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()});
  EXPECT_LT((midpoint - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
}

TEST(NearestPointToRays, RefusesParallelAndTooFewRays) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  EXPECT_THROW(NearestPointToRays({{0, 0, 0}, {1, 0, 0}}, {up, up}), GeometryError);
  EXPECT_THROW(NearestPointToRays({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {up, -up, up}), GeometryError);
  EXPECT_THROW(NearestPointToRays({{0, 0, 0}}, {up}), GeometryError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(NearestPointToRays({{0, 0, 0}, {1, 0, 0}}, {up, {nan, 0, 1}}), GeometryError);
  EXPECT_THROW(NearestPointToRays({{0, 0, 0}, {1, 0, 0}}, {up}), InvalidArgumentError);
}

TEST(LargestAngleBetween, IsTheWidestPair) {
  EXPECT_EQ(LargestAngleBetween({Eigen::Vector3d::UnitX()}), 0.0);
  EXPECT_NEAR(LargestAngleBetween({Eigen::Vector3d::UnitX(), Eigen::Vector3d(1, 1, 0).normalized(),
                                   Eigen::Vector3d::UnitY()}),
              90.0 * kDegree, 1e-15);
  EXPECT_NEAR(LargestAngleBetween({Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()}), kPi,
              1e-15);
}

// Azimuth from north through east in (−π, π], elevation in [−π/2, π/2].
TEST(AzimuthElevation, KnownAnswersAtTheQuadrantBoundaries) {
  struct Case {
    Eigen::Vector3d direction;
    double azimuth_deg;
    double elevation_deg;
  };
  const Case cases[] = {
      {{0, 1, 0}, 0, 0},       // north
      {{2, 0, 0}, 90, 0},      // east, any length
      {{0, -1, 0}, 180, 0},    // south: +π, the closed end of the range
      {{-1, 0, 0}, -90, 0},    // west
      {{1, 1, 0}, 45, 0},      // north-east
      {{-1, -1, 0}, -135, 0},  // south-west
      {{1, -1, 0}, 135, 0},    // south-east
      {{-1, 1, std::sqrt(2.0)}, -45, 45},
      {{0, 1, -1}, 0, -45},  // below the horizon
      {{0, 0, 3}, 0, 90},    // zenith: no azimuth, reported as 0
      {{0, 0, -1}, 0, -90},  // nadir
  };
  for (const Case& c : cases) {
    const Eigen::Vector2d ae = AzimuthElevationOf(c.direction);
    EXPECT_NEAR(ae.x(), c.azimuth_deg * kDegree, 1e-15) << c.direction.transpose();
    EXPECT_NEAR(ae.y(), c.elevation_deg * kDegree, 1e-15) << c.direction.transpose();
  }
}

TEST(AzimuthElevation, RoundTripsAndDifferentiates) {
  std::mt19937 rng(3);
  std::normal_distribution<double> component(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d direction(component(rng), component(rng), component(rng));
    const Eigen::Vector2d ae = AzimuthElevationOf(direction);
    EXPECT_GT(ae.x(), -kPi);
    EXPECT_LE(ae.x(), kPi);
    EXPECT_LT((DirectionOfAzimuthElevation(ae) - direction.normalized()).norm(), 1e-14);
    // The Jacobian against central differences.
    const Eigen::Matrix<double, 2, 3> jacobian = AzimuthElevationJacobian(direction);
    const double h = 1e-6;
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[axis] = h;
      Eigen::Vector2d difference =
          AzimuthElevationOf(direction + step) - AzimuthElevationOf(direction - step);
      difference.x() = WrappedAngle(difference.x());
      EXPECT_LT((difference / (2 * h) - jacobian.col(axis)).norm(), 1e-7);
    }
  }
}

TEST(WrappedAngle, ReducesIntoTheHalfOpenCircle) {
  EXPECT_NEAR(WrappedAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(WrappedAngle(-7.0 * kPi / 2.0), kPi / 2.0, 1e-14);
  EXPECT_EQ(WrappedAngle(0.25), 0.25);
}

}  // namespace
}  // namespace rtcal
