#pragma once

/// \file
/// A dcttech "USBRelayN" HID relay board (1, 2, 4 or 8 relays) over a `UsbTransport`: discovery by
/// VID/PID, product string and board id, switching with read-back verification. The bytes on the
/// wire are built by relay_protocol.h.
///
///     auto transport = rtcal::capture::OpenLibusbTransport();
///     auto board = rtcal::capture::OpenRelayBoard(*transport, {"BITFT"});
///     board->Switch(rtcal::capture::RelayCommand::kOn, 1);   // reads back, throws on mismatch
///     board->Switch(rtcal::capture::RelayCommand::kOff, 1);
///
/// A relay is a dry contact wired to a camera's remote-release input; its operate/release time is
/// up to about 10 ms, which the per-camera trigger delay (trigger_calibration.h) absorbs.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rtcal/capture/relay_protocol.h"
#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"
#include "rtcal/export.h"

namespace rtcal::capture {

/// A board found by `FindRelayBoards`.
struct RelayBoardInfo {
  UsbDeviceInfo usb;
  std::string board_id;  ///< 5 characters; empty when the board could not be opened (see usb).
  int channels = 0;      ///< From the product string "USBRelayN".
};

/// Which board `OpenRelayBoard` opens. Empty members match any board.
struct RelaySelector {
  std::string board_id;  ///< Exact 5-character board id.
  std::string product;   ///< Exact product string, e.g. "USBRelay2".
};

struct RelayBoardOptions {
  int timeout_ms = 500;  ///< Timeout of each control transfer, > 0.
};

/// A read-back that disagreed with the command sent. `code()` is 0: the board answered, wrongly.
class RTCAL_EXPORT RelayMismatchError : public DeviceError {
 public:
  RelayMismatchError(const std::string& board_id, std::uint8_t expected_mask,
                     std::uint8_t actual_mask, const std::string& after);
  ~RelayMismatchError() override;

  std::uint8_t expected_mask() const noexcept { return expected_mask_; }
  std::uint8_t actual_mask() const noexcept { return actual_mask_; }

 private:
  std::uint8_t expected_mask_;
  std::uint8_t actual_mask_;
};

/// Every dcttech board attached (VID 0x16c0, PID 0x05df, product "USBRelay1".."USBRelay8"), each
/// opened briefly to read its board id. A board that cannot be opened (no permission, busy) is
/// listed with an empty board id and `usb.open_error` set. Throws `DeviceError` only when the
/// bus itself cannot be listed.
RTCAL_EXPORT std::vector<RelayBoardInfo> FindRelayBoards(UsbTransport& transport,
                                                         const RelayBoardOptions& options = {});

class RelayBoard;

/// Opens the one board `selector` picks. Throws `DeviceError`:
/// - `UsbErrorCode::kNotFound` when no board matches (the message lists the boards seen);
/// - `UsbErrorCode::kAccess` when the only matching boards cannot be opened for lack of
///   permission (see `UdevRuleHint`);
/// - `UsbErrorCode::kBusy` when another program holds it;
/// and `InvalidArgumentError` when several boards match and no board id was given.
RTCAL_EXPORT std::unique_ptr<RelayBoard> OpenRelayBoard(UsbTransport& transport,
                                                        const RelaySelector& selector,
                                                        const RelayBoardOptions& options = {});

/// One open board. Borrows the transport, which must outlive it.
class RTCAL_EXPORT RelayBoard {
 public:
  /// Takes an open device of a board with `channels` relays (1..8) and reads its state once (the
  /// board id). Throws `DeviceError` when that read fails.
  RelayBoard(UsbTransport& transport, std::unique_ptr<UsbDevice> device, int channels,
             const RelayBoardOptions& options = {});
  ~RelayBoard();
  RelayBoard(const RelayBoard&) = delete;
  RelayBoard& operator=(const RelayBoard&) = delete;

  const std::string& board_id() const noexcept { return board_id_; }
  int channels() const noexcept { return channels_; }
  /// "USBRelay2 BITFT (bus 1 port 1-2)".
  std::string Describe() const;
  UsbTransport& transport() const noexcept { return *transport_; }
  UsbDevice& device() const noexcept { return *device_; }
  const RelayBoardOptions& options() const noexcept { return options_; }
  /// The relay mask last read back (or, before any read, the mask read at opening).
  std::uint8_t last_mask() const noexcept { return last_mask_; }
  /// Records a mask read back through a batch of this board's `StateTransfer`s.
  void set_last_mask(std::uint8_t mask) noexcept { last_mask_ = mask; }

  /// A SET_REPORT transfer switching `relay` (1..channels; ignored for the all-relay commands),
  /// for running in a batch with other boards' transfers. Throws `InvalidArgumentError` for a
  /// relay the board does not have.
  UsbTransfer SwitchTransfer(RelayCommand command, int relay = 0);
  /// A GET_REPORT transfer reading the state; decode its data with `DecodeRelayState`.
  UsbTransfer StateTransfer();

  /// Reads the state now. Throws `DeviceError`.
  RelayState ReadState();
  /// Switches, reads the state back and checks it against the command. Returns the state read.
  /// Throws `DeviceError` for a failed transfer and `RelayMismatchError` when the read-back
  /// disagrees.
  RelayState Switch(RelayCommand command, int relay = 0);

 private:
  UsbTransport* transport_;
  std::unique_ptr<UsbDevice> device_;
  int channels_;
  RelayBoardOptions options_;
  std::string board_id_;
  std::uint8_t last_mask_ = 0;
};

}  // namespace rtcal::capture
