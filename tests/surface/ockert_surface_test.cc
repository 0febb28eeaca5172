// The surface analysis of the 1959 Ohio State 40-ft reflector on Table II as printed.

#include <set>

#include <gtest/gtest.h>

#include "rtcal/core/units.h"
#include "rtcal/surface/analysis.h"
#include "rtcal/surface/paraboloid.h"

#include "ockert_data.h"

namespace rtcal::surface {
namespace {

constexpr double kDesignFocalLength = 18 * kFoot;  // Ockert's equation 1: x² + y² = 72 z (feet)

std::set<std::string> Flagged(const ParaboloidFit& fit) {
  return {fit.blunders.begin(), fit.blunders.end()};
}

TEST(OckertSurface, BestFitFocalLengthIsThePapers17_70Feet) {
  const ParaboloidFit fit = FitParaboloid(testing::OckertTable2FullScale());
  RecordProperty("focal_length_ft", std::to_string(fit.paraboloid.focal_length_m / kFoot));
  RecordProperty("focal_length_se_ft", std::to_string(fit.standard_errors[kFocalLength] / kFoot));
  // "The average focal length determined in this way for the Ohio State 40 foot dish is 17.70
  // feet … the focal-lengths for all of the surfaces fitted by least squares were 17.70 feet
  // ± .02 feet" (Ockert 1959, after equation 19).
  EXPECT_NEAR(fit.paraboloid.focal_length_m / kFoot, 17.70, 0.05);
  // The paper's ±0.02 ft spread over its fits is of the order of this fit's standard error.
  EXPECT_LT(fit.standard_errors[kFocalLength] / kFoot, 0.1);
  // The levelled model's axis is nearly the machine z axis.
  EXPECT_GT(fit.paraboloid.Axis().z(), 0.999);
  // The blunders are a minority and every one is far beyond the critical value.
  EXPECT_LE(fit.blunders.size(), 62u / 4);
  for (const auto& point : fit.points) {
    if (point.blunder) {
      EXPECT_GT(std::abs(point.test_value), 3 * fit.critical_value) << point.id;
    }
  }
}

// Table IV: z errors of the levelled model, i.e. deviations along the machine z axis from the
// design surface with its vertex at the assigned centre (200, 200, 166.70) model mm.
TEST(OckertSurface, LevelledModelReproducesTableIV) {
  const MeasuredPoints points = testing::OckertTable2FullScale();
  const std::set<std::string> flagged = Flagged(FitParaboloid(points));
  Paraboloid levelled;
  levelled.vertex_m = Eigen::Vector3d(200, -200, 166.70) * 60 * kMillimetre;  // y reflected
  levelled.focal_length_m = kDesignFocalLength;
  const std::vector<SurfaceDeviation> deviations = DeviationsFrom(levelled, points);
  const std::map<std::string, double> table4 = testing::OckertTable4Mm();

  // The vertex height the paper used differs from the assigned centre by a constant: estimate it
  // as the median difference (robust to the flagged points).
  std::vector<double> differences;
  for (size_t i = 0; i < points.size(); ++i)
    differences.push_back(deviations[i].axial_m / kMillimetre - table4.at(points[i].id));
  std::vector<double> sorted = differences;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double offset_mm = sorted[sorted.size() / 2];
  RecordProperty("vertex_offset_mm", std::to_string(offset_mm));

  std::vector<std::string> others;
  for (size_t i = 0; i < points.size(); ++i) {
    if (flagged.count(points[i].id)) continue;
    if (std::abs(differences[i] - offset_mm) > 1.0) others.push_back(points[i].id);
  }
  std::string list;
  for (const auto& id : others) list += id + " ";
  RecordProperty("outside_1mm_not_flagged", list);
  EXPECT_LE(others.size(), 2u) << "points off Table IV by more than 1 mm: " << list;
  // Each flagged point is off Table IV by its blunder (≈ 9 mm at model scale, 540 mm full scale).
  for (size_t i = 0; i < points.size(); ++i) {
    if (flagged.count(points[i].id)) {
      EXPECT_GT(differences[i] - offset_mm, 400) << points[i].id;
    }
  }
}

TEST(OckertSurface, FocalLengthByZonesAndFigures) {
  const MeasuredPoints points = testing::OckertTable2FullScale();
  const ParaboloidFit fit = FitParaboloid(points);
  FocalLengthOptions options;
  options.exclude = Flagged(fit);
  const FocalLengths focal = FocalLengthsFrom(fit.paraboloid, points, options);
  // The per-point mean p/4 agrees with the best-fit focal length within their errors.
  EXPECT_NEAR(
      focal.mean_m, fit.paraboloid.focal_length_m,
      3 * std::hypot(focal.standard_error_m, fit.standard_errors[kFocalLength]) + 0.02 * kFoot);
  int used = 0;
  for (const auto& zone : focal.zones) used += zone.points;
  EXPECT_EQ(used, focal.points);

  // On the levelled model's axes (A) the spread of the deviations is that of Table IV: the
  // standard deviation about the mean, which no vertex-height offset changes, agrees with the
  // printed table's (rounded to 1 mm) over the points not flagged.
  Paraboloid levelled;
  levelled.vertex_m = Eigen::Vector3d(200, -200, 166.70) * 60 * kMillimetre;
  levelled.focal_length_m = kDesignFocalLength;
  const auto deviations = DeviationsFrom(levelled, points);
  const std::map<std::string, double> table4 = testing::OckertTable4Mm();
  std::vector<double> ours, printed;
  for (size_t i = 0; i < points.size(); ++i) {
    if (options.exclude.count(points[i].id)) continue;
    ours.push_back(deviations[i].axial_m / kMillimetre);
    printed.push_back(table4.at(points[i].id));
  }
  auto spread = [](const std::vector<double>& v) {
    double mean = 0, ss = 0;
    for (double x : v) mean += x;
    mean /= v.size();
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / (v.size() - 1));
  };
  RecordProperty("table4_spread_mm", std::to_string(spread(printed)));
  EXPECT_NEAR(spread(ours), spread(printed), 0.5);
  const SurfaceFigures figures = FiguresOf(deviations, points, {}, options.exclude);
  EXPECT_NEAR(figures.diameter_m, 40 * kFoot, 2 * kFoot);
}

}  // namespace
}  // namespace rtcal::surface
