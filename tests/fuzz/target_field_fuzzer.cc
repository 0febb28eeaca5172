// Fuzz target: the target definition (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/targets/target_field.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::targets::ReadTargetField(path);
}
