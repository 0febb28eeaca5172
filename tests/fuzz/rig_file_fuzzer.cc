// Fuzz target: the rig file (io/rig_file.h), from memory.
#include <string>

#include "rtcal/io/rig_file.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  KeepingTheRule([&] { rtcal::io::ParseRigFile(text, "fuzzed-rig.yaml"); });
}
