// Fuzz target: the deflection epoch set (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/deflection/epoch_set.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::deflection::ReadEpochSet(path);
}
