// calib/ohio40 regenerates exactly from its scenario: the scenario, its two tables and the
// camera file are copied into a temporary tree shaped like the checkout (calib/ohio40,
// calib/cameras), simulated and written there, and every file compared byte for byte.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

std::string Contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::set<std::string> Files(const fs::path& directory) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.is_regular_file()) names.insert(entry.path().filename().string());
  }
  return names;
}

TEST(Ohio40, RegeneratesExactly) {
  const fs::path source = fs::path(RTCAL_SOURCE_DIR) / "calib";
  const fs::path tree = fs::temp_directory_path() / "rtcal_sim_ohio40_regenerate";
  fs::remove_all(tree);
  // The scenario's neighbourhood: its camera and the 1959 tables it names.
  for (const char* name : {"ohio40.yaml", "cameras/wild-p30.yaml",
                           "projects/ohio-state-1959/table2_model_coordinates.tsv",
                           "projects/ohio-state-1959/table4_z_errors.tsv"}) {
    fs::create_directories((tree / "calib" / name).parent_path());
    fs::copy_file(source / name, tree / "calib" / name);
  }
  const fs::path directory = tree / "calib" / "ohio40";
  const sim::Scenario scenario = sim::ReadScenario(tree / "calib" / "ohio40.yaml");
  sim::WriteSimulatedProject(sim::SimulateProject(scenario), directory);

  EXPECT_EQ(Files(directory), Files(source / "ohio40"));
  for (const std::string& name : Files(source / "ohio40")) {
    EXPECT_TRUE(Contents(directory / name) == Contents(source / "ohio40" / name))
        << name << " differs from calib/ohio40/" << name
        << ": run `rtcal_ba sim calib/ohio40.yaml --force` and commit the result";
  }
  fs::remove_all(tree);
}

}  // namespace
}  // namespace rtcal
