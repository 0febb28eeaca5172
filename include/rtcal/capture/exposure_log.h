#pragma once

/// \file
/// The exposure log: one line per camera exposure, appended and fsync'ed before `Append` returns,
/// so that a crash loses no exposure that was reported as taken. A project lists the log to know
/// which images belong together: all records of one exposure counter were taken by one fire.
///
/// The file is text, tab-separated, one record a line after two header lines:
///
///     # rtcal exposure log v1
///     # counter image_id camera device_id channel submit_mono_ns complete_mono_ns realtime_ns ...
///
/// Columns: counter (1, 2, … across every run appending to the file), image id, camera, device id,
/// relay channel, CLOCK_MONOTONIC at submission and at completion of the switch-on, CLOCK_REALTIME
/// at submission, CLOCK_MONOTONIC at the switch-off completion (0: not released), read-back result
/// ("ok", "mismatch", "failed") and mask (two hex digits), then the exposure instant with its
/// interval after trigger calibration (mid, earliest, latest) and "calibrated" or "uncalibrated".
/// All times in ns. An existing log is never truncated: a new run appends.
///
///     auto log = rtcal::capture::ExposureLog::Open("exposures.tsv");
///     log.Append(record);                          // durable when it returns
///     auto listed = rtcal::capture::ReadExposureLog("exposures.tsv");
///     for (const auto& [counter, records] : rtcal::capture::GroupByExposure(listed.records)) ...

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/trigger_calibration.h"
#include "rtcal/export.h"

namespace rtcal::capture {

/// One line of the log.
struct ExposureRecord {
  std::int64_t counter = 0;  ///< Exposure counter; shared by the cameras of one fire.
  std::string image_id;      ///< Name of the image this exposure makes; no tabs or newlines.
  ExposureEvent event;
  ExposureInstant instant;  ///< After trigger calibration.
};

/// Builds the record of `event` for exposure `counter` with the calibration applied.
RTCAL_EXPORT ExposureRecord MakeExposureRecord(std::int64_t counter, std::string image_id,
                                               const ExposureEvent& event,
                                               const TriggerCalibration& calibration);

/// A log being written. Move-only; closes the file when destroyed.
class RTCAL_EXPORT ExposureLog {
 public:
  /// Opens `path` for appending, creating it (with the header, and its directory entry fsync'ed)
  /// when it does not exist. An existing log is read first to continue its counter; it must be a
  /// valid log (else `InputError`). The file is locked (flock) while the log is open: a second
  /// writer gets `DeviceError` EWOULDBLOCK. Throws `DeviceError` with errno when the system
  /// refuses.
  static ExposureLog Open(const std::string& path);

  ExposureLog(ExposureLog&& other) noexcept;
  ExposureLog& operator=(ExposureLog&& other) noexcept;
  ExposureLog(const ExposureLog&) = delete;
  ExposureLog& operator=(const ExposureLog&) = delete;
  ~ExposureLog();

  /// Appends one line with one write() and fsyncs; the record is durable when this returns.
  /// Throws `InvalidArgumentError` for an image id, camera or device id holding a tab or newline,
  /// and `DeviceError` with errno when writing or syncing fails.
  void Append(const ExposureRecord& record);

  /// The counter the next fire should use (1 for a new log, last + 1 otherwise).
  std::int64_t next_counter() const noexcept { return next_counter_; }
  /// Marks `counter` used (Append does so too).
  void UseCounter(std::int64_t counter) noexcept;
  const std::string& path() const noexcept { return path_; }

 private:
  ExposureLog(std::string path, int fd, std::int64_t next_counter);

  std::string path_;
  int fd_ = -1;
  std::int64_t next_counter_ = 1;
};

/// What `ReadExposureLog` found.
struct ExposureLogContents {
  std::vector<ExposureRecord> records;
  /// 1-based numbers of lines cut short (a write torn by a crash or power loss); they are left
  /// out of `records`.
  std::vector<int> torn_lines;
};

/// Reads a log. Throws `InputError` (file, line, field) for a missing file, a wrong header, or a
/// line with a bad value; a line with too few fields counts as torn, not as an error.
RTCAL_EXPORT ExposureLogContents ReadExposureLog(const std::string& path);

/// The records of each exposure counter, in file order: the images taken together.
RTCAL_EXPORT std::map<std::int64_t, std::vector<ExposureRecord>> GroupByExposure(
    const std::vector<ExposureRecord>& records);

}  // namespace rtcal::capture
