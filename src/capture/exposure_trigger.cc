#include "rtcal/capture/exposure_trigger.h"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "rtcal/capture/relay_board.h"
#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"

#include "file_io.h"

namespace rtcal::capture {
namespace {

void KeepFirst(std::exception_ptr& first, std::exception_ptr error) {
  if (!first && error) first = std::move(error);
}

// Reads each board's state from a finished batch of StateTransfers (one per group, same order);
// nullopt-like: returns false when the read failed.
bool StateOf(UsbTransfer& t, RelayBoard& board, std::uint8_t& mask, std::exception_ptr& first) {
  if (t.error) {
    KeepFirst(first, t.error);
    return false;
  }
  if (t.data.size() < static_cast<std::size_t>(kRelayReportBytes)) {
    KeepFirst(first, std::make_exception_ptr(DeviceError(
                         fmt::format("GET_REPORT relay state on {}", board.Describe()),
                         static_cast<int>(UsbErrorCode::kIo), "LIBUSB_ERROR_IO",
                         fmt::format("short state report: {} of 8 bytes", t.data.size()))));
    return false;
  }
  mask = DecodeRelayState(t.data.data(), t.data.size()).mask;
  board.set_last_mask(mask);
  return true;
}

}  // namespace

// The exposure log's names of the read-back results, for writing and reading.
constexpr std::pair<ReadBack, const char*> kReadBackNames[] = {
    {ReadBack::kOk, "ok"}, {ReadBack::kMismatch, "mismatch"}, {ReadBack::kFailed, "failed"}};

const char* ReadBackName(ReadBack readback) noexcept {
  for (const auto& [value, name] : kReadBackNames) {
    if (value == readback) return name;
  }
  return "failed";
}

ReadBack ParseReadBack(const std::string& text) {
  for (const auto& [value, name] : kReadBackNames) {
    if (text == name) return value;
  }
  throw InvalidArgumentError("read-back result", "ok, mismatch or failed", '"' + text + '"');
}

void FireResult::Check() const {
  if (error) std::rethrow_exception(error);
}

ExposureTrigger::~ExposureTrigger() = default;

RelayTrigger::RelayTrigger(std::vector<TriggerChannel> channels, const RelayTriggerOptions& options,
                           const Reporter& reporter)
    : channels_(std::move(channels)), options_(options), reporter_(reporter) {
  if (channels_.empty()) throw InvalidArgumentError("channels", "at least one", "none");
  internal::RequireArgument(options_.pulse_us > 0, "pulse_us", "> 0", options_.pulse_us);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const TriggerChannel& c = channels_[i];
    if (c.board == nullptr)
      throw InvalidArgumentError("board of camera " + c.camera, "set", "null");
    if (c.camera.empty() || c.camera.find_first_of("\t\n\r") != std::string::npos) {
      throw InvalidArgumentError("camera name", "non-empty, without tabs or newlines",
                                 '"' + c.camera + '"');
    }
    if (c.channel < 1 || c.channel > c.board->channels()) {
      throw InvalidArgumentError(
          fmt::format("relay of camera {}", c.camera),
          fmt::format("in 1..{} on {}", c.board->channels(), c.board->Describe()),
          std::to_string(c.channel));
    }
    if (&c.board->transport() != &channels_.front().board->transport()) {
      throw InvalidArgumentError("every relay board of a trigger must be opened on one transport");
    }
    auto group = std::find_if(groups_.begin(), groups_.end(),
                              [&](const BoardGroup& g) { return g.board == c.board; });
    if (group == groups_.end()) {
      groups_.push_back({c.board, {}, 0, false});
      group = groups_.end() - 1;
    }
    const std::uint8_t bit = RelayBit(c.channel);
    if ((group->mask & bit) != 0) {
      throw InvalidArgumentError(fmt::format("relay {} of {}", c.channel, c.board->Describe()),
                                 "used by one camera", "used twice");
    }
    group->mask = static_cast<std::uint8_t>(group->mask | bit);
    group->channels.push_back(i);
  }
  for (BoardGroup& g : groups_) {
    g.all_relays = options_.use_all_relays_command && g.channels.size() > 1 &&
                   g.mask == AllRelaysMask(g.board->channels());
    if (g.channels.size() > 1 && !g.all_relays) {
      reporter_.Log(LogLevel::kInfo,
                    fmt::format("{}: {} switched by one command each, back to back (the dcttech "
                                "protocol has no mask command)",
                                g.board->Describe(), RelayMaskText(g.mask)));
    }
  }
}

RelayTrigger::~RelayTrigger() = default;

RelayTrigger::SwitchBatch RelayTrigger::Switches(bool on) {
  SwitchBatch batch;
  for (const BoardGroup& g : groups_) {
    if (g.all_relays) {
      batch.transfers.push_back(
          g.board->SwitchTransfer(on ? RelayCommand::kAllOn : RelayCommand::kAllOff));
      batch.channels.push_back(g.channels);
      continue;
    }
    for (std::size_t i : g.channels) {
      batch.transfers.push_back(g.board->SwitchTransfer(on ? RelayCommand::kOn : RelayCommand::kOff,
                                                        channels_[i].channel));
      batch.channels.push_back({i});
    }
  }
  return batch;
}

