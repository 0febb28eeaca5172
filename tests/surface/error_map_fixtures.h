#pragma once

// The points and options of the error-map tests, shared by the map's computation
// (tests/surface/error_map_test.cc) and its pictures (tests/report/error_map_figure_test.cc).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/units.h"
#include "rtcal/surface/error_map.h"

namespace rtcal::surface::test {

namespace fs = std::filesystem;

// The synthetic dish: 6 m rim radius (a 40-ft reflector is 6.096 m), a tilt of 5 mm/m and a
// focal-length error that grows as r²: deviation = a x + b (x² + y²). Over the aperture it runs
// from -a²/(4b) = -5.2 mm (at x = -2.08 m) to a R + b R² = 73.2 mm (at x = R), clear of the 10 mm
// levels, so the expected levels are 0, 10, …, 70 mm.
constexpr double kRadius = 6.0;
constexpr double kTilt = 5e-3;
constexpr double kCurvature = 1.2e-3;
inline double Field(double x, double y) { return kTilt * x + kCurvature * (x * x + y * y); }

// The thin-plate spline through ~170 points 0.8 m apart cannot follow the quadratic exactly: the
// measured worst node error is 0.57 mm (seed 7), so 1 mm bounds it with margin while still
// catching a wrong kernel, scaling or grid orientation (those give centimetres).
constexpr double kInterpolationTolerance = 1e-3;
// Iso-line vertices carry the spline error plus linear interpolation along a 6 cm cell edge
// (b h² / 8 ~ 0.5 µm): the same bound.
constexpr double kLevelTolerance = 1e-3;

// 16 points on the rim (as on the real dish's outer ring) and `inner` points uniform over the disc.
inline std::vector<ErrorMapPoint> SyntheticPoints(int inner, unsigned seed,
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

inline ErrorMapOptions SyntheticOptions() {
  ErrorMapOptions options;
  options.aperture_radius_m = kRadius;
  options.title = "synthetic dish: tilt + focus error";
  return options;
}

inline std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline int Count(const std::string& text, const std::string& what) {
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

class ErrorMapOutputs : public ::testing::Test {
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

// ---------------------------------------------------------------------------------------------
// The 1959 data: Table IV's z errors at Table II's positions.

// Rows of a tab-separated table with a header line; '#' lines are comments.
inline std::vector<std::map<std::string, std::string>> ReadTsv(const fs::path& path) {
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
inline std::vector<ErrorMapPoint> OckertPoints() {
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

inline ErrorMapOptions OckertOptions() {
  ErrorMapOptions options;
  options.aperture_radius_m = 20.0 * kFoot;  // the 40-ft dish
  options.title = "Ohio State 40-ft reflector (Ockert 1959, Table IV): z error";
  return options;
}

}  // namespace rtcal::surface::test
