#pragma once

/// \file
/// Trigger timing calibration: for each camera, the delay from the trigger command's completion
/// on the host to the middle of the exposure (relay operate time + the camera's shutter lag), and
/// its uncertainty. Measured once per camera (e.g. by photographing a running millisecond clock)
/// and stored in a small text file:
///
///     # rtcal trigger calibration v1: camera delay_us uncertainty_us
///     left   62000   3000
///     right  58500   2500
///
/// The exposure instant of a logged exposure is then `complete_ns + delay`, known within
/// `[complete_ns + delay - uncertainty, complete_ns + delay + uncertainty]`.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "rtcal/export.h"

namespace rtcal::capture {

/// One camera's trigger delay.
struct TriggerDelay {
  std::int64_t delay_ns = 0;        ///< Completion of the switch-on → mid-exposure, ns (>= 0).
  std::int64_t uncertainty_ns = 0;  ///< Half-width of the interval the true delay lies in, ns.
};

/// An exposure instant with its interval, CLOCK_MONOTONIC ns.
struct ExposureInstant {
  std::int64_t mid_ns = 0;
  std::int64_t earliest_ns = 0;
  std::int64_t latest_ns = 0;
  bool calibrated = false;  ///< False: no delay known, mid = earliest = latest = completion.
};

/// The per-camera delays.
class RTCAL_EXPORT TriggerCalibration {
 public:
  /// Sets (or replaces) the delay of `camera`. Throws `InvalidArgumentError` for a negative delay
  /// or uncertainty, or a camera name that is empty or holds white space.
  void Set(const std::string& camera, const TriggerDelay& delay);
  /// The delay of `camera`, if calibrated.
  std::optional<TriggerDelay> Find(const std::string& camera) const;
  const std::map<std::string, TriggerDelay>& delays() const noexcept { return delays_; }

  /// The exposure instant of `camera` for a switch-on that completed at `complete_ns`.
  ExposureInstant Apply(const std::string& camera, std::int64_t complete_ns) const;

  /// Reads a calibration file (format above; '#' starts a comment, values in µs, decimals
  /// allowed). Throws `InputError` naming file and line for anything malformed, or a missing
  /// file.
  static TriggerCalibration Load(const std::string& path);
  /// Writes the file through a temporary and a rename, fsync'ed, so that a crash leaves either the
  /// old or the new file (`rtcal::WriteFileAtomically`). Throws `InputError` naming the path and
  /// the system's reason when it cannot be written.
  void Save(const std::string& path) const;

 private:
  std::map<std::string, TriggerDelay> delays_;
};

}  // namespace rtcal::capture
