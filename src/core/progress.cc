#include "rtcal/core/progress.h"

#include "rtcal/core/enum_name.h"

namespace rtcal {

const char* LogLevelName(LogLevel level) noexcept {
  static constexpr const char* kNames[] = {"debug", "info", "warning"};
  return EnumName<LogLevel::kWarning>(kNames, level, "unknown");
}

void Reporter::Log(LogLevel level, std::string_view text) const {
  if (log_) log_(level, text);
}

ProgressAction Reporter::Report(const Progress& progress) const {
  return progress_ ? progress_(progress) : ProgressAction::kContinue;
}

}  // namespace rtcal
