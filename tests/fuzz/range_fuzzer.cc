// Fuzz target: the range job, on range.yaml and on each station table it names (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/range/range_file.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::range::ReadRangeFile(path);
}
