// Fuzz target: the simulation scenario (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/sim/scenario.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::sim::ReadScenario(path);
}
