// The 1959 computation held against the paper's printed numbers (Ockert 1959, Tables II, III,
// equations 5–17). Printed values appear here as the paper printed them; every value compared
// with them is computed by rtcal.

#include "rtcal/surface/paper_quadric.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/surface/paraboloid.h"

#include "ockert_data.h"

namespace rtcal::surface {
namespace {

// A printed number and the unit of its last digit.
struct Printed {
  int row;
  int column;
  double value;
  double last_digit;
};

// The unknowns' order in Table III: A B C D E F G H I J.
constexpr int A = 0, B = 1, C = 2, D = 3, E = 4, F = 5, G = 6, H = 7, I = 8, J = 9;

double PrintedEntry(const PaperNormalEquations& n, int row, int column) {
  return n.augmented(row, column) * PaperNormalEquations::PrintedScale(row, column);
}

TEST(PaperQuadric, TableIIIEntriesWithoutZReproduceToThePrintedDigits) {
  const PaperQuadricFit fit = FitQuadricPaper(testing::OckertTable2ModelMm());
  // Every entry of Table III that involves no z: the transcription errors of Table II are all in z.
  const Printed printed[] = {
      {A, A, 136206.77, 0.01},  {A, B, 111992.10, 0.01},  {A, D, 117583.13, 0.01},
      {A, G, 586872.14, 0.01},  {A, H, 527594.00, 0.01},  {A, J, 2633.892, 0.001},
      {B, B, 136553.20, 0.01},  {B, D, 117742.80, 0.01},  {B, G, 527836.50, 0.01},
      {B, H, 587650.57, 0.01},  {B, J, 2635.171, 0.001},  {D, D, 111992.10, 0.01},
      {D, G, 527594.00, 0.01},  {D, H, 527836.50, 0.01},  {D, J, 2485.648, 0.001},
      {G, G, 2633892.16, 0.01}, {G, H, 2485647.63, 0.01}, {G, J, 12412.15, 0.01},
      {H, H, 2635170.73, 0.01}, {H, J, 12412.90, 0.01},   {J, J, 62.00, 0.01}};
  for (const Printed& p : printed) {
    // The IBM 650 truncated as often as it rounded: agreement within one unit of the last digit.
    EXPECT_NEAR(PrintedEntry(fit.normal_equations, p.row, p.column), p.value, p.last_digit)
        << "Table III row "
        << "ABCDEFGHIJ"[p.row] << " column "
        << "ABCDEFGHIJ"[p.column];
  }
  // The Gauss–Doolittle forward solution: the reduced B row starts 44470.920 in Table III.
  EXPECT_NEAR(fit.normal_equations.reduced(B, B) * PaperNormalEquations::PrintedScale(B, B),
              44470.920, 0.01);
}

// Table II as printed has z errors (the paper formed Table III from the original values). The
// paraboloid fit's data snooping finds them; moving each flagged point onto the fitted surface
// must then account for nearly all of the difference in the z columns of Table III's first row.
TEST(PaperQuadric, FlaggedPointsAccountForTheZColumnDifferences) {
  const MeasuredPoints full_scale = testing::OckertTable2FullScale();
  const ParaboloidFit paraboloid = FitParaboloid(full_scale);
  ASSERT_FALSE(paraboloid.blunders.empty());
  const std::set<std::string> flagged(paraboloid.blunders.begin(), paraboloid.blunders.end());

  std::vector<Eigen::Vector3d> as_printed = testing::OckertTable2ModelMm();
  std::vector<Eigen::Vector3d> corrected = as_printed;
  for (size_t i = 0; i < full_scale.size(); ++i) {
    if (!flagged.count(full_scale[i].id)) continue;
    // Back from full-scale right-handed metres to model mm in the left-handed machine frame.
    const Eigen::Vector3d on_surface =
        full_scale[i].position_m -
        paraboloid.points[i].deviation.axial_m * paraboloid.paraboloid.Axis();
    corrected[i] = Eigen::Vector3d(on_surface.x(), -on_surface.y(), on_surface.z()) / 0.06;
    // The blunders are gross: about 9 mm at model scale (173.xx printed as 182.xx).
    EXPECT_GT(as_printed[i].z() - corrected[i].z(), 8.0) << full_scale[i].id;
  }
  const PaperQuadricFit printed_fit = FitQuadricPaper(as_printed);
  const PaperQuadricFit corrected_fit = FitQuadricPaper(corrected);
  const Printed z_columns[] = {{A, C, 86269.505, 0.001},
                               {A, E, 106472.02, 0.01},
                               {A, F, 95328.29, 0.01},
                               {A, I, 475905.28, 0.01}};
  for (const Printed& p : z_columns) {
    const double before =
        std::abs(PrintedEntry(printed_fit.normal_equations, p.row, p.column) - p.value);
    const double after =
        std::abs(PrintedEntry(corrected_fit.normal_equations, p.row, p.column) - p.value);
    RecordProperty(std::string("column_") + "ABCDEFGHIJ"[p.column],
                   std::to_string(before) + " -> " + std::to_string(after));
    // What remains is the flagged points' own surface error (tens of mm at full scale), far
    // below the 540 mm blunders.
    EXPECT_LT(after, 0.05 * before) << "column "
                                    << "ABCDEFGHIJ"[p.column] << ": " << before << " -> " << after;
  }
}

Quadric PublishedEquation5() {
  // Equation 5 as printed (× 10⁶), constant term 1 000 000.
  Quadric q;
  q.coefficients << 7.135058, 7.199703, -.366048, .144419, .086025, -.057182, -2901.83, -2905.015,
      -2448.98, 1e6;
  return q;
}

TEST(PaperStandardPosition, TranslationsOfEquation6) {
  const PaperStandardPosition s = StandardPositionPaper(PublishedEquation5());
  // X = x − 203.35, Y = y − 201.74, Z = z + 3345.16 (model mm).
  EXPECT_NEAR(s.translation.x(), 203.35, 0.01);
  EXPECT_NEAR(s.translation.y(), 201.74, 0.01);
  EXPECT_NEAR(s.translation.z(), -3345.16, 0.01);
}

TEST(PaperStandardPosition, ConstantTermKWithinTheRoundingOfTheCoefficients) {
  const Quadric published = PublishedEquation5();
  const double k = StandardPositionPaper(published).constant_k;
  // The OCR of the seed reads "45080353": the paper's 4508035.3 with its decimal point lost. The
  // published coefficients carry 6–7 figures; the bound is what their rounding alone allows.
  const double half_unit[] = {5e-7, 5e-7, 5e-7, 5e-7, 5e-7, 5e-7, 5e-3, 5e-4, 5e-3, 0};
  double bound = 0;
  for (int c = 0; c < 10; ++c) {
    if (half_unit[c] == 0) continue;
    Quadric moved = published;
    moved.coefficients[c] += half_unit[c];
    bound += std::abs(StandardPositionPaper(moved).constant_k - k);
  }
  EXPECT_NEAR(k, 4508035.3, bound + 0.05);
  EXPECT_GT(bound, 0.0);
}

TEST(PaperStandardPosition, CharacteristicEquationAndItsRoots) {
  const PaperStandardPosition s = StandardPositionPaper(PublishedEquation5());
  // Equation 12: λ³ − 13.968713 λ² + 46.115206 λ + 18.821417 = 0.
  const Eigen::Vector3d printed_cubic(-13.968713, 46.115206, 18.821417);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.characteristic_polynomial[k], printed_cubic[k], 1e-6);

