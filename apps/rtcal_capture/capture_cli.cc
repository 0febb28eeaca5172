#include "capture_cli.h"

#include <map>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <time.h>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/capture/exposure_sequence.h"
#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/libusb_transport.h"
#include "rtcal/capture/relay_board.h"
#include "rtcal/capture/trigger_calibration.h"
#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"
#include "rtcal/core/version.h"

#include "exit_codes.h"
#include "run_guarded.h"

namespace rtcal::app {
namespace {

using capture::UsbErrorCode;

constexpr const char* kProgram = "rtcal_capture";

constexpr const char* kFooter =
    "Cameras are given as NAME=BOARD:RELAY (BOARD is the relay board's 5-character id, as\n"
    "`rtcal_capture list` shows it) or NAME=RELAY when --board names the board or only one is\n"
    "attached. Every exposure is appended (fsync'ed) to the exposure log, which is never\n"
    "truncated.\n\n"
    "Exit codes:\n"
    "  0   success\n"
    "  2   usage error (bad command line)\n"
    "  3   bad input (malformed exposure log or calibration file)\n"
    "  5   device error (no relay board, permission denied, unplugged, timeout, read-back)\n"
    "  70  internal error (a bug in rtcal; please report it)\n";

struct CameraSpec {
  std::string camera;
  std::string board_id;  // empty: --board, or the only board
  int relay = 0;
};

struct Options {
  std::string board;
  std::vector<std::string> cameras;
  int timeout_ms = 500;
  double pulse_ms = 100;
  std::string log_path = "exposures.tsv";
  std::string calibration_path;
  std::string image_prefix = "img";
  int count = 1;
  double interval_ms = 0;
  bool verbose = false;
};

// A usage error found after CLI11's parse.
struct UsageError {
  std::string message;
};

CameraSpec ParseCamera(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw UsageError{
        fmt::format("--camera expects NAME=BOARD:RELAY or NAME=RELAY, got \"{}\"", text)};
  }
  CameraSpec spec;
  spec.camera = text.substr(0, equals);
  std::string rest = text.substr(equals + 1);
  const std::size_t colon = rest.find(':');
  if (colon != std::string::npos) {
    spec.board_id = rest.substr(0, colon);
    rest = rest.substr(colon + 1);
  }
  try {
    std::size_t used = 0;
    spec.relay = std::stoi(rest, &used);
    if (used != rest.size()) throw std::invalid_argument(rest);
  } catch (const std::exception&) {
    throw UsageError{
        fmt::format("--camera {}: the relay must be a number 1..8, got \"{}\"", spec.camera, rest)};
  }
  if (spec.relay < 1 || spec.relay > capture::kRelayMaxChannels) {
    throw UsageError{
        fmt::format("--camera {}: the relay must be 1..8, got {}", spec.camera, spec.relay)};
  }
  return spec;
}

std::string FormatRealtime(std::int64_t realtime_ns) {
  const time_t seconds = static_cast<time_t>(realtime_ns / 1'000'000'000);
  tm utc{};
  gmtime_r(&seconds, &utc);
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03}Z", utc, (realtime_ns / 1'000'000) % 1000);
}

double Ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

// What the user should do about a device fault, beyond the error itself.
std::string Advice(const DeviceError& e, const Options& options) {
  switch (static_cast<UsbErrorCode>(e.code())) {
    case UsbErrorCode::kAccess:
      return fmt::format("permission denied opening the relay board.\n{}", capture::UdevRuleHint());
    case UsbErrorCode::kNotFound:
      return "no matching dcttech USB relay board: plug one in (lsusb shows 16c0:05df), and "
             "check the board id with `rtcal_capture list`.";
    case UsbErrorCode::kNoDevice:
      return "the relay board was unplugged.";
    case UsbErrorCode::kTimeout:
      return fmt::format(
          "the relay board did not answer within {} ms: re-plug it, or raise --timeout-ms.",
          options.timeout_ms);
    case UsbErrorCode::kBusy:
      return "another program holds the relay board; close it and try again.";
    default:
      break;
  }
  if (dynamic_cast<const capture::RelayMismatchError*>(&e) != nullptr) {
    return "the board's relay state disagrees with the command sent: check the board and its "
           "wiring.";
  }
  return {};
}

class Session {
 public:
  Session(const Options& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err) {
    reporter_.OnLog([this](LogLevel level, std::string_view text) {
      if (level == LogLevel::kWarning || options_.verbose) {
        fmt::print(err_, "{}: {}: {}\n", kProgram, LogLevelName(level), text);
      }
    });
  }

