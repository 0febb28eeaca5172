#include "rtcal/core/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rtcal/core/error.h"

namespace rtcal {
namespace {

[[noreturn]] void ThrowWriteError(const std::filesystem::path& path, const char* step, int error) {
  throw OutputError(fmt::format("cannot write output ({}: {})", step, std::strerror(error)),
                    path.string());
}

// Closes the descriptor and removes the temporary file unless released, so that every early exit
// cleans up after itself.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  int fd_ = -1;
  bool released_ = false;
  const std::filesystem::path path_;
};

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  // mkstemp gives a unique name in the destination's directory, so the rename stays on one file
  // system and is atomic; std::filesystem has no equivalent.
  std::string pattern = path.string() + ".tmp-XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) ThrowWriteError(path, "create temporary file", errno);
  TemporaryFile temporary(pattern);
  temporary.fd_ = fd;
  ::fchmod(fd, 0644);  // mkstemp creates 0600; outputs are meant to be shared

  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      ThrowWriteError(path, "write", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0) ThrowWriteError(path, "fsync", errno);
  if (::close(fd) != 0) {
    temporary.fd_ = -1;
    ThrowWriteError(path, "close", errno);
  }
  temporary.fd_ = -1;
  if (::rename(pattern.c_str(), path.c_str()) != 0) ThrowWriteError(path, "rename", errno);
  temporary.released_ = true;
}

}  // namespace rtcal
