#include "rtcal/core/progress.h"

#include <iterator>

namespace rtcal {

const char* LogLevelName(LogLevel level) noexcept {
  // Indexed by LogLevel.
  static constexpr const char* kNames[] = {"debug", "info", "warning"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(LogLevel::kWarning) + 1);
  const auto k = static_cast<std::size_t>(level);
  return k < std::size(kNames) ? kNames[k] : "unknown";
}

void Reporter::Log(LogLevel level, std::string_view text) const {
  if (log_) log_(level, text);
}

ProgressAction Reporter::Report(const Progress& progress) const {
  return progress_ ? progress_(progress) : ProgressAction::kContinue;
}

}  // namespace rtcal
