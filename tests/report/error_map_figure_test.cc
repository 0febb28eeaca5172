// The error map's pictures (report/error_map_figure.h) over the maps of tests/surface.

#include "rtcal/report/error_map_figure.h"

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/report/document.h"

#include "error_map_fixtures.h"

namespace rtcal::report {
namespace {

using namespace surface::test;  // NOLINT: the shared points and options
using surface::ComputeErrorMap;
using surface::ErrorMap;
using surface::ErrorMapOptions;
using surface::ErrorMapPoint;
using surface::IsoLevel;

TEST(ErrorMap, DeviationsCsvHasUnitsInTheHeaderAndOneRowPerPoint) {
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
  // The table's reader reads an id with a leading '#' as a comment, and none with a line break.
  std::vector<ErrorMapPoint> odd = points;
  odd[0].id = "#1";
  EXPECT_NE(DeviationsCsv(odd, LengthUnit::kMillimetres).find("\n\"#1\",500,"), std::string::npos);
  odd[0].id = "1\n2";
  EXPECT_THROW(DeviationsCsv(odd, LengthUnit::kMillimetres), InvalidArgumentError);
}

TEST(ErrorMap, ManyPointsAreDrawnWithoutIds) {
  ErrorMapOptions options = SyntheticOptions();
  options.grid_size = 51;
  options.image_size_px = 400;
  const std::vector<ErrorMapPoint> points = SyntheticPoints(1200, 41);
  const std::string svg = ErrorMapSvg(ComputeErrorMap(points, options));
  EXPECT_NE(svg.find("too many to print ids"), std::string::npos);
  EXPECT_EQ(svg.find(">R1</text>"), std::string::npos);
  EXPECT_GE(Count(svg, "<circle"), 1216);  // every dot is still drawn
}

TEST(ErrorMap, SvgHasOnePolylinePerIsoLineTheIdsAndTheUnit) {
  std::vector<ErrorMapPoint> points = SyntheticPoints(60, 19);
  points[20].flagged = true;
  points[20].id = "B<1>";  // escaped in the XML
  const ErrorMap map = ComputeErrorMap(points, SyntheticOptions());
  const std::string svg = ErrorMapSvg(map);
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
  const std::string svg_ft = ErrorMapSvg(ComputeErrorMap(points, in_feet));
  EXPECT_NE(svg_ft.find("[ft]"), std::string::npos);
  EXPECT_NE(svg_ft.find(">0.05</text>"), std::string::npos);  // an iso-line or legend label

  // A title too long for the width goes on two lines, after its colon.
  ErrorMapOptions long_title = SyntheticOptions();
  long_title.title =
      "Ohio State 40-ft reflector (Ockert 1959, Table II): axial deviation from design "
      "(construction axes)";
  const std::string svg_long = ErrorMapSvg(ComputeErrorMap(points, long_title));
  EXPECT_NE(svg_long.find(">Ohio State 40-ft reflector (Ockert 1959, Table II):</text>"),
            std::string::npos);
  EXPECT_NE(svg_long.find(">axial deviation from design (construction axes)</text>"),
            std::string::npos);
}

TEST(ErrorMap, PngDecodesToTheRequestedSizeWithColourInsideAndBackgroundOutside) {
  const auto tilt = [](double x, double) { return 0.004 * x; };  // ±24 mm: blue left, red right
  ErrorMapOptions options = SyntheticOptions();
  options.image_size_px = 640;
  const ErrorMap map = ComputeErrorMap(SyntheticPoints(60, 23, tilt), options);
  const std::vector<std::uint8_t> png = ErrorMapPng(map);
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

TEST_F(ErrorMapOutputs, WritesEveryOutputAndAFailedWriteLeavesTheEarlierFile) {
  const std::vector<ErrorMapPoint> points = SyntheticPoints(40, 29);
  const ErrorMap map = ComputeErrorMap(points, SyntheticOptions());
  const std::vector<OutputFile> files = ErrorMapFiles(map, LengthUnit::kMillimetres);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].name, "deviations.csv");
  EXPECT_EQ(files[1].name, "error-map.svg");
  EXPECT_EQ(files[2].name, "error-map.png");
  const auto written = WriteFiles(dir_, files);
  ASSERT_EQ(written.size(), 3u);
  const std::string svg = ReadAll(dir_ / "error-map.svg");
  const std::string png = ReadAll(dir_ / "error-map.png");
  EXPECT_EQ(svg, ErrorMapSvg(map));
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::vector<std::uint8_t> png_bytes = ErrorMapPng(map);
  EXPECT_EQ(png, std::string(png_bytes.begin(), png_bytes.end()));
  EXPECT_EQ(ReadAll(dir_ / "deviations.csv"), DeviationsCsv(points, LengthUnit::kMillimetres));

  // A directory where the destination should be: the final rename fails after the data was written.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "child");
  EXPECT_THROW(WriteFiles(dir_, {{"blocked", svg}}), OutputError);
  EXPECT_TRUE(fs::is_directory(blocked / "child"));
  EXPECT_EQ(ReadAll(dir_ / "error-map.svg"), svg);
  EXPECT_EQ(ReadAll(dir_ / "error-map.png"), png);
  // No temporary files are left behind: the three files and blocked.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 4);
}

// The levels of this map are tests/surface's; here its files.
TEST_F(ErrorMapOutputs, OckertTableFourIsDrawnAtTheRequestedSize) {
  const std::vector<ErrorMapPoint> points = OckertPoints();
  ASSERT_EQ(points.size(), 62u);
  const ErrorMap map = ComputeErrorMap(points, OckertOptions());
  WriteFiles(dir_, ErrorMapFiles(map, LengthUnit::kMillimetres));
  const std::string png = ReadAll(dir_ / "error-map.png");
  const cv::Mat image =
      cv::imdecode(std::vector<std::uint8_t>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1000);
  EXPECT_EQ(Count(ReadAll(dir_ / "deviations.csv"), "\n"), 63);
}

}  // namespace
}  // namespace rtcal::report
