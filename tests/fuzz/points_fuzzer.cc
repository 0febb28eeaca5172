// Fuzz target: a points table (unit-suffixed columns, the surface job's points) (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/io/points_file.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadPointsTable(path, {});
}
