#include "rtcal/surface/quadric_fit.h"

#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/surface/paper_quadric.h"
#include "rtcal/surface/paraboloid.h"

#include "ockert_data.h"
#include "synthetic_dish.h"

namespace rtcal::surface {
namespace {

Quadric FromCoefficients(std::initializer_list<double> c) {
  Quadric q;
  int k = 0;
  for (double v : c) q.coefficients[k++] = v;
  return q;
}

TEST(ClassifyQuadric, KnowsEveryStandardForm) {
  struct Case {
    Quadric quadric;
    QuadricType type;
  };
  const Case cases[] = {
      {FromCoefficients({1, 2, 3, 0, 0, 0, 0, 0, 0, -1}), QuadricType::kEllipsoid},
      {FromCoefficients({1, 2, 3, 0, 0, 0, 0, 0, 0, 1}), QuadricType::kImaginaryEllipsoid},
      {FromCoefficients({1, 1, -1, 0, 0, 0, 0, 0, 0, -1}), QuadricType::kHyperboloidOneSheet},
      {FromCoefficients({1, 1, -1, 0, 0, 0, 0, 0, 0, 1}), QuadricType::kHyperboloidTwoSheets},
      {FromCoefficients({1, 1, -1, 0, 0, 0, 0, 0, 0, 0}), QuadricType::kCone},
      {FromCoefficients({1, 1, 0, 0, 0, 0, 0, 0, -1, 0}), QuadricType::kEllipticParaboloid},
      {FromCoefficients({1, -1, 0, 0, 0, 0, 0, 0, -1, 0}), QuadricType::kHyperbolicParaboloid},
      {FromCoefficients({1, 1, 0, 0, 0, 0, 0, 0, 0, -1}), QuadricType::kEllipticCylinder},
      {FromCoefficients({1, -1, 0, 0, 0, 0, 0, 0, 0, -1}), QuadricType::kHyperbolicCylinder},
      {FromCoefficients({1, 0, 0, 0, 0, 0, 0, 1, 0, 0}), QuadricType::kParabolicCylinder},
      {FromCoefficients({0, 0, 0, 0, 0, 0, 0, 0, 1, -1}), QuadricType::kDegenerate},
  };
  for (const Case& c : cases) {
    // Rotated and shifted: the type is a property of the surface, not of the frame.
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    Quadric moved;
    const Eigen::Matrix3d m = r * c.quadric.QuadraticForm() * r.transpose();
    const Eigen::Vector3d b = r * c.quadric.LinearPart();
    moved.coefficients << m(0, 0), m(1, 1), m(2, 2), 2 * m(0, 1), 2 * m(0, 2), 2 * m(1, 2), b.x(),
        b.y(), b.z(), c.quadric.Constant();
    moved = moved.InFrame(Eigen::Vector3d(0.3, -0.4, 0.2), 1.0);
    const QuadricClassification result = ClassifyQuadric(moved);
    EXPECT_EQ(result.type, c.type)
        << QuadricTypeName(c.type) << " classified as " << QuadricTypeName(result.type);
    EXPECT_FALSE(result.Ambiguous()) << QuadricTypeName(c.type);
  }
}

TEST(FitQuadric, RecoversARotatedShiftedEllipsoid) {
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0, 1e-4);
  std::uniform_real_distribution<double> unit(-1, 1);
  const Eigen::Vector3d semi_axes(2.0, 1.5, 1.0);
  const Eigen::Vector3d centre(10, -5, 3);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix();
  MeasuredPoints points;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    // Point on the ellipsoid: scale the unit-sphere direction by the semi-axes.
    const Eigen::Vector3d local = semi_axes.cwiseProduct(direction);
    const Eigen::Vector3d normal =
        local.cwiseQuotient(semi_axes.cwiseProduct(semi_axes)).normalized();
    points.push_back(
        {std::to_string(i), centre + rotation * (local + noise(rng) * normal), std::nullopt});
  }
  const QuadricFit fit = FitQuadric(points);
  EXPECT_EQ(fit.classification.type, QuadricType::kEllipsoid);
  EXPECT_FALSE(fit.classification.Ambiguous());
  ASSERT_TRUE(fit.classification.centre.has_value());
  EXPECT_LT((*fit.classification.centre - centre).norm(), 1e-4);
  EXPECT_NEAR(fit.sigma0_m, 1e-4, 0.2e-4);
  EXPECT_TRUE(fit.blunders.size() <= 2u);
  // Eigenvalues ∝ 1/a²: ratios of the recovered ones match the semi-axes.
  const Eigen::Vector3d l = fit.classification.eigenvalues.cwiseAbs();
  std::vector<double> sorted(l.data(), l.data() + 3);
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(sorted[2] / sorted[0], 4.0, 0.01);         // (2/1)²
  EXPECT_NEAR(sorted[1] / sorted[0], 16.0 / 9.0, 0.01);  // (2/1.5)²
}

