// The wing scenario's reader: counts that would plan millions of targets or samples (or overflow
// the layout's int steps) are refused at their field, before anything is simulated.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/deflection/wing_simulation.h"

#include "edited_copy.h"

namespace rtcal::deflection {
namespace {

namespace fs = std::filesystem;

TEST(WingScenario, RunawayCountsAreRefusedAtTheirField) {
  const fs::path calib = fs::path(RTCAL_SOURCE_DIR) / "calib";
  const fs::path root = fs::temp_directory_path() / "rtcal-wing-scenario-bounds-test";
  using Case = test::RefusedEdit;
  for (const Case& c : {
           Case{"chord_targets: 5, span_targets: 7", "chord_targets: 65536, span_targets: 65536",
                "wing", "gives 4294967296 targets; at most 200000"},
           Case{"grid: 1 ", "grid: 1e-12 ", "board.grid", "control intersections on the board"},
           Case{"grid: 1 ", "grid: 0.01 ", "board.grid", "at most 200000"},
           Case{"samples: 8", "samples: 2000000000", "dynamic.samples", "must be at most 10000"},
       }) {
    fs::remove_all(root);
    fs::create_directories(root);
    fs::copy(calib / "cameras", root / "cameras", fs::copy_options::recursive);
    test::WriteEditedCopy(calib / "wing.yaml", root / "wing.yaml", c.find, c.replace);
    try {
      ReadWingScenario(root / "wing.yaml");
      ADD_FAILURE() << c.replace << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_GT(e.location().line, 0) << e.what();
    }
  }
  // The bundled scenario, within every bound, still reads.
  EXPECT_NO_THROW(ReadWingScenario(calib / "wing.yaml"));
  fs::remove_all(root);
}

TEST(WingScenario, ASimulationBuiltInMemoryIsHeldToTheReadersBounds) {
  const WingScenario bundled = ReadWingScenario(fs::path(RTCAL_SOURCE_DIR) / "calib" / "wing.yaml");
  WingScenario fine_grid = bundled;
  fine_grid.grid_m = 1e-12;  // int steps overflowed laying the grid out
  EXPECT_THROW(SimulateWing(fine_grid), InvalidArgumentError);
  WingScenario many_targets = bundled;
  many_targets.chord_targets = many_targets.span_targets = 65536;
  EXPECT_THROW(SimulateWing(many_targets), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::deflection