  capture::UsbTransport& transport() {
    if (!transport_) transport_ = capture::OpenLibusbTransport({}, reporter_);
    return *transport_;
  }

  int List() {
    const auto boards = capture::FindRelayBoards(transport(), {options_.timeout_ms});
    if (boards.empty()) {
      throw DeviceError("list relay boards", static_cast<int>(UsbErrorCode::kNotFound),
                        "LIBUSB_ERROR_NOT_FOUND", "no dcttech relay board (16c0:05df) is attached");
    }
    fmt::print(out_, "{:<8} {:<10} {:>6}  {:<10} {}\n", "board", "product", "relays", "port",
               "status");
    bool denied = false;
    for (const auto& b : boards) {
      const bool ok = b.usb.open_error == 0;
      denied = denied || b.usb.open_error == static_cast<int>(UsbErrorCode::kAccess);
      fmt::print(out_, "{:<8} {:<10} {:>6}  {:<10} {}\n", ok ? b.board_id : "?",
                 b.usb.product.empty() ? "?" : b.usb.product, b.channels, b.usb.port_path,
                 ok ? "ok" : b.usb.open_error_text);
    }
    if (denied) fmt::print(err_, "{}: {}\n", kProgram, capture::UdevRuleHint());
    return kExitSuccess;
  }

  int Fire(std::size_t cameras_required, const char* what) {
    std::vector<CameraSpec> specs = Specs();
    if (cameras_required != 0 && specs.size() != cameras_required) {
      throw UsageError{fmt::format("{} needs exactly {} --camera, got {}", what, cameras_required,
                                   specs.size())};
    }
    auto trigger = MakeTrigger(specs);
    auto log = capture::ExposureLog::Open(options_.log_path);
    const auto calibration = Calibration();
    capture::SequenceOptions sequence;
    sequence.count = options_.count;
    sequence.interval_us = static_cast<std::int64_t>(options_.interval_ms * 1000.0);
    sequence.image_prefix = options_.image_prefix;

    int done = 0;
    Reporter progress = reporter_;
    progress.OnProgress([&](const Progress& p) {
      done = static_cast<int>(p.done);
      if (options_.count > 1) fmt::print(out_, "{}/{}: {}\n", p.done, p.total, p.message);
      return ProgressAction::kContinue;
    });
    const std::int64_t first_counter = log.next_counter();
    try {
      const auto summary = capture::RunSequence(*trigger, log, calibration, sequence, progress);
      PrintLogged(first_counter);
      fmt::print(out_, "{} exposure{} of {} camera{} logged to {}", summary.fires,
                 summary.fires == 1 ? "" : "s", specs.size(), specs.size() == 1 ? "" : "s",
                 options_.log_path);
      if (specs.size() > 1)
        fmt::print(out_, "; largest host-side skew {:.3f} ms", Ms(summary.max_skew_ns));
      fmt::print(out_, "\n");
    } catch (const DeviceError& e) {
      // Whatever was taken is in the log already; say how far the sequence got.
      if (options_.count > 1) {
        fmt::print(err_,
                   "{}: sequence cut off after {} of {} exposures; the exposures taken are in {}\n",
                   kProgram, done, options_.count, options_.log_path);
      }
      throw;
    }
    return kExitSuccess;
  }