  // The roots of the printed cubic are the printed λ1, λ2, λ3 to the last digit.
  const Eigen::Vector3d printed_roots(7.0886242, 7.2464946, -0.3664058);
  const Eigen::Vector3d roots = CharacteristicCubicRoots(printed_cubic);  // ascending
  EXPECT_NEAR(roots[1], printed_roots[0], 1e-7);
  EXPECT_NEAR(roots[2], printed_roots[1], 1e-7);
  EXPECT_NEAR(roots[0], printed_roots[2], 1e-7);

  // From the coefficients themselves, the near-double roots λ1, λ2 move by δc/|f'(λ)| with the
  // half-unit rounding δc of the printed cubic's constant term.
  for (int k = 0; k < 3; ++k) {
    const double l = printed_roots[k];
    const double slope = (3 * l + 2 * printed_cubic[0]) * l + printed_cubic[1];
    EXPECT_NEAR(s.eigenvalues[k], l, 0.5e-6 / std::abs(slope) + 1e-7) << "λ" << k + 1;
  }
}

TEST(PaperStandardPosition, MatrixPAndTheReflectionCheck) {
  const PaperStandardPosition s = StandardPositionPaper(PublishedEquation5());
  Eigen::Matrix3d printed;
  printed << .8392083, .5437830, -.0057707,  //
      -.5437662, .8392259, .0038338,         //
      .0069223, -.0000749, .9999760;
  // The printed P is itself orthonormal only to a few 1e-6 (hand-solved eigenvectors of a nearly
  // repeated root): no rotation can agree with it more closely than that.
  const double printed_non_orthogonality =
      (printed.transpose() * printed - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  EXPECT_LT(printed_non_orthogonality, 1e-5);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(s.p(r, c), printed(r, c), std::max(1e-7, printed_non_orthogonality))
          << "P(" << r + 1 << "," << c + 1 << ")";
    }
  }
  EXPECT_NEAR(s.determinant, 1.0, 1e-12);  // "|P| = +1.000000 … no reflection"
  EXPECT_FALSE(s.reflection_corrected);
}

