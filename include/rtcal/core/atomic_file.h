#pragma once

/// \file
/// Nothing lost: every output rtcal writes goes to a temporary file beside its destination, is
/// flushed to disk, and is then renamed over the destination in one step. A crash or an error part
/// way leaves the earlier file intact (and at worst a stray `*.tmp-*` file beside it).

#include <filesystem>
#include <string_view>

#include "rtcal/export.h"

namespace rtcal {

/// Writes `content` to `path` atomically (temporary file in the same directory, fsync, rename).
/// The directory must exist. Throws `OutputError` naming the path and the operating system's reason
/// when the file cannot be written; the destination is then left as it was.
RTCAL_EXPORT void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace rtcal
