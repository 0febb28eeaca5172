#pragma once

/// \file
/// The library's version at run time. The same numbers are available at compile time as
/// RTCAL_VERSION_MAJOR/MINOR/PATCH from "rtcal/version_config.h", and to CMake through the
/// installed rtcalConfigVersion.cmake.

#include "rtcal/export.h"
#include "rtcal/version_config.h"

namespace rtcal {

/// "MAJOR.MINOR.PATCH" of the library actually linked (which may differ from the headers compiled
/// against when a shared library was swapped).
RTCAL_EXPORT const char* VersionString() noexcept;

}  // namespace rtcal
