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
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::surface {
namespace {

namespace fs = std::filesystem;

// The synthetic dish: 6 m rim radius (a 40-ft reflector is 6.096 m), a tilt of 5 mm/m and a
// focal-length error that grows as r²: deviation = a x + b (x² + y²). Over the aperture it runs
// from -a²/(4b) = -5.2 mm (at x = -2.08 m) to a R + b R² = 73.2 mm (at x = R), clear of the 10 mm
// levels, so the expected levels are 0, 10, …, 70 mm.
constexpr double kRadius = 6.0;
constexpr double kTilt = 5e-3;
constexpr double kCurvature = 1.2e-3;
double Field(double x, double y) { return kTilt * x + kCurvature * (x * x + y * y); }

// The thin-plate spline through ~170 points 0.8 m apart cannot follow the quadratic exactly: the
// measured worst node error is 0.57 mm (seed 7), so 1 mm bounds it with margin while still
// catching a wrong kernel, scaling or grid orientation (those give centimetres).
constexpr double kInterpolationTolerance = 1e-3;
// Iso-line vertices carry the spline error plus linear interpolation along a 6 cm cell edge
// (b h² / 8 ~ 0.5 µm): the same bound.
constexpr double kLevelTolerance = 1e-3;

// 16 points on the rim (as on the real dish's outer ring) and `inner` points uniform over the disc.
std::vector<ErrorMapPoint> SyntheticPoints(int inner, unsigned seed,
                                           double (*field)(double, double) = Field) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ErrorMapPoint> points;
  for (int k = 0; k < 16; ++k) {
    const double angle = 2.0 * kPi * k / 16;
    const double x = kRadius * std::cos(angle), y = kRadius * std::sin(angle);
    points.push_back({"R" + std::to_string(k + 1), x, y, field(x, y), false});
  }
  for (int k = 0; k < inner; ++k) {
    const double r = kRadius * std::sqrt(unit(rng)) * 0.98;
    const double angle = 2.0 * kPi * unit(rng);
    const double x = r * std::cos(angle), y = r * std::sin(angle);
    points.push_back({std::to_string(k + 1), x, y, field(x, y), false});
  }
  return points;
}

ErrorMapOptions SyntheticOptions() {
  ErrorMapOptions options;
  options.aperture_radius_m = kRadius;
  options.title = "synthetic dish: tilt + focus error";
  return options;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int Count(const std::string& text, const std::string& what) {
  int count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

// The message of `call`'s exception of type E must contain every string in `parts`.
template <typename E, typename Call>
void ExpectThrowMentioning(Call call, const std::vector<std::string>& parts) {
  try {
    call();
    ADD_FAILURE() << "expected an exception";
  } catch (const E& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "'" << part << "' missing from: " << e.what();
    }
  }
}

class ErrorMapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rtcal_error_map_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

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

TEST(ErrorMap, ManyPointsAreDrawnWithoutIds) {
  ErrorMapOptions options = SyntheticOptions();
  options.grid_size = 51;
  options.image_size_px = 400;
  const std::vector<ErrorMapPoint> points = SyntheticPoints(1200, 41);
  const std::string svg = RenderErrorMapSvg(ComputeErrorMap(points, options));
  EXPECT_NE(svg.find("too many to print ids"), std::string::npos);
  EXPECT_EQ(svg.find(">R1</text>"), std::string::npos);
  EXPECT_GE(Count(svg, "<circle"), 1216);  // every dot is still drawn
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

TEST(ErrorMap, SvgHasOnePolylinePerIsoLineTheIdsAndTheUnit) {
  std::vector<ErrorMapPoint> points = SyntheticPoints(60, 19);
  points[20].flagged = true;
  points[20].id = "B<1>";  // escaped in the XML
  const ErrorMap map = ComputeErrorMap(points, SyntheticOptions());
  const std::string svg = RenderErrorMapSvg(map);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  int polylines = 0;
  for (const IsoLevel& level : map.levels) polylines += static_cast<int>(level.polylines.size());
  ASSERT_GT(polylines, 0);
  EXPECT_EQ(Count(svg, "class=\"iso-line\""), polylines);
  for (const ErrorMapPoint& p : points) {
    if (p.flagged) continue;
    EXPECT_NE(svg.find(">" + p.id + "</text>"), std::string::npos) << p.id;
  }
  EXPECT_NE(svg.find(">B&lt;1&gt;</text>"), std::string::npos);
  EXPECT_EQ(svg.find("B<1>"), std::string::npos);
  EXPECT_NE(svg.find("[mm]"), std::string::npos);
  EXPECT_NE(svg.find(">synthetic dish: tilt + focus error</text>"), std::string::npos);
  EXPECT_NE(svg.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(Count(svg, "<text"), Count(svg, "</text>"));

  ErrorMapOptions in_feet = SyntheticOptions();
  in_feet.display_unit = LengthUnit::kFeet;
  in_feet.iso_interval_m = 0.05 * kFoot;
  const std::string svg_ft = RenderErrorMapSvg(ComputeErrorMap(points, in_feet));
  EXPECT_NE(svg_ft.find("[ft]"), std::string::npos);
  EXPECT_NE(svg_ft.find(">0.05</text>"), std::string::npos);  // an iso-line or legend label
}

TEST(ErrorMap, PngDecodesToTheRequestedSizeWithColourInsideAndBackgroundOutside) {
  const auto tilt = [](double x, double) { return 0.004 * x; };  // ±24 mm: blue left, red right
  ErrorMapOptions options = SyntheticOptions();
  options.image_size_px = 640;
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(60, 23, tilt), options);
  const std::vector<std::uint8_t> png = RenderErrorMapPng(map);
  const cv::Mat image = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 640);
  int red = 0, blue = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(r, c);
      if (bgr[2] > bgr[0] + 60) ++red;
      if (bgr[0] > bgr[2] + 60) ++blue;
    }
  }
  const int total = image.rows * image.cols;
  EXPECT_GT(red, total / 20);
  EXPECT_GT(blue, total / 20);
  for (const cv::Point corner : {cv::Point(2, 2), cv::Point(637, 2), cv::Point(2, 637)}) {
    EXPECT_EQ(image.at<cv::Vec3b>(corner), cv::Vec3b(255, 255, 255)) << corner;
  }
}

