#include "file_io.h"

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

namespace rtcal::capture::internal {

DeviceError SystemError(const std::string& operation, int error_number) {
  const char* name = strerrorname_np(error_number);
  return DeviceError(operation, error_number, name != nullptr ? name : "E?",
                     std::strerror(error_number));
}

void WriteAll(int fd, std::string_view bytes, const std::string& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SystemError(fmt::format("write {}", path), errno);
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void Sync(int fd, const std::string& path) {
  if (::fsync(fd) != 0) throw SystemError(fmt::format("fsync {}", path), errno);
}

void SyncParentDirectory(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string directory =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw SystemError(fmt::format("open directory {}", directory), errno);
  const int r = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (r != 0) throw SystemError(fmt::format("fsync directory {}", directory), saved);
}

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(
        line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return fields;
}

}  // namespace rtcal::capture::internal