  int ListLog(const std::string& path) {
    const auto contents = capture::ReadExposureLog(path);
    for (int line : contents.torn_lines) {
      fmt::print(err_, "{}: warning: {}: line {} is cut short (a write torn by a crash); skipped\n",
                 kProgram, path, line);
    }
    for (const auto& [counter, records] : capture::GroupByExposure(contents.records)) {
      fmt::print(out_, "exposure {}:", counter);
      for (const auto& r : records) {
        fmt::print(out_, " {} ({} {} relay {}, read-back {})", r.image_id, r.event.camera,
                   r.event.device_id, r.event.channel, capture::ReadBackName(r.event.readback));
      }
      fmt::print(out_, "\n");
    }
    return kExitSuccess;
  }

 private:
  std::vector<CameraSpec> Specs() const {
    if (options_.cameras.empty()) throw UsageError{"give at least one --camera NAME=BOARD:RELAY"};
    std::vector<CameraSpec> specs;
    for (const auto& text : options_.cameras) specs.push_back(ParseCamera(text));
    return specs;
  }

  capture::TriggerCalibration Calibration() const {
    if (options_.calibration_path.empty()) return {};
    return capture::TriggerCalibration::Load(options_.calibration_path);
  }

  // The board of a camera, opened once however the cameras name it: boards are kept by their
  // real id, so "-c A=BITFT:1 -c B=2" (B on the only board, unnamed) shares one open device
  // instead of opening BITFT twice.
  capture::RelayBoard& Board(const std::string& id) {
    const std::string key = id.empty() ? options_.board : id;
    if (key.empty() && unnamed_board_) return *unnamed_board_;
    auto it = boards_.find(key);
    if (it != boards_.end()) return *it->second;
    std::unique_ptr<capture::RelayBoard> opened =
        capture::OpenRelayBoard(transport(), {key, ""}, {options_.timeout_ms});
    const std::string real_id = opened->board_id();
    it = boards_.find(real_id);
    if (it == boards_.end()) {
      reporter_.Log(LogLevel::kInfo, fmt::format("opened {}", opened->Describe()));
      it = boards_.emplace(real_id, std::move(opened)).first;
    }  // else: the unnamed board is one already open; the second handle closes here
    if (key.empty()) unnamed_board_ = it->second.get();
    return *it->second;
  }

  std::unique_ptr<capture::RelayTrigger> MakeTrigger(const std::vector<CameraSpec>& specs) {
    // Cameras without a board id use the only board attached. When others name boards, find
    // that board's id before anything is opened, so that a board named by one camera and
    // implied by another is opened once (a second handle on an open device may be refused).
    bool unnamed = false, named = false;
    for (const auto& spec : specs) (spec.board_id.empty() ? unnamed : named) = true;
    std::string implied = options_.board;
    if (implied.empty() && unnamed && named) {
      const auto attached = capture::FindRelayBoards(transport(), {options_.timeout_ms});
      if (attached.size() == 1) implied = attached.front().board_id;
    }
    std::vector<capture::TriggerChannel> channels;
    for (const auto& spec : specs) {
      channels.push_back(
          {spec.camera, &Board(spec.board_id.empty() ? implied : spec.board_id), spec.relay});
    }
    capture::RelayTriggerOptions trigger;
    trigger.pulse_us = static_cast<std::int64_t>(options_.pulse_ms * 1000.0);
    return std::make_unique<capture::RelayTrigger>(std::move(channels), trigger, reporter_);
  }

  void PrintLogged(std::int64_t first_counter) {
    if (options_.count > 1) return;  // a sequence printed its progress
    for (const auto& r : capture::ReadExposureLog(options_.log_path).records) {
      if (r.counter < first_counter) continue;
      fmt::print(
          out_,
          "exposure {}: {} ({} relay {} on board {}), read-back {}, switch-on took {:.3f} ms, "
          "{}\n",
          r.counter, r.image_id, r.event.camera, r.event.channel, r.event.device_id,
          capture::ReadBackName(r.event.readback), Ms(r.event.complete_ns - r.event.submit_ns),
          FormatRealtime(r.event.realtime_ns));
    }
  }