TEST(ErrorMap, CsvHasUnitsInTheHeaderAndOneRowPerPoint) {
  const std::vector<ErrorMapPoint> points{{"1", 0.5, -0.25, 0.012, false},
                                          {"2", -1.5, 2.0, -0.003, true},
                                          {"ring, \"outer\"", 0.0, 0.0, 0.0, false}};
  const std::string csv = DeviationsCsv(points, LengthUnit::kMillimetres);
  EXPECT_EQ(csv,
            "id,x_mm,y_mm,deviation_mm,flagged\n"
            "1,500,-250,12,false\n"
            "2,-1500,2000,-3,true\n"
            "\"ring, \"\"outer\"\"\",0,0,0,false\n");
  const std::string in_feet = DeviationsCsv(points, LengthUnit::kFeet);
  EXPECT_EQ(in_feet.substr(0, in_feet.find('\n')), "id,x_ft,y_ft,deviation_ft,flagged");
  EXPECT_EQ(Count(in_feet, "\n"), 4);
  std::vector<ErrorMapPoint> bad = points;
  bad[1].deviation_m = std::nan("");
  EXPECT_THROW(DeviationsCsv(bad, LengthUnit::kMillimetres), InvalidArgumentError);
}

TEST_F(ErrorMapFiles, WritesEveryOutputAndAFailedWriteLeavesTheEarlierFile) {
  const std::vector<ErrorMapPoint> points = SyntheticPoints(40, 29);
  const ErrorMap map = ComputeErrorMap(points, SyntheticOptions());
  WriteErrorMapSvg(map, dir_ / "map.svg");
  WriteErrorMapPng(map, dir_ / "map.png");
  WriteDeviationsCsv(points, LengthUnit::kMillimetres, dir_ / "deviations.csv");
  const std::string svg = ReadAll(dir_ / "map.svg");
  const std::string png = ReadAll(dir_ / "map.png");
  EXPECT_EQ(svg, RenderErrorMapSvg(map));
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(ReadAll(dir_ / "deviations.csv"), DeviationsCsv(points, LengthUnit::kMillimetres));

  // A directory where the destination should be: the final rename fails after the data was written.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "child");
  EXPECT_THROW(WriteErrorMapPng(map, blocked), InputError);
  EXPECT_THROW(WriteErrorMapSvg(map, blocked), InputError);
  EXPECT_THROW(WriteDeviationsCsv(points, LengthUnit::kMillimetres, blocked), InputError);
  EXPECT_TRUE(fs::is_directory(blocked / "child"));
  EXPECT_EQ(ReadAll(dir_ / "map.svg"), svg);
  EXPECT_EQ(ReadAll(dir_ / "map.png"), png);
  // No temporary files are left behind: map.svg, map.png, deviations.csv, blocked.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 4);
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

// ---------------------------------------------------------------------------------------------
// The 1959 data: Table IV's z errors at Table II's positions.

// Rows of a tab-separated table with a header line; '#' lines are comments.
std::vector<std::map<std::string, std::string>> ReadTsv(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream split(line);
    for (std::string cell; std::getline(split, cell, '\t');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < cells.size() && k < header.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

// Table II is at model scale 1:60 in the A-7's left-handed machine frame with the centre at
// (200, 200) mm; the map keeps the machine's x and y as printed (so it is the paper's view, a
// mirror image of a right-handed view from the feed) and converts to full-scale metres.
std::vector<ErrorMapPoint> OckertPoints() {
  const fs::path dir = fs::path(RTCAL_SHARED_DATA_DIR) / "ockert1959";
  std::map<std::string, double> dz_mm;
  for (const auto& row : ReadTsv(dir / "table4_z_errors.tsv")) {
    dz_mm[row.at("point")] = std::stod(row.at("dz_mm"));
  }
  constexpr double kModelScale = 60.0;
  std::vector<ErrorMapPoint> points;
  for (const auto& row : ReadTsv(dir / "table2_model_coordinates.tsv")) {
    const std::string& id = row.at("point");
    if (dz_mm.count(id) == 0) continue;
    points.push_back({id, (std::stod(row.at("x_mm")) - 200.0) * kModelScale * kMillimetre,
                      (std::stod(row.at("y_mm")) - 200.0) * kModelScale * kMillimetre,
                      dz_mm.at(id) * kMillimetre, false});
  }
  return points;
}

ErrorMapOptions OckertOptions() {
  ErrorMapOptions options;
  options.aperture_radius_m = 20.0 * kFoot;  // the 40-ft dish
  options.title = "Ohio State 40-ft reflector (Ockert 1959, Table IV): z error";
  return options;
}

TEST_F(ErrorMapFiles, OckertTableFourMapsOverTheFortyFootDish) {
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

  WriteErrorMapPng(map, dir_ / "ockert1959_error_map.png");
  WriteErrorMapSvg(map, dir_ / "ockert1959_error_map.svg");
  WriteDeviationsCsv(points, LengthUnit::kMillimetres, dir_ / "ockert1959_deviations.csv");
  const std::string png = ReadAll(dir_ / "ockert1959_error_map.png");
  const cv::Mat image =
      cv::imdecode(std::vector<std::uint8_t>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1000);
  EXPECT_EQ(Count(ReadAll(dir_ / "ockert1959_deviations.csv"), "\n"), 63);
}

}  // namespace
}  // namespace rtcal::surface
