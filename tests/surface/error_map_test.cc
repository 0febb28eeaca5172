#include "rtcal/surface/error_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "error_map_fixtures.h"

namespace rtcal::surface {
namespace {

using namespace test;  // NOLINT: the shared points and options

TEST(ErrorMap, GridMatchesAnalyticFieldInsideAperture) {
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(150, 7), SyntheticOptions());
  ASSERT_EQ(map.options.grid_size, 201);
  ASSERT_EQ(map.grid_deviation_m.size(), 201u * 201u);
  double worst = 0.0;
  int inside = 0;
  for (int j = 0; j < map.options.grid_size; ++j) {
    for (int i = 0; i < map.options.grid_size; ++i) {
      ASSERT_TRUE(std::isfinite(map.NodeDeviation(i, j)));
      const bool in_disc = std::hypot(map.NodeX(i), map.NodeY(j)) <= kRadius;
      ASSERT_EQ(map.grid_inside[static_cast<std::size_t>(j) * 201 + i], in_disc ? 1 : 0);
      if (!in_disc) continue;
      ++inside;
      worst =
          std::max(worst, std::abs(map.NodeDeviation(i, j) - Field(map.NodeX(i), map.NodeY(j))));
    }
  }
  std::cout << "[ measured ] worst |grid - analytic| inside the aperture: " << worst * 1e3
            << " mm over " << inside << " nodes; spline RMS residual at the points "
            << map.spline_rms_residual_m * 1e6 << " um\n";
  EXPECT_LT(worst, kInterpolationTolerance);
  EXPECT_EQ(map.fitted_point_count, 166);
  EXPECT_EQ(map.spline_node_count, 166);
  EXPECT_NEAR(map.min_deviation_m, -kTilt * kTilt / (4 * kCurvature), kInterpolationTolerance);
  EXPECT_NEAR(map.max_deviation_m, kTilt * kRadius + kCurvature * kRadius * kRadius,
              kInterpolationTolerance);
}

TEST(ErrorMap, IsoLinesLieOnTheirLevels) {
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(150, 11), SyntheticOptions());
  ASSERT_EQ(map.levels.size(), 8u);  // 0, 10, …, 70 mm
  double worst = 0.0;
  std::size_t vertices = 0;
  for (std::size_t k = 0; k < map.levels.size(); ++k) {
    const IsoLevel& level = map.levels[k];
    EXPECT_NEAR(level.level_m, 0.010 * static_cast<double>(k), 1e-12);
    EXPECT_FALSE(level.polylines.empty()) << "level " << level.level_m;
    for (const IsoPolyline& line : level.polylines) {
      ASSERT_GE(line.vertices_m.size(), 2u);
      for (const Eigen::Vector2d& v : line.vertices_m) {
        EXPECT_LE(v.norm(), kRadius * (1 + 1e-9));  // clipped to the rim
        worst = std::max(worst, std::abs(Field(v.x(), v.y()) - level.level_m));
        ++vertices;
      }
    }
  }
  std::cout << "[ measured ] worst |field(vertex) - level| over " << vertices
            << " iso-line vertices: " << worst * 1e3 << " mm\n";
  EXPECT_LT(worst, kLevelTolerance);
}

// An affine field is in the spline's null space, so it is reproduced to rounding: every iso-line
// is one straight chord of the rim, open, with both ends on the rim.
TEST(ErrorMap, AffineFieldGivesStraightChordsEndingOnTheRim) {
  const auto tilt = [](double x, double y) { return 0.004 * x - 0.002 * y + 0.001; };
  std::vector<ErrorMapPoint> points = SyntheticPoints(60, 3, tilt);
  ErrorMapOptions options = SyntheticOptions();
  options.smoothing = 0.0;
  const ErrorMap map = ComputeErrorMap(points, options);
  // Range ±R·|(0.004, -0.002)| + 1 mm = -25.8 .. 27.8 mm: levels -20 .. 20 mm.
  ASSERT_EQ(map.levels.size(), 5u);
  for (const IsoLevel& level : map.levels) {
    ASSERT_EQ(level.polylines.size(), 1u) << "level " << level.level_m;
    const IsoPolyline& line = level.polylines.front();
    EXPECT_FALSE(line.closed);
    EXPECT_NEAR(line.vertices_m.front().norm(), kRadius, 1e-9);
    EXPECT_NEAR(line.vertices_m.back().norm(), kRadius, 1e-9);
    for (const Eigen::Vector2d& v : line.vertices_m) {
      EXPECT_NEAR(tilt(v.x(), v.y()), level.level_m, 1e-9);
    }
  }
}

