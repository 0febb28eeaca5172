#include "rtcal/capture/exposure_log.h"

#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
#include <utility>

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"

#include "file_io.h"

namespace rtcal::capture {
namespace {

constexpr const char* kMagic = "# rtcal exposure log v1";
constexpr const char* kColumns[] = {"counter",
                                    "image_id",
                                    "camera",
                                    "device_id",
                                    "channel",
                                    "submit_mono_ns",
                                    "complete_mono_ns",
                                    "realtime_ns",
                                    "release_mono_ns",
                                    "readback",
                                    "readback_mask",
                                    "exposure_mid_mono_ns",
                                    "exposure_earliest_mono_ns",
                                    "exposure_latest_mono_ns",
                                    "calibration"};
constexpr std::size_t kColumnCount = std::size(kColumns);

void CheckField(const std::string& value, const char* what) {
  if (value.empty() || value.find_first_of("\t\r\n") != std::string::npos) {
    throw InvalidArgumentError(what, "non-empty, without tabs or newlines", '"' + value + '"');
  }
}

std::string FormatRecord(const ExposureRecord& r) {
  const ExposureEvent& e = r.event;
  return fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:02x}\t{}\t{}\t{}\t{}\n", r.counter,
                     r.image_id, e.camera, e.device_id, e.channel, e.submit_ns, e.complete_ns,
                     e.realtime_ns, e.release_ns, ReadBackName(e.readback), e.readback_mask,
                     r.instant.mid_ns, r.instant.earliest_ns, r.instant.latest_ns,
                     r.instant.calibrated ? "calibrated" : "uncalibrated");
}

}  // namespace

ExposureRecord MakeExposureRecord(std::int64_t counter, std::string image_id,
                                  const ExposureEvent& event,
                                  const TriggerCalibration& calibration) {
  return {counter, std::move(image_id), event, calibration.Apply(event.camera, event.complete_ns)};
}

ExposureLog::ExposureLog(std::string path, int fd, std::int64_t next_counter)
    : path_(std::move(path)), fd_(fd), next_counter_(next_counter) {}

ExposureLog::ExposureLog(ExposureLog&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      next_counter_(other.next_counter_) {}

ExposureLog& ExposureLog::operator=(ExposureLog&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    next_counter_ = other.next_counter_;
  }
  return *this;
}

ExposureLog::~ExposureLog() {
  if (fd_ >= 0) ::close(fd_);
}

ExposureLog ExposureLog::Open(const std::string& path) {
  // A new file gets the header; an existing one is only ever appended to.
  int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  const bool created = fd >= 0;
  if (!created) {
    if (errno != EEXIST) throw internal::SystemError(fmt::format("create {}", path), errno);
    fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw internal::SystemError(fmt::format("open {} for appending", path), errno);
  }
  try {
    // One writer at a time: two programs appending would interleave their counters.
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      throw internal::SystemError(
          fmt::format("lock {} (is another rtcal_capture writing to it?)", path), errno);
    }
    if (created) {
      internal::WriteAll(fd, fmt::format("{}\n# {}\n", kMagic, fmt::join(kColumns, " ")), path);
      internal::Sync(fd, path);
      internal::SyncParentDirectory(path);
      return ExposureLog(path, fd, 1);
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size == 0) {
      throw InputError("an empty file is not an exposure log (remove it, or name another file)",
                       {path, 0, 0, ""});
    }
    const ExposureLogContents contents = ReadExposureLog(path);
    std::int64_t next = 1;
    for (const auto& r : contents.records) next = std::max(next, r.counter + 1);
    // A line torn by a crash must not run into the first new record.
    std::ifstream tail(path, std::ios::binary);
    tail.seekg(-1, std::ios::end);
    char last = '\n';
    if (tail.get(last) && last != '\n') {
      internal::WriteAll(fd, "\n", path);
      internal::Sync(fd, path);
    }
    return ExposureLog(path, fd, next);
  } catch (...) {
    ::close(fd);
    throw;
  }
}

