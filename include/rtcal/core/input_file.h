#pragma once

/// \file
/// The check every reader makes before it opens a file a user named.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {

/// Throws `InputError` naming `path` unless it is a regular file (or a link to one): "cannot open
/// the <what>" when it is missing, "the <what> is a directory, not a file" and the like otherwise.
/// A directory fails inside parsers with stream errors they do not expect (libstdc++ throws
/// std::ios_base::failure through yaml-cpp) or reads as an empty file, and a FIFO or a device
/// (/dev/zero) can block a run or never end.
inline void RequireRegularFile(const std::filesystem::path& path, const char* what) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) {
    const bool missing = !error || error == std::errc::no_such_file_or_directory;
    throw InputError(
        fmt::format("cannot open the {}: {}", what, missing ? "no such file" : error.message()),
        {path.string(), 0, 0, ""});
  }
  if (!fs::is_regular_file(status)) {
    throw InputError(fmt::format("the {} is {}, not a file", what,
                                 fs::is_directory(status) ? "a directory" : "a special file"),
                     {path.string(), 0, 0, ""});
  }
}

/// The whole content of the regular file at `path` (checked by `RequireRegularFile`). Throws
/// `InputError` naming `path` when it cannot be opened or read.
inline std::string ReadRegularFile(const std::filesystem::path& path, const char* what) {
  RequireRegularFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("cannot open the {}: {}", what, std::strerror(errno)),
                     {path.string(), 0, 0, ""});
  }
  // Read at the size the file has now, in one piece (growing a string through an iterator
  // copies it a dozen times on the way), then whatever it gained since.
  std::error_code size_error;
  const std::uintmax_t size = std::filesystem::file_size(path, size_error);
  std::string bytes(size_error ? 0 : static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (!in.bad() && !in.eof()) bytes.append(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) {
    throw InputError(fmt::format("cannot read the {}: {}", what, std::strerror(errno)),
                     {path.string(), 0, 0, ""});
  }
  return bytes;
}

}  // namespace rtcal