FireResult RelayTrigger::Fire() {
  FireResult result;
  UsbTransport& transport = channels_.front().board->transport();

  // Switch on: every board's commands in one batch, submitted back to back.
  std::vector<std::uint8_t> before;
  for (const BoardGroup& g : groups_) before.push_back(g.board->last_mask());
  SwitchBatch on_batch = Switches(true);
  std::vector<UsbTransfer>& on = on_batch.transfers;
  const auto& on_channels = on_batch.channels;
  const std::int64_t realtime_ns = RealtimeNowNs();
  transport.Run(on);

  // One event per channel whose switch-on was accepted; note which boards switched anything.
  std::vector<ExposureEvent> events(channels_.size());
  std::vector<bool> taken(channels_.size(), false);
  for (std::size_t k = 0; k < on.size(); ++k) {
    KeepFirst(result.error, on[k].error);
    if (on[k].error) continue;
    for (std::size_t i : on_channels[k]) {
      ExposureEvent& e = events[i];
      e.camera = channels_[i].camera;
      e.device_id = channels_[i].board->board_id();
      e.channel = channels_[i].channel;
      e.submit_ns = on[k].submit_ns;
      e.complete_ns = on[k].complete_ns;
      e.realtime_ns = realtime_ns;
      taken[i] = true;
    }
  }

  // Every board's state, read in one batch.
  auto read_states = [&] {
    std::vector<UsbTransfer> states;
    for (BoardGroup& g : groups_) states.push_back(g.board->StateTransfer());
    transport.Run(states);
    return states;
  };

  // Read back after switching on.
  std::vector<UsbTransfer> state = read_states();
  std::int64_t first_on_ns = 0;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    BoardGroup& g = groups_[gi];
    std::uint8_t expected = before[gi];
    for (std::size_t i : g.channels) {
      if (taken[i]) expected = static_cast<std::uint8_t>(expected | RelayBit(channels_[i].channel));
    }
    std::uint8_t mask = 0;
    const bool read = StateOf(state[gi], *g.board, mask, result.error);
    for (std::size_t i : g.channels) {
      if (!taken[i]) continue;
      ExposureEvent& e = events[i];
      if (first_on_ns == 0 || e.complete_ns < first_on_ns) first_on_ns = e.complete_ns;
      if (!read) continue;
      e.readback_mask = mask;
      e.readback = (mask & RelayBit(e.channel)) != 0 ? ReadBack::kOk : ReadBack::kMismatch;
    }
    if (read && mask != expected) {
      KeepFirst(result.error, std::make_exception_ptr(RelayMismatchError(
                                  g.board->board_id(), expected, mask, "switching on")));
    }
  }

  // Hold the pulse, then switch off everything this fire may have switched on, even after an
  // error: a relay left closed would keep the camera's release pressed.
  if (first_on_ns != 0) SleepUntilMonotonicNs(first_on_ns + options_.pulse_us * 1000);
  SwitchBatch off_batch = Switches(false);
  std::vector<UsbTransfer>& off = off_batch.transfers;
  const auto& off_channels = off_batch.channels;
  transport.Run(off);
  for (std::size_t k = 0; k < off.size(); ++k) {
    KeepFirst(result.error, off[k].error);
    if (off[k].error) continue;
    for (std::size_t i : off_channels[k]) events[i].release_ns = off[k].complete_ns;
  }

  std::vector<UsbTransfer> released = read_states();
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    BoardGroup& g = groups_[gi];
    std::uint8_t mask = 0;
    if (!StateOf(released[gi], *g.board, mask, result.error)) continue;
    if ((mask & g.mask) != 0) {
      KeepFirst(result.error, std::make_exception_ptr(RelayMismatchError(
                                  g.board->board_id(), static_cast<std::uint8_t>(mask & ~g.mask),
                                  mask, "switching off")));
    }
  }

  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (taken[i]) result.events.push_back(events[i]);
  }
  // Latest minus earliest of one time stamp over the events (0 without events).
  auto spread = [&result](std::int64_t ExposureEvent::*stamp) -> std::int64_t {
    if (result.events.empty()) return 0;
    const auto [earliest, latest] = std::minmax_element(
        result.events.begin(), result.events.end(),
        [stamp](const ExposureEvent& a, const ExposureEvent& b) { return a.*stamp < b.*stamp; });
    return (*latest).*stamp - (*earliest).*stamp;
  };
  result.skew_ns = spread(&ExposureEvent::complete_ns);
  result.submit_spread_ns = spread(&ExposureEvent::submit_ns);
  return result;
}

}  // namespace rtcal::capture
