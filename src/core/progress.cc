#include "rtcal/core/progress.h"

namespace rtcal {

const char* LogLevelName(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarning:
      return "warning";
  }
  return "unknown";
}

void Reporter::Log(LogLevel level, std::string_view text) const {
  if (log_) log_(level, text);
}

ProgressAction Reporter::Report(const Progress& progress) const {
  return progress_ ? progress_(progress) : ProgressAction::kContinue;
}

}  // namespace rtcal