// A paraboloid error b r² has circular iso-lines: closed loops inside the rim.
TEST(ErrorMap, CircularIsoLinesAreClosedLoops) {
  const auto bowl = [](double x, double y) { return kCurvature * (x * x + y * y); };
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(150, 5, bowl), SyntheticOptions());
  // 0 .. 43.2 mm: levels 10, 20, 30, 40 mm are circles of radius sqrt(level / b) < R (the zero
  // level touches the minimum only, if at all).
  int loops = 0;
  for (const IsoLevel& level : map.levels) {
    if (level.level_m < 0.005) continue;
    ASSERT_EQ(level.polylines.size(), 1u) << "level " << level.level_m;
    EXPECT_TRUE(level.polylines.front().closed);
    const double expected_radius = std::sqrt(level.level_m / kCurvature);
    for (const Eigen::Vector2d& v : level.polylines.front().vertices_m) {
      // A level error e moves the circle by e / |grad| = e / (2 b r).
      EXPECT_NEAR(v.norm(), expected_radius, kLevelTolerance / (2 * kCurvature * expected_radius));
    }
    ++loops;
  }
  EXPECT_EQ(loops, 4);
}

TEST(ErrorMap, ManyPointsAreBinnedBeforeTheSolve) {
  ErrorMapOptions options = SyntheticOptions();
  options.grid_size = 51;
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(4000, 13), options);
  EXPECT_EQ(map.fitted_point_count, 4016);
  EXPECT_LE(map.spline_node_count, 2000);
  EXPECT_GT(map.spline_node_count, 1000);
  double worst = 0.0;
  for (int j = 0; j < map.options.grid_size; ++j) {
    for (int i = 0; i < map.options.grid_size; ++i) {
      if (map.grid_inside[static_cast<std::size_t>(j) * 51 + i] == 0) continue;
      worst =
          std::max(worst, std::abs(map.NodeDeviation(i, j) - Field(map.NodeX(i), map.NodeY(j))));
    }
  }
  std::cout << "[ measured ] binned " << map.fitted_point_count << " points to "
            << map.spline_node_count << " nodes; worst |grid - analytic| " << worst * 1e3
            << " mm\n";
  EXPECT_LT(worst, kInterpolationTolerance);
}

// Two points at one place are fine with the default smoothing (the spline averages them) and make
// the interpolating system singular without it.
TEST(ErrorMap, DuplicatePositionsNeedSmoothing) {
  std::vector<ErrorMapPoint> points = SyntheticPoints(30, 43);
  points.push_back(points[20]);
  points.back().id = "again";
  points.back().deviation_m += 0.004;
  const ErrorMap smoothed = ComputeErrorMap(points, SyntheticOptions());
  EXPECT_LT(smoothed.spline_rms_residual_m, 1e-3);
  ErrorMapOptions exact = SyntheticOptions();
  exact.smoothing = 0.0;
  ExpectThrowMentioning<SolveError>([&] { ComputeErrorMap(points, exact); }, {"singular"});
}

TEST(ErrorMap, ApertureDefaultsToTheLargestPointRadius) {
  std::vector<ErrorMapPoint> points = SyntheticPoints(30, 17);
  points.push_back({"far", 0.0, -7.5, 0.0, true});  // flagged points count for the rim too
  ErrorMapOptions options;
  const ErrorMap map = ComputeErrorMap(points, options);
  EXPECT_DOUBLE_EQ(map.options.aperture_radius_m, 7.5);
  EXPECT_EQ(map.fitted_point_count, 46);
  EXPECT_EQ(map.points.size(), points.size());
}

TEST(ErrorMap, BadOptionsThrowNamingTheFieldAndValue) {
  const std::vector<ErrorMapPoint> points = SyntheticPoints(20, 31);
  const auto with = [&points](auto change) {
    return [&points, change]() {
      ErrorMapOptions options = SyntheticOptions();
      change(options);
      ComputeErrorMap(points, options);
    };
  };
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.iso_interval_m = 0.0; }),
      {"iso_interval_m", "> 0 m", "got 0 m"});
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.iso_interval_m = std::nan(""); }), {"iso_interval_m", "nan"});
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.iso_interval_m = 1e-6; }),
      {"iso_interval_m", "at most 200 iso-lines", "got 1e-06 m"});
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.aperture_radius_m = -1.0; }),
      {"aperture_radius_m", ">= 0 m", "got -1 m"});
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.image_size_px = 50; }),
      {"image_size_px", "[200, 8000]", "got 50"});
  ExpectThrowMentioning<InvalidArgumentError>(with([](ErrorMapOptions& o) { o.grid_size = 3; }),
                                              {"grid_size", "[11, 2001]", "got 3"});
  ExpectThrowMentioning<InvalidArgumentError>(with([](ErrorMapOptions& o) { o.smoothing = -1.0; }),
                                              {"smoothing", ">= 0", "got -1"});
  ExpectThrowMentioning<InvalidArgumentError>(
      with([](ErrorMapOptions& o) { o.display_unit = static_cast<LengthUnit>(42); }),
      {"display_unit", "got 42"});
}

