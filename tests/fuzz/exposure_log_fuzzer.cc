// Fuzz target: the exposure log (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/capture/exposure_log.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::capture::ReadExposureLog(path.string());
}
