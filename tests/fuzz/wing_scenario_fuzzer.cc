// Fuzz target: the deflection (wing) scenario (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/deflection/wing_simulation.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::deflection::ReadWingScenario(path);
}