void ExposureLog::UseCounter(std::int64_t counter) noexcept {
  // At the largest counter (which no log file holds: the reader refuses it) the next stays.
  if (counter >= next_counter_) {
    next_counter_ = counter < std::numeric_limits<std::int64_t>::max() ? counter + 1 : counter;
  }
}

void ExposureLog::Append(const ExposureRecord& record) {
  if (fd_ < 0) throw InvalidArgumentError("ExposureLog::Append on a moved-from log");
  CheckField(record.image_id, "image id");
  CheckField(record.event.camera, "camera");
  CheckField(record.event.device_id, "device id");
  // One write() per record: an append either lands whole or, torn by a crash, is recognised by
  // the reader as a short line.
  internal::WriteAll(fd_, FormatRecord(record), path_);
  internal::Sync(fd_, path_);
  UseCounter(record.counter);
}

ExposureLogContents ReadExposureLog(const std::string& path) {
  RequireRegularFile(path, "exposure log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the exposure log", {path, 0, 0, ""});
  ExposureLogContents contents;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      if (line != kMagic) {
        throw InputError(fmt::format("expected the header \"{}\", got \"{}\"", kMagic, line),
                         {path, 1, 0, ""});
      }
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    // Every record is written with its newline in one write(): a last line without one was cut
    // short, even when the cut fell inside its last field (a mask "f" of "ff" would parse).
    if (in.eof()) {
      contents.torn_lines.push_back(number);
      continue;
    }
    const std::vector<std::string> f = internal::SplitTabs(line);
    if (f.size() < kColumnCount) {
      contents.torn_lines.push_back(number);
      continue;
    }
    if (f.size() > kColumnCount) {
      throw InputError(
          fmt::format("expected {} tab-separated fields, got {}", kColumnCount, f.size()),
          {path, number, 0, ""});
    }
    auto fail = [&](std::size_t i, const char* expected) {
      throw InputError(fmt::format("expected {}, got \"{}\"", expected, f[i]),
                       {path, number, 0, kColumns[i]});
    };
    auto integer = [&](std::size_t i, int base = 10) {
      std::int64_t value = 0;
      const char* end = f[i].data() + f[i].size();
      const auto [ptr, ec] = std::from_chars(f[i].data(), end, value, base);
      if (f[i].empty() || ec != std::errc() || ptr != end) fail(i, "an integer");
      return value;
    };
    ExposureRecord r;
    r.counter = integer(0);
    // The next record's counter is one more: the largest int64 would leave it no room.
    if (r.counter == std::numeric_limits<std::int64_t>::max()) fail(0, "a counter below 2^63 − 1");
    r.image_id = f[1];
    r.event.camera = f[2];
    r.event.device_id = f[3];
    r.event.channel = static_cast<int>(integer(4));
    r.event.submit_ns = integer(5);
    r.event.complete_ns = integer(6);
    r.event.realtime_ns = integer(7);
    r.event.release_ns = integer(8);
    try {
      r.event.readback = ParseReadBack(f[9]);
    } catch (const InvalidArgumentError& e) {
      throw InputError(e.what(), {path, number, 0, kColumns[9]});
    }
    const std::int64_t mask = integer(10, 16);
    if (mask < 0 || mask > 0xFF) fail(10, "a relay mask 00..ff");
    r.event.readback_mask = static_cast<std::uint8_t>(mask);
    r.instant.mid_ns = integer(11);
    r.instant.earliest_ns = integer(12);
    r.instant.latest_ns = integer(13);
    if (f[14] != "calibrated" && f[14] != "uncalibrated") fail(14, "calibrated or uncalibrated");
    r.instant.calibrated = f[14] == "calibrated";
    contents.records.push_back(std::move(r));
  }
  if (number == 0) throw InputError("the exposure log is empty", {path, 0, 0, ""});
  return contents;
}

std::map<std::int64_t, std::vector<ExposureRecord>> GroupByExposure(
    const std::vector<ExposureRecord>& records) {
  std::map<std::int64_t, std::vector<ExposureRecord>> groups;
  for (const auto& r : records) groups[r.counter].push_back(r);
  return groups;
}

}  // namespace rtcal::capture
