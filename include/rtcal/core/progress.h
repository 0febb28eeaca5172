#pragma once

/// \file
/// How the library reports what it is doing: log messages and progress of long work.
///
/// The library never prints. A caller that wants to see messages or progress installs callbacks in
/// a `Reporter` and hands it to the long-running functions (bundle adjustment, Monte Carlo studies,
/// surface fits on large point sets). A default-constructed `Reporter` discards everything, so
/// passing one costs nothing.
///
///     rtcal::Reporter reporter;
///     reporter.OnLog([](rtcal::LogLevel level, std::string_view text) {
///       std::cerr << text << '\n';
///     });
///     reporter.OnProgress([](const rtcal::Progress& p) {
///       std::cerr << p.stage << ' ' << p.done << '/' << p.total << '\n';
///       return rtcal::ProgressAction::kContinue;
///     });
///
/// Callbacks run on the thread that calls into rtcal. A callback must not throw; if it does, the
/// exception propagates out of the rtcal call that invoked it and that call's results are lost.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "rtcal/export.h"

namespace rtcal {

enum class LogLevel { kDebug, kInfo, kWarning };

/// "debug", "info" or "warning".
RTCAL_EXPORT const char* LogLevelName(LogLevel level) noexcept;

/// One step of a long computation.
struct Progress {
  std::string_view stage;    ///< Short stage name: "bundle adjustment", "monte carlo".
  std::int64_t done = 0;     ///< Steps completed (iterations, trials, points).
  std::int64_t total = 0;    ///< Steps expected; 0 when the total is not known in advance.
  std::string_view message;  ///< Optional detail, e.g. "cost 1.234e-03".
};

/// A progress callback's answer: go on, or stop the computation as soon as it is safe. A stopped
/// computation returns what it has with its summary saying it was cancelled.
enum class ProgressAction { kContinue, kCancel };

/// The callbacks a caller installs. Cheap to copy; thread-compatible (one instance per thread of
/// use).
class RTCAL_EXPORT Reporter {
 public:
  using LogCallback = std::function<void(LogLevel, std::string_view)>;
  using ProgressCallback = std::function<ProgressAction(const Progress&)>;

  Reporter() = default;

  /// Installs (or, with an empty function, removes) the log callback.
  void OnLog(LogCallback callback) { log_ = std::move(callback); }
  /// Installs (or, with an empty function, removes) the progress callback.
  void OnProgress(ProgressCallback callback) { progress_ = std::move(callback); }

  /// Passes a message to the log callback; does nothing when none is installed.
  void Log(LogLevel level, std::string_view text) const;
  /// Passes a progress step to the progress callback and returns its answer; `kContinue` when no
  /// callback is installed.
  ProgressAction Report(const Progress& progress) const;

 private:
  LogCallback log_;
  ProgressCallback progress_;
};

}  // namespace rtcal
