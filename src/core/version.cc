#include "rtcal/core/version.h"

namespace rtcal {

const char* VersionString() noexcept { return RTCAL_VERSION_STRING; }

}  // namespace rtcal
