// Fuzz target: the trigger calibration file (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/capture/trigger_calibration.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::capture::TriggerCalibration::Load(path.string());
}
