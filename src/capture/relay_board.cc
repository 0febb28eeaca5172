#include "rtcal/capture/relay_board.h"

#include <fmt/format.h>

#include "file_io.h"

namespace rtcal::capture {
namespace {

std::string CommandText(RelayCommand command, int relay) {
  switch (command) {
    case RelayCommand::kOn:
    case RelayCommand::kOff:
      return fmt::format("relay {} {}", relay, command == RelayCommand::kOn ? "on" : "off");
    case RelayCommand::kAllOn:
      return "all relays on";
    case RelayCommand::kAllOff:
      return "all relays off";
  }
  return "?";
}

DeviceError CodedError(const std::string& operation, UsbErrorCode code, const char* name,
                       const std::string& text) {
  return DeviceError(operation, static_cast<int>(code), name, text);
}

}  // namespace

RelayMismatchError::RelayMismatchError(const std::string& board_id, std::uint8_t expected_mask,
                                       std::uint8_t actual_mask, const std::string& after)
    : DeviceError(fmt::format(
          "read-back mismatch on relay board {} after {}: expected {} on (mask 0x{:02X}), the "
          "board reports {} on (mask 0x{:02X})",
          board_id, after, RelayMaskText(expected_mask), expected_mask, RelayMaskText(actual_mask),
          actual_mask)),
      expected_mask_(expected_mask),
      actual_mask_(actual_mask) {}
RelayMismatchError::~RelayMismatchError() = default;

RelayBoard::RelayBoard(UsbTransport& transport, std::unique_ptr<UsbDevice> device, int channels,
                       const RelayBoardOptions& options)
    : transport_(&transport), device_(std::move(device)), channels_(channels), options_(options) {
  if (!device_) throw InvalidArgumentError("device", "an open device", "null");
  internal::RequireArgument(channels >= 1 && channels <= kRelayMaxChannels, "channels", "in 1..8",
                            channels);
  internal::RequireArgument(options_.timeout_ms > 0, "timeout_ms", "> 0", options_.timeout_ms);
  const RelayState state = ReadState();
  board_id_ = state.board_id;
}

RelayBoard::~RelayBoard() = default;

std::string RelayBoard::Describe() const {
  const UsbDeviceInfo& usb = device_->info();
  return fmt::format("{} {} (bus {} port {})", usb.product.empty() ? "relay board" : usb.product,
                     board_id_.empty() ? "?" : board_id_, usb.bus, usb.port_path);
}

UsbTransfer RelayBoard::SwitchTransfer(RelayCommand command, int relay) {
  if ((command == RelayCommand::kOn || command == RelayCommand::kOff) &&
      (relay < 1 || relay > channels_)) {
    throw InvalidArgumentError("relay", fmt::format("in 1..{} on {}", channels_, Describe()),
                               std::to_string(relay));
  }
  const RelayReport report = EncodeRelaySwitch(command, relay);
  return UsbTransfer::ControlOut(*device_, kRelaySetReport, {report.begin(), report.end()},
                                 options_.timeout_ms,
                                 fmt::format("SET_REPORT {}", CommandText(command, relay)));
}

UsbTransfer RelayBoard::StateTransfer() {
  return UsbTransfer::ControlIn(*device_, kRelayGetReport, kRelayReportBytes, options_.timeout_ms,
                                "GET_REPORT relay state");
}

RelayState RelayBoard::ReadState() {
  UsbTransfer t = StateTransfer();
  transport_->RunOne(t);
  if (t.data.size() < static_cast<std::size_t>(kRelayReportBytes)) {
    throw CodedError(fmt::format("GET_REPORT relay state on {}", device_->info().Describe()),
                     UsbErrorCode::kIo, "LIBUSB_ERROR_IO",
                     fmt::format("short state report: {} of 8 bytes", t.data.size()));
  }
  RelayState state = DecodeRelayState(t.data.data(), t.data.size());
  last_mask_ = state.mask;
  return state;
}

RelayState RelayBoard::Switch(RelayCommand command, int relay) {
  const std::uint8_t before = last_mask_;
  UsbTransfer t = SwitchTransfer(command, relay);
  transport_->RunOne(t);
  const RelayState state = ReadState();
  const std::uint8_t expected = ExpectedRelayMask(before, {command, relay}, channels_);
  if (state.mask != expected) {
    throw RelayMismatchError(board_id_, expected, state.mask, CommandText(command, relay));
  }
  return state;
}

std::vector<RelayBoardInfo> FindRelayBoards(UsbTransport& transport,
                                            const RelayBoardOptions& options) {
  std::vector<RelayBoardInfo> boards;
  for (UsbDeviceInfo& usb : transport.List({kDcttechVendorId, kDcttechProductId, {}, {}})) {
    RelayBoardInfo board;
    board.channels = RelayChannelsFromProduct(usb.product);
    if (usb.open_error == 0 && board.channels == 0) continue;  // another V-USB device
    if (usb.open_error == 0) {
      try {
        if (UsbDevice* open = transport.FindOpen(usb)) {
          // Open here already: ask through that handle rather than opening it again.
          UsbTransfer t = UsbTransfer::ControlIn(*open, kRelayGetReport, kRelayReportBytes,
                                                 options.timeout_ms, "GET_REPORT relay state");
          transport.RunOne(t);
          board.board_id = DecodeRelayState(t.data.data(), t.data.size()).board_id;
        } else {
          RelayBoard open_board(transport, transport.Open(usb), board.channels, options);
          board.board_id = open_board.board_id();
        }
      } catch (const Error& e) {  // a DeviceError, or a short state report
        const auto* device_error = dynamic_cast<const DeviceError*>(&e);
        usb.open_error = device_error != nullptr && device_error->code() != 0
                             ? device_error->code()
                             : static_cast<int>(UsbErrorCode::kIo);
        usb.open_error_text = e.what();
      }
    }
    board.usb = std::move(usb);
    boards.push_back(std::move(board));
  }
  return boards;
}

std::unique_ptr<RelayBoard> OpenRelayBoard(UsbTransport& transport, const RelaySelector& selector,
                                           const RelayBoardOptions& options) {
  const std::vector<RelayBoardInfo> boards = FindRelayBoards(transport, options);
  std::vector<const RelayBoardInfo*> matching;
  std::vector<const RelayBoardInfo*> inaccessible;
  std::string seen;
  for (const RelayBoardInfo& board : boards) {
    if (board.usb.open_error != 0) {
      if (selector.product.empty() || board.usb.product.empty() ||
          board.usb.product == selector.product) {
        inaccessible.push_back(&board);
      }
      seen +=
          fmt::format("\n  {} (cannot open: {})", board.usb.Describe(), board.usb.open_error_text);
      continue;
    }
    seen += fmt::format("\n  {} board id {}", board.usb.Describe(), board.board_id);
    if (!selector.product.empty() && board.usb.product != selector.product) continue;
    if (!selector.board_id.empty() && board.board_id != selector.board_id) continue;
    matching.push_back(&board);
  }
  const std::string wanted = fmt::format(
      "dcttech relay board{}{}",
      selector.product.empty() ? "" : fmt::format(" \"{}\"", selector.product),
      selector.board_id.empty() ? "" : fmt::format(" with board id {}", selector.board_id));
  if (matching.empty()) {
    if (!inaccessible.empty()) {
      const auto code = static_cast<UsbErrorCode>(inaccessible.front()->usb.open_error);
      if (code == UsbErrorCode::kAccess) {
        throw CodedError(fmt::format("open {}", wanted), code, "LIBUSB_ERROR_ACCESS",
                         fmt::format("access denied (insufficient permissions) to {}",
                                     inaccessible.front()->usb.Describe()));
      }
    }
    throw CodedError(fmt::format("find {}", wanted), UsbErrorCode::kNotFound,
                     "LIBUSB_ERROR_NOT_FOUND",
                     boards.empty() ? std::string("no dcttech relay board (16c0:05df) is attached")
                                    : "none of the attached boards matches:" + seen);
  }
  if (matching.size() > 1) {
    throw InvalidArgumentError(fmt::format("{} boards match the {}; name one by its board id:{}",
                                           matching.size(), wanted, seen));
  }
  const RelayBoardInfo& board = *matching.front();
  if (board.usb.open_here) {
    throw CodedError(fmt::format("open {}", board.usb.Describe()), UsbErrorCode::kBusy,
                     "LIBUSB_ERROR_BUSY", "the board is open already in this program");
  }
  return std::make_unique<RelayBoard>(transport, transport.Open(board.usb), board.channels,
                                      options);
}

}  // namespace rtcal::capture