  const Options& options_;
  std::ostream& out_;
  std::ostream& err_;
  Reporter reporter_;
  std::unique_ptr<capture::UsbTransport> transport_;  // outlives boards_: declared first
  std::map<std::string, std::unique_ptr<capture::RelayBoard>> boards_;  // by real board id
  capture::RelayBoard* unnamed_board_ = nullptr;  // the board a camera without an id uses
};

void AddFiringOptions(CLI::App& command, Options& options) {
  command.add_option("-c,--camera", options.cameras, "camera as NAME=BOARD:RELAY or NAME=RELAY");
  command.add_option("-b,--board", options.board, "board id for cameras given as NAME=RELAY");
  command.add_option("--pulse-ms", options.pulse_ms, "how long each relay stays closed, ms")
      ->check(CLI::PositiveNumber);
  command.add_option("--log", options.log_path, "exposure log to append to");
  command.add_option("--calibration", options.calibration_path,
                     "trigger delays (camera delay_us uncertainty_us per line)");
  command.add_option("--image-prefix", options.image_prefix, "image ids are PREFIX0001-CAMERA");
}

}  // namespace

int RunCaptureCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Options options;
  CLI::App app{fmt::format("rtcal_capture {}: trigger camera exposures through USB relay boards "
                           "and keep the exposure log",
                           VersionString()),
               kProgram};
  app.set_version_flag("--version", std::string("rtcal_capture ") + VersionString());
  app.footer(kFooter);
  app.require_subcommand(0, 1);  // none: the help, as rtcal_ba gives it
  app.fallthrough();             // --timeout-ms and --verbose also after the subcommand
  app.add_option("--timeout-ms", options.timeout_ms, "timeout of every USB transfer, ms")
      ->check(CLI::PositiveNumber);
  app.add_flag("-v,--verbose", options.verbose, "say what is being done");

  CLI::App* list = app.add_subcommand("list", "list the attached relay boards");
  CLI::App* fire = app.add_subcommand("fire", "expose one camera once");
  AddFiringOptions(*fire, options);
  CLI::App* stereo = app.add_subcommand("stereo", "expose two cameras at once");
  AddFiringOptions(*stereo, options);
  CLI::App* sequence =
      app.add_subcommand("sequence", "expose the cameras N times at a fixed interval");
  AddFiringOptions(*sequence, options);
  sequence->add_option("-n,--count", options.count, "number of exposures")
      ->required()
      ->check(CLI::PositiveNumber);
  sequence->add_option("--interval-ms", options.interval_ms, "start-to-start interval, ms")
      ->check(CLI::NonNegativeNumber);
  std::string log_to_list;
  CLI::App* show = app.add_subcommand("log", "list an exposure log, grouped by exposure");
  show->add_option("file", log_to_list, "the exposure log")->required();

  std::vector<std::string> reversed(args.rbegin(), args.rend() - (args.empty() ? 0 : 1));
  if (const auto exit_code = ParseCommandLine(
          app, [&] { app.parse(reversed); }, out, err)) {
    return *exit_code;
  }

  Session session(options, out, err);
  try {
    if (list->parsed()) return session.List();
    if (show->parsed()) return session.ListLog(log_to_list);
    if (fire->parsed()) return session.Fire(1, "fire");
    if (stereo->parsed()) return session.Fire(2, "stereo");
    if (sequence->parsed()) return session.Fire(0, "sequence");
    out << app.help();
    return kExitSuccess;
  } catch (const UsageError& e) {
    fmt::print(err, "{}: usage error: {}\n", kProgram, e.message);
    return kExitUsage;
  } catch (const DeviceError& e) {
    fmt::print(err, "{}: device error: {}\n", kProgram, e.what());
    const std::string advice = Advice(e, options);
    if (!advice.empty()) fmt::print(err, "{}: {}\n", kProgram, advice);
    return kExitDeviceError;
  }
}

}  // namespace rtcal::app
