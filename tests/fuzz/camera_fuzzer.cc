// Fuzz target: the camera calibration file (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/camera/camera_calibration.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::camera::LoadCameraCalibration(path.string());
}
