#pragma once

/// \file
/// The handedness a file states for its coordinate frame. The library works in right-handed
/// frames; a left-handed file frame (the Wild A-7 machine axes) is made right-handed at the io
/// boundary by negating y.

#include <string>

#include "rtcal/export.h"

namespace rtcal::io {

/// Handedness of the frame a file's coordinates are given in.
enum class Handedness { kRight, kLeft };

/// Parses "right" or "left"; throws `InvalidArgumentError` naming `what` otherwise.
RTCAL_EXPORT Handedness ParseHandedness(const std::string& text, const std::string& what);

/// "right" or "left", as files write it.
RTCAL_EXPORT const char* HandednessName(Handedness handedness) noexcept;

}  // namespace rtcal::io
