// Fuzz target: the surface job (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/io/surface_job.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadSurfaceJob(path);
}
