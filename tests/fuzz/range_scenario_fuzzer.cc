// Fuzz target: the range scenario (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/range/range_simulation.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::range::ReadRangeScenario(path);
}
