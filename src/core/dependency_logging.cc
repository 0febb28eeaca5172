#include "rtcal/core/dependency_logging.h"

#include <mutex>

#include <glog/logging.h>

namespace rtcal {

void QuietDependencyLogging() noexcept {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) FLAGS_minloglevel = google::GLOG_FATAL;
  });
}

}  // namespace rtcal