TEST(ErrorMap, ATooFineIntervalIsCoarsenedWhenAsked) {
  // A report over measured data knows the deviations' range only after the adjustment: there the
  // interval is coarsened to the smallest 1-2-5 step that draws at most kMaxIsoLines lines, and
  // the one asked for is kept (it used to fail the run after the whole adjustment).
  const std::vector<ErrorMapPoint> points = SyntheticPoints(20, 31);
  ErrorMapOptions options = SyntheticOptions();
  options.iso_interval_m = 1e-6;
  options.coarsen_iso_interval = true;
  const ErrorMap map = ComputeErrorMap(points, options);
  ASSERT_TRUE(map.requested_iso_interval_m.has_value());
  EXPECT_EQ(*map.requested_iso_interval_m, 1e-6);
  const double interval = map.options.iso_interval_m;
  const double range = map.max_deviation_m - map.min_deviation_m;
  EXPECT_LE(map.levels.size(), static_cast<std::size_t>(kMaxIsoLines));
  EXPECT_GT(range / (interval / 2.0), kMaxIsoLines - 2.0) << "a finer 1-2-5 step would fit";
  const double mantissa = interval / std::pow(10.0, std::floor(std::log10(interval) + 1e-9));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
              std::abs(mantissa - 5) < 1e-9)
      << interval;
  // An interval that fits is left alone.
  options.iso_interval_m = 0.010;
  EXPECT_FALSE(ComputeErrorMap(points, options).requested_iso_interval_m.has_value());
}

TEST(ErrorMap, DegeneratePointsThrow) {
  const ErrorMapOptions options = SyntheticOptions();
  std::vector<ErrorMapPoint> points = SyntheticPoints(20, 37);

  std::vector<ErrorMapPoint> not_finite = points;
  not_finite[17].y_m = std::numeric_limits<double>::infinity();
  ExpectThrowMentioning<InvalidArgumentError>([&] { ComputeErrorMap(not_finite, options); },
                                              {"points[17].y_m", "id '2'", "finite", "got inf"});

  const std::vector<ErrorMapPoint> two(points.begin(), points.begin() + 2);
  ExpectThrowMentioning<GeometryError>([&] { ComputeErrorMap(two, options); },
                                       {"at least 3", "got 2"});
  std::vector<ErrorMapPoint> mostly_flagged = points;
  for (std::size_t k = 2; k < mostly_flagged.size(); ++k) mostly_flagged[k].flagged = true;
  ExpectThrowMentioning<GeometryError>([&] { ComputeErrorMap(mostly_flagged, options); },
                                       {"at least 3", "got 2", "34 flagged"});

  std::vector<ErrorMapPoint> collinear;
  for (int k = 0; k < 10; ++k)
    collinear.push_back({std::to_string(k), 0.5 * k, 0.25 * k, 0.001 * k});
  ExpectThrowMentioning<GeometryError>([&] { ComputeErrorMap(collinear, options); },
                                       {"one line", "two directions"});

  const std::vector<ErrorMapPoint> at_centre{
      {"a", 0, 0, 0.001}, {"b", 0, 0, 0.002}, {"c", 0, 0, 0}};
  ExpectThrowMentioning<GeometryError>([&] { ComputeErrorMap(at_centre, ErrorMapOptions()); },
                                       {"aperture radius", "0 m"});
  ExpectThrowMentioning<GeometryError>([&] { ComputeErrorMap(at_centre, options); }, {"one line"});
}

TEST(ErrorMap, OckertTableFourMapsOverTheFortyFootDish) {
  const std::vector<ErrorMapPoint> points = OckertPoints();
  ASSERT_EQ(points.size(), 62u);
  const ErrorMap map = ComputeErrorMap(points, OckertOptions());
  // Table IV runs from -15 mm (point 53) to 83 mm (point 16), so the 10 mm levels from -10 to 80
  // must all be there (the spline may overshoot a little between points, never by an interval).
  ASSERT_GE(map.levels.size(), 10u);
  EXPECT_LE(map.levels.front().level_m, -0.010 + 1e-12);
  EXPECT_GE(map.levels.back().level_m, 0.080 - 1e-12);
  EXPECT_LT(map.levels.size(), 14u);
  // The default smoothing stays far below the table's 1 mm printing resolution.
  EXPECT_LT(map.spline_rms_residual_m, 0.5 * kMillimetre);
  std::cout << "[ measured ] Ockert: " << map.levels.size() << " levels "
            << map.levels.front().level_m * 1e3 << " .. " << map.levels.back().level_m * 1e3
            << " mm; grid range " << map.min_deviation_m * 1e3 << " .. "
            << map.max_deviation_m * 1e3 << " mm; spline RMS residual "
            << map.spline_rms_residual_m * 1e6 << " um\n";
}

}  // namespace
}  // namespace rtcal::surface
