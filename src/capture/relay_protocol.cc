#include "rtcal/capture/relay_protocol.h"

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::capture {
namespace {

constexpr std::uint8_t kByteOn = 0xFF;
constexpr std::uint8_t kByteOff = 0xFD;
constexpr std::uint8_t kByteAllOn = 0xFE;
constexpr std::uint8_t kByteAllOff = 0xFC;

void CheckRelay(int relay) {
  if (relay < 1 || relay > kRelayMaxChannels) {
    throw InvalidArgumentError("relay", "in 1..8", std::to_string(relay));
  }
}

}  // namespace

std::uint8_t RelayBit(int relay) {
  CheckRelay(relay);
  return static_cast<std::uint8_t>(1u << (relay - 1));
}

std::uint8_t AllRelaysMask(int channels) {
  if (channels < 1 || channels > kRelayMaxChannels) {
    throw InvalidArgumentError("channels", "in 1..8", std::to_string(channels));
  }
  return static_cast<std::uint8_t>((1u << channels) - 1u);
}

RelayReport EncodeRelaySwitch(RelayCommand command, int relay) {
  RelayReport report{};
  switch (command) {
    case RelayCommand::kOn:
      CheckRelay(relay);
      report[0] = kByteOn;
      report[1] = static_cast<std::uint8_t>(relay);
      break;
    case RelayCommand::kOff:
      CheckRelay(relay);
      report[0] = kByteOff;
      report[1] = static_cast<std::uint8_t>(relay);
      break;
    case RelayCommand::kAllOn:
      report[0] = kByteAllOn;
      break;
    case RelayCommand::kAllOff:
      report[0] = kByteAllOff;
      break;
  }
  return report;
}

RelaySwitch DecodeRelaySwitch(const RelayReport& report) {
  RelaySwitch decoded;
  switch (report[0]) {
    case kByteOn:
      decoded.command = RelayCommand::kOn;
      break;
    case kByteOff:
      decoded.command = RelayCommand::kOff;
      break;
    case kByteAllOn:
      decoded.command = RelayCommand::kAllOn;
      return decoded;
    case kByteAllOff:
      decoded.command = RelayCommand::kAllOff;
      return decoded;
    default:
      throw InvalidArgumentError("relay command byte 0", "0xFF, 0xFD, 0xFE or 0xFC",
                                 fmt::format("0x{:02X}", report[0]));
  }
  CheckRelay(report[1]);
  decoded.relay = report[1];
  return decoded;
}

RelayState DecodeRelayState(const std::uint8_t* data, std::size_t length) {
  if (data == nullptr || length < static_cast<std::size_t>(kRelayReportBytes)) {
    throw InvalidArgumentError("relay state report length", "8 bytes",
                               fmt::format("{} bytes", data == nullptr ? 0 : length));
  }
  RelayState state;
  state.board_id.assign(reinterpret_cast<const char*>(data), kRelayBoardIdChars);
  state.mask = data[7];
  return state;
}

RelayReport EncodeRelayState(const std::string& board_id, std::uint8_t mask) {
  if (board_id.size() != static_cast<std::size_t>(kRelayBoardIdChars)) {
    throw InvalidArgumentError("board id", "exactly 5 characters", '"' + board_id + '"');
  }
  RelayReport report{};
  for (int i = 0; i < kRelayBoardIdChars; ++i) report[i] = static_cast<std::uint8_t>(board_id[i]);
  report[7] = mask;
  return report;
}

std::uint8_t ExpectedRelayMask(std::uint8_t before, const RelaySwitch& command, int channels) {
  switch (command.command) {
    case RelayCommand::kOn:
      return static_cast<std::uint8_t>(before | RelayBit(command.relay));
    case RelayCommand::kOff:
      return static_cast<std::uint8_t>(before & ~RelayBit(command.relay));
    case RelayCommand::kAllOn:
      return static_cast<std::uint8_t>(before | AllRelaysMask(channels));
    case RelayCommand::kAllOff:
      return static_cast<std::uint8_t>(before & ~AllRelaysMask(channels));
  }
  return before;
}

int RelayChannelsFromProduct(const std::string& product) {
  const std::string prefix = kDcttechProductPrefix;
  if (product.size() != prefix.size() + 1 || product.compare(0, prefix.size(), prefix) != 0) {
    return 0;
  }
  const char n = product.back();
  return (n >= '1' && n <= '8') ? n - '0' : 0;
}

std::string RelayMaskText(std::uint8_t mask) {
  std::string text;
  for (int relay = 1; relay <= kRelayMaxChannels; ++relay) {
    if ((mask & (1u << (relay - 1))) == 0) continue;
    text += text.empty() ? fmt::format("relay {}", relay) : fmt::format(", {}", relay);
  }
  if (text.empty()) return "no relay";
  if (text.find(',') != std::string::npos) text.insert(5, "s");
  return text;
}

}  // namespace rtcal::capture
