#include "wing_test_util.h"

namespace rtcal::deflection::testing {

WingScenario TestScenario(const std::vector<std::pair<std::string, double>>& loads,
                          std::uint64_t seed, bool dynamic) {
  WingScenario scenario = ReadWingScenario(RTCAL_SOURCE_DIR "/calib/wing.yaml");
  scenario.seed = seed;
  scenario.loads.clear();
  for (const auto& [id, tip] : loads) scenario.loads.push_back({id, id, tip});
  if (!dynamic) scenario.dynamic.reset();
  return scenario;
}

std::map<std::string, Eigen::Vector3d> TrueDisplacements(const SimulatedWing& wing,
                                                         std::size_t epoch) {
  std::map<std::string, Eigen::Vector3d> reference;
  for (const sim::TruePoint& p : wing.projects.front().truth.points) {
    reference[p.id] = p.position_m;
  }
  std::map<std::string, Eigen::Vector3d> displacement;
  for (const sim::TruePoint& p : wing.projects.at(epoch).truth.points) {
    displacement[p.id] = p.position_m - reference.at(p.id);
  }
  return displacement;
}

}  // namespace rtcal::deflection::testing
