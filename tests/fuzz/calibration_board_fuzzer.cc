// Fuzz target: the calibration board file (targets/calibration_board.h), from memory.
#include <string>

#include "rtcal/targets/calibration_board.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  KeepingTheRule([&] { rtcal::targets::ParseCalibrationBoard(text, "fuzzed-board.yaml"); });
}