// The paper completes the square on each axis alone. The quadric's true centre solves the full
// system 2 M c = −b; on this dish M is nearly singular along the axis (λ3 ≈ −0.37 against 7.1),
// so the small xz and yz cross terms move the centre by many millimetres.
TEST(PaperStandardPosition, ModernCentreDiffersThroughTheCrossTerms) {
  const Quadric published = PublishedEquation5();
  const Eigen::Vector3d per_axis = StandardPositionPaper(published).translation;
  const std::optional<Eigen::Vector3d> exact = published.Centre();
  ASSERT_TRUE(exact.has_value());
  const double difference = (*exact - per_axis).norm();
  RecordProperty("centre_difference_model_mm", std::to_string(difference));
  EXPECT_GT(difference, 10.0);  // model mm: ≈ 0.6 m on the dish

  Quadric no_cross = published;
  no_cross.coefficients.segment<3>(3).setZero();  // D = E = F = 0
  EXPECT_LT((*no_cross.Centre() - StandardPositionPaper(no_cross).translation).norm(), 1e-9);

  // The xz and yz terms, acting through the nearly singular axial direction, make most of the
  // difference; the xy term alone moves the centre by about a tenth of it.
  Quadric only_xy = published;
  only_xy.coefficients[E] = only_xy.coefficients[F] = 0;  // keep D (xy), drop xz and yz
  EXPECT_LT((*only_xy.Centre() - StandardPositionPaper(only_xy).translation).norm(),
            0.15 * difference);
}

TEST(PaperQuadric, DegenerateInputIsAGeometryError) {
  EXPECT_THROW(FitQuadricPaper({{1, 2, 3}, {4, 5, 6}}), GeometryError);
  std::vector<Eigen::Vector3d> plane;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) plane.emplace_back(i, j, 7.0);
  EXPECT_THROW(FitQuadricPaper(plane), GeometryError);
  Quadric no_square;
  no_square.coefficients << 0, 1, 1, 0, 0, 0, 1, 1, 1, 1;
  EXPECT_THROW(StandardPositionPaper(no_square), GeometryError);
  EXPECT_THROW(CharacteristicCubicRoots(Eigen::Vector3d(0, 1, 0)), InvalidArgumentError);
  // λ³ − λ + 10: p < 0 but only one real root.
  EXPECT_THROW(CharacteristicCubicRoots(Eigen::Vector3d(0, -1, 10)), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::surface
