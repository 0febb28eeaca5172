#pragma once

// Private helpers of the capture module for durable file output.

#include <string>
#include <string_view>
#include <vector>

#include "rtcal/core/error.h"

namespace rtcal::capture::internal {

/// A DeviceError for a failed system call: errno's value, symbolic name and description.
DeviceError SystemError(const std::string& operation, int error_number);

/// Writes all of `bytes` to `fd` (looping over short writes and EINTR); throws SystemError.
void WriteAll(int fd, std::string_view bytes, const std::string& path);

/// fsync(fd); throws SystemError.
void Sync(int fd, const std::string& path);

/// fsyncs the directory holding `path`, so that a new or renamed entry survives a crash.
void SyncParentDirectory(const std::string& path);

/// Splits `line` at tabs.
std::vector<std::string> SplitTabs(const std::string& line);

}  // namespace rtcal::capture::internal
