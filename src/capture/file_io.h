#pragma once

// Private helpers of the capture module: durable file output, and argument checks.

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

/// Throws `InvalidArgumentError` "`name` must be `expected`, got `value`" unless `ok`.
template <typename Integer>
void RequireArgument(bool ok, const std::string& name, const char* expected, Integer value) {
  if (!ok) throw InvalidArgumentError(name, expected, std::to_string(value));
}

}  // namespace rtcal::capture::internal
