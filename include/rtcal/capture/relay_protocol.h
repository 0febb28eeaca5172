#pragma once

/// \file
/// The byte protocol of the dcttech "USBRelayN" HID relay boards (1, 2, 4 or 8 relays), with no
/// USB in it: pure functions that build and parse the 8-byte feature reports. The boards answer on
/// endpoint 0 only; `relay_board.h` sends these reports over a `UsbDevice`.
///
/// Wire facts (VID 0x16c0, PID 0x05df, a shared V-USB id, hence the product-string check):
/// - switch: control OUT, bmRequestType 0x20 (class, device, out), bRequest 0x09 (SET_REPORT),
///   wValue 0x0300 (feature report, no report id), wIndex 0, 8 bytes: byte 0 = 0xFF on / 0xFD off
///   with byte 1 = relay 1..8, or byte 0 = 0xFE all on / 0xFC all off;
/// - state: control IN, bmRequestType 0xA0, bRequest 0x01 (GET_REPORT), wValue 0x0300, 8 bytes:
///   bytes 0..4 the board id (5 printable characters), byte 7 the relay bit mask (bit 0 = relay 1).
///
///     auto on = rtcal::capture::EncodeRelaySwitch(rtcal::capture::RelayCommand::kOn, 2);
///     // transfer kRelaySetReport with `on` as payload, then kRelayGetReport and
///     auto state = rtcal::capture::DecodeRelayState(reply);  // state.board_id, state.mask

#include <array>
#include <cstdint>
#include <string>

#include "rtcal/export.h"

namespace rtcal::capture {

inline constexpr std::uint16_t kDcttechVendorId = 0x16c0;
inline constexpr std::uint16_t kDcttechProductId = 0x05df;
/// Product strings are "USBRelay" followed by the channel count: "USBRelay1" … "USBRelay8".
inline constexpr const char* kDcttechProductPrefix = "USBRelay";
/// Length of every report, in and out.
inline constexpr int kRelayReportBytes = 8;
/// Length of a board id (bytes 0..4 of the state report).
inline constexpr int kRelayBoardIdChars = 5;
/// Most relays a board has.
inline constexpr int kRelayMaxChannels = 8;

/// The control setup of one request (the 8-byte USB setup packet less wLength).
struct ControlSetup {
  std::uint8_t request_type = 0;  ///< bmRequestType.
  std::uint8_t request = 0;       ///< bRequest.
  std::uint16_t value = 0;        ///< wValue.
  std::uint16_t index = 0;        ///< wIndex.
};

/// SET_REPORT (feature, no report id) to the device: carries a switch command.
inline constexpr ControlSetup kRelaySetReport{0x20, 0x09, 0x0300, 0};
/// GET_REPORT (feature, no report id) from the device: returns the state report.
inline constexpr ControlSetup kRelayGetReport{0xA0, 0x01, 0x0300, 0};

using RelayReport = std::array<std::uint8_t, kRelayReportBytes>;

enum class RelayCommand {
  kOn,      ///< One relay on (byte 0 = 0xFF).
  kOff,     ///< One relay off (byte 0 = 0xFD).
  kAllOn,   ///< Every relay on (byte 0 = 0xFE); the relay number is ignored.
  kAllOff,  ///< Every relay off (byte 0 = 0xFC); the relay number is ignored.
};

/// A switch command decoded from a report (what a board, or an emulated one, receives).
struct RelaySwitch {
  RelayCommand command = RelayCommand::kOff;
  int relay = 0;  ///< 1..8 for kOn/kOff, 0 for the all-relay commands.
};

inline bool operator==(const RelaySwitch& a, const RelaySwitch& b) {
  return a.command == b.command && a.relay == b.relay;
}
inline bool operator!=(const RelaySwitch& a, const RelaySwitch& b) { return !(a == b); }

/// A decoded state report.
struct RelayState {
  std::string board_id;   ///< Bytes 0..4; non-printable bytes are kept as they are.
  std::uint8_t mask = 0;  ///< Bit r-1 set when relay r is on.
};

/// Builds the SET_REPORT payload of `command`. `relay` (1..8) is required for kOn/kOff and ignored
/// for the all-relay commands. Throws `InvalidArgumentError` for a relay outside 1..8.
RTCAL_EXPORT RelayReport EncodeRelaySwitch(RelayCommand command, int relay = 0);

/// Parses a SET_REPORT payload. Throws `InvalidArgumentError` when byte 0 is not one of the four
/// commands or a single-relay command names a relay outside 1..8.
RTCAL_EXPORT RelaySwitch DecodeRelaySwitch(const RelayReport& report);

/// Parses a GET_REPORT reply of `length` bytes at `data`. Throws `InvalidArgumentError` when fewer
/// than 8 bytes came back.
RTCAL_EXPORT RelayState DecodeRelayState(const std::uint8_t* data, std::size_t length);

/// Builds a state report (the inverse of DecodeRelayState; for emulated boards and tests). Throws
/// `InvalidArgumentError` unless `board_id` has exactly 5 characters.
RTCAL_EXPORT RelayReport EncodeRelayState(const std::string& board_id, std::uint8_t mask);

/// The relay mask a board must report after `command` when it reported `before` (bits of relays a
/// board does not have, above `channels`, are left out by the all-relay commands).
RTCAL_EXPORT std::uint8_t ExpectedRelayMask(std::uint8_t before, const RelaySwitch& command,
                                            int channels);

/// The mask with only `relay` (1..8) set. Throws `InvalidArgumentError` outside 1..8.
RTCAL_EXPORT std::uint8_t RelayBit(int relay);

/// The mask of all relays of a board with `channels` relays (1..8).
RTCAL_EXPORT std::uint8_t AllRelaysMask(int channels);

/// The channel count in a product string "USBRelayN" (N in 1..8); 0 when `product` is not one.
RTCAL_EXPORT int RelayChannelsFromProduct(const std::string& product);

/// "relays 1, 3" style text of a mask, for messages; "no relay" for 0.
RTCAL_EXPORT std::string RelayMaskText(std::uint8_t mask);

}  // namespace rtcal::capture