// A dish in its own vertex frame passes through the origin: J = 0. The paper's normalisation
// (J = 1) cannot represent it; the normalised fit can.
TEST(FitQuadric, HandlesASurfaceThroughTheOriginWhereThePapersFitFails) {
  std::mt19937 rng(5);
  testing::DishScenario s;
  s.vertex_m = Eigen::Vector3d::Zero();
  s.noise_m = 1e-5;
  const MeasuredPoints points = testing::MakeDish(s, rng);
  const QuadricFit fit = FitQuadric(points);
  EXPECT_NEAR(fit.sigma0_m, s.noise_m, 0.3 * s.noise_m);
  // J vanishes to within the vertex's noise-level uncertainty (J ≈ −I · δz).
  EXPECT_LT(std::abs(fit.quadric.Constant()),
            10 * s.noise_m * std::abs(fit.quadric.coefficients[8]));
  // A paraboloid: the axial eigenvalue is zero within its error, so paraboloid is among the
  // consistent types, and the two lateral eigenvalues are equal (surface of revolution).
  const auto& types = fit.classification.consistent_types;
  EXPECT_NE(std::find(types.begin(), types.end(), QuadricType::kEllipticParaboloid), types.end());
  EXPECT_NEAR(fit.classification.eigenvalues[0] / fit.classification.eigenvalues[1], 1.0, 1e-3);

  std::vector<Eigen::Vector3d> xyz;
  for (const auto& p : points) xyz.push_back(p.position_m);
  // J = 1 forces a surface at unit algebraic distance from the origin, which is on the dish:
  // the published method gives a fit whose residuals are of order 1 instead of ≈ 0.
  const PaperQuadricFit paper = FitQuadricPaper(xyz);
  EXPECT_GT(paper.residuals.cwiseAbs().maxCoeff(), 0.1);
}

// The paper's finding: too little of the paraboloid exists for the best-fit quadric to fix its
// axes — the shape alone cannot tell a paraboloid from other quadrics.
TEST(FitQuadric, OckertDishShapeDoesNotDecideTheQuadric) {
  const MeasuredPoints points = testing::OckertTable2FullScale();
  const QuadricFit fit = FitQuadric(points);
  EXPECT_TRUE(fit.classification.Ambiguous());
  const auto& types = fit.classification.consistent_types;
  EXPECT_NE(std::find(types.begin(), types.end(), QuadricType::kEllipticParaboloid), types.end());
  // The same blunders as the paraboloid-constrained fit finds.
  const ParaboloidFit paraboloid = FitParaboloid(points);
  EXPECT_EQ(std::set<std::string>(fit.blunders.begin(), fit.blunders.end()),
            std::set<std::string>(paraboloid.blunders.begin(), paraboloid.blunders.end()));
}

// The algebraic fit sums the monomials' moments about a provisional origin and moves them to the
// centroid afterwards: a dish given in coordinates half a million metres from the origin (a
// projected grid) fits as it does near the origin, and any number of threads gives the same bits.
TEST(FitQuadric, AlgebraicFitIsTranslationInvariantAndThreadIndependent) {
  std::mt19937 rng(3);
  testing::DishScenario s;
  s.points = 10000;
  const MeasuredPoints near = testing::MakeDish(s, rng);
  MeasuredPoints far = near;
  const Eigen::Vector3d offset(512345.6, 4.2e6, 310.0);
  for (MeasuredPoint& p : far) p.position_m += offset;
  QuadricFitOptions options;
  options.geometric_refinement = false;
  options.num_threads = 1;
  const QuadricFit a = FitQuadric(near, options);
  const QuadricFit b = FitQuadric(far, options);
  EXPECT_NEAR(b.sigma0_m, a.sigma0_m, 1e-6 * a.sigma0_m);
  for (std::size_t i = 0; i < near.size(); ++i) {
    ASSERT_NEAR(b.distances_m[i], a.distances_m[i], 1e-8) << i;
  }
  // The algebraic distances are those of a good fit: about the 0.5 mm noise.
  EXPECT_NEAR(a.sigma0_m, 0.5e-3, 0.1e-3);
  options.num_threads = 2;
  const QuadricFit c = FitQuadric(near, options);
  EXPECT_EQ(c.quadric.coefficients, a.quadric.coefficients);
  EXPECT_EQ(c.distances_m, a.distances_m);
}

TEST(FitQuadric, GeometricFitDoesNotDependOnTheNumberOfThreads) {
  std::mt19937 rng(4);
  testing::DishScenario s;
  s.points = 12000;
  s.blunders = 20;
  const MeasuredPoints points = testing::MakeDish(s, rng);
  QuadricFitOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const QuadricFit a = FitQuadric(points, one);
  const QuadricFit b = FitQuadric(points, two);
  EXPECT_EQ(a.quadric.coefficients, b.quadric.coefficients);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.blunders, b.blunders);
  EXPECT_EQ(a.test_values, b.test_values);
  EXPECT_GE(a.blunders.size(), 20u);
}

TEST(FitQuadric, DegenerateInputIsAGeometryError) {
  MeasuredPoints few(9);
  EXPECT_THROW(FitQuadric(few), GeometryError);
  MeasuredPoints plane;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      plane.push_back({std::to_string(i * 6 + j), {i * 1.0, j * 1.0, 2.0}, std::nullopt});
  EXPECT_THROW(FitQuadric(plane), GeometryError);
}

}  // namespace
}  // namespace rtcal::surface
