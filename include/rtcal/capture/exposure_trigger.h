#pragma once

/// \file
/// Exposure triggers: one interface, `ExposureTrigger`, for everything that makes one or several
/// cameras expose at once, and `RelayTrigger`, which does it with dcttech relay boards.
///
/// Simultaneous (stereo) exposure, best first:
/// - several cameras on one board, all its relays: one "all on" command, so no host or bus skew
///   between the channels;
/// - several cameras on one board, some of its relays: the dcttech protocol has no mask command,
///   so one command per relay, all submitted back to back in one batch (skew of the order of a
///   USB frame, measured and reported);
/// - cameras on two or more boards: one command per board, submitted back to back as
///   asynchronous transfers, and the host-side skew between their completions measured.
///
///     rtcal::capture::RelayTrigger trigger({{"left", board.get(), 1}, {"right", board.get(), 2}},
///                                          {/*pulse_us=*/100'000});
///     rtcal::capture::FireResult fired = trigger.Fire();
///     fired.Check();  // rethrows a device error after the exposures that happened were recorded
///
/// Times are CLOCK_MONOTONIC nanoseconds (intervals, ordering) plus one CLOCK_REALTIME stamp per
/// fire (wall clock, EXIF). The true exposure instant is the switch-on completion plus the
/// camera's trigger delay (trigger_calibration.h).

#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"

namespace rtcal::capture {

class RelayBoard;

/// What reading the relay state back after switching on showed.
enum class ReadBack {
  kOk,        ///< The relay reads as switched.
  kMismatch,  ///< The board answered, but the relay reads as not switched.
  kFailed,    ///< The read itself failed (see FireResult::error).
};

/// "ok", "mismatch" or "failed".
RTCAL_EXPORT const char* ReadBackName(ReadBack readback) noexcept;
/// The inverse of ReadBackName; throws `InvalidArgumentError` for any other text.
RTCAL_EXPORT ReadBack ParseReadBack(const std::string& text);

/// One camera's exposure: the trigger command for its channel was accepted by the device.
struct ExposureEvent {
  std::string camera;            ///< Camera name as configured.
  std::string device_id;         ///< Trigger device identity (a relay board's 5-character id).
  int channel = 0;               ///< Relay 1..8.
  std::int64_t submit_ns = 0;    ///< CLOCK_MONOTONIC just before the switch-on was submitted.
  std::int64_t complete_ns = 0;  ///< CLOCK_MONOTONIC at the switch-on completion.
  std::int64_t realtime_ns = 0;  ///< CLOCK_REALTIME just before submission (ns since 1970 UTC).
  std::int64_t release_ns = 0;   ///< CLOCK_MONOTONIC at the switch-off completion; 0 if not.
  ReadBack readback = ReadBack::kFailed;  ///< State read after switching on.
  std::uint8_t readback_mask = 0;         ///< The board's relay mask read after switching on.
};

/// The outcome of one `ExposureTrigger::Fire`.
struct RTCAL_EXPORT FireResult {
  /// One event per camera whose trigger command was accepted, in configuration order. Cameras
  /// whose command failed have none: they did not expose.
  std::vector<ExposureEvent> events;
  /// Spread of the switch-on completions over all events (max - min), ns: the host-side skew.
  std::int64_t skew_ns = 0;
  /// Spread of the submissions over all events, ns.
  std::int64_t submit_spread_ns = 0;
  /// Null when every camera fired, read back as expected and was released. Else the first
  /// `DeviceError` (a `RelayMismatchError` for a read-back that disagreed).
  std::exception_ptr error;

  /// Rethrows `error` when set.
  void Check() const;
};

/// Something that exposes one or more cameras at once.
class RTCAL_EXPORT ExposureTrigger {
 public:
  virtual ~ExposureTrigger();

  /// Exposes every camera once, as simultaneously as the hardware allows. Device faults are
  /// returned in `FireResult::error`, after the exposures that did happen were put in `events`;
  /// throws only for misuse (`InvalidArgumentError`).
  virtual FireResult Fire() = 0;
};

/// One camera wired to one relay.
struct TriggerChannel {
  std::string camera;           ///< Name used in the exposure log; no tabs or newlines.
  RelayBoard* board = nullptr;  ///< Borrowed; must outlive the trigger.
  int channel = 1;              ///< Relay 1..board->channels().
};

struct RelayTriggerOptions {
  /// How long a relay stays closed, from the switch-on completion to the switch-off submission,
  /// in µs (> 0). Long enough for the camera to see the release: tens of ms for most.
  std::int64_t pulse_us = 100'000;
  /// Use one "all on"/"all off" command when the cameras of a board use all its relays.
  bool use_all_relays_command = true;
};

/// Relay-board trigger for one or more cameras on one or more dcttech boards, all opened on the
/// same transport. Each Fire: switch-on commands for every board submitted back to back; state
/// read back from every board; wait `pulse_us`; switch-off commands; state read back again.
class RTCAL_EXPORT RelayTrigger : public ExposureTrigger {
 public:
  /// Throws `InvalidArgumentError` for no channel, a null board, a relay the board lacks, the
  /// same relay twice, boards on different transports, a camera name with a tab or newline, or
  /// pulse_us <= 0.
  RelayTrigger(std::vector<TriggerChannel> channels, const RelayTriggerOptions& options = {},
               const Reporter& reporter = {});
  ~RelayTrigger() override;

  FireResult Fire() override;

 private:
  struct BoardGroup {
    RelayBoard* board = nullptr;
    std::vector<std::size_t> channels;  // indices into channels_
    std::uint8_t mask = 0;
    bool all_relays = false;
  };

  // One batch of switch commands for every board, and per transfer the channels it switches.
  struct SwitchBatch {
    std::vector<UsbTransfer> transfers;
    std::vector<std::vector<std::size_t>> channels;
  };
  SwitchBatch Switches(bool on);

  std::vector<TriggerChannel> channels_;
  std::vector<BoardGroup> groups_;
  RelayTriggerOptions options_;
  Reporter reporter_;
};

}  // namespace rtcal::capture
