// Fuzz target: the relay protocol's decoders, on what a (possibly broken or hostile) board sends
// back: a state report of any length, a switch report, a product string and a read-back name.
#include <algorithm>
#include <string>

#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/relay_protocol.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) {
  using namespace rtcal::capture;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Each decoder on its own: one that throws must not hide another that crashes.
  KeepingTheRule([&] { DecodeRelayState(data, size); });
  KeepingTheRule([&] {
    RelayReport report{};
    std::copy_n(data, std::min(size, report.size()), report.begin());
    DecodeRelaySwitch(report);
  });
  KeepingTheRule([&] { RelayChannelsFromProduct(text); });
  KeepingTheRule([&] { ParseReadBack(text); });
}
