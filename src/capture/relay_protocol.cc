#include "rtcal/capture/relay_protocol.h"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "rtcal/core/error.h"

#include "file_io.h"

namespace rtcal::capture {
namespace {

// The command byte (byte 0 of the report) of each command.
struct CommandByte {
  RelayCommand command;
  std::uint8_t byte;
};
constexpr CommandByte kCommandBytes[] = {{RelayCommand::kOn, 0xFF},
                                         {RelayCommand::kOff, 0xFD},
                                         {RelayCommand::kAllOn, 0xFE},
                                         {RelayCommand::kAllOff, 0xFC}};

// On and off name their relay in byte 1; the all-relay commands leave it 0.
bool NamesRelay(RelayCommand command) {
  return command == RelayCommand::kOn || command == RelayCommand::kOff;
}

void CheckRelay(int relay) {
  internal::RequireArgument(relay >= 1 && relay <= kRelayMaxChannels, "relay", "in 1..8", relay);
}

}  // namespace

std::uint8_t RelayBit(int relay) {
  CheckRelay(relay);
  return static_cast<std::uint8_t>(1u << (relay - 1));
}

std::uint8_t AllRelaysMask(int channels) {
  internal::RequireArgument(channels >= 1 && channels <= kRelayMaxChannels, "channels", "in 1..8",
                            channels);
  return static_cast<std::uint8_t>((1u << channels) - 1u);
}

RelayReport EncodeRelaySwitch(RelayCommand command, int relay) {
  RelayReport report{};
  for (const CommandByte& c : kCommandBytes) {
    if (c.command == command) report[0] = c.byte;
  }
  if (NamesRelay(command)) {
    CheckRelay(relay);
    report[1] = static_cast<std::uint8_t>(relay);
  }
  return report;
}

RelaySwitch DecodeRelaySwitch(const RelayReport& report) {
  const auto known = std::find_if(std::begin(kCommandBytes), std::end(kCommandBytes),
                                  [&](const CommandByte& c) { return c.byte == report[0]; });
  if (known == std::end(kCommandBytes)) {
    throw InvalidArgumentError("relay command byte 0", "0xFF, 0xFD, 0xFE or 0xFC",
                               fmt::format("0x{:02X}", report[0]));
  }
  RelaySwitch decoded;
  decoded.command = known->command;
  if (NamesRelay(decoded.command)) {
    CheckRelay(report[1]);
    decoded.relay = report[1];
  }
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
