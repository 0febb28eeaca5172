#pragma once

/// \file
/// A sequence of exposures at a fixed interval (the dynamic-deflection case: n stereo pairs while
/// the structure moves), logged as it goes.
///
///     rtcal::capture::SequenceOptions options;
///     options.count = 20;
///     options.interval_us = 500'000;
///     auto summary = rtcal::capture::RunSequence(trigger, log, calibration, options, reporter);
///
/// Every exposure that a fire reports as taken is appended (and fsync'ed) to the log before the
/// next fire, and before a device error ends the sequence: a sequence cut off by an unplugged
/// board, a timeout or a mismatch leaves a log of exactly the exposures that happened.

#include <cstdint>
#include <string>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/trigger_calibration.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"

namespace rtcal::capture {

struct SequenceOptions {
  int count = 1;                 ///< Fires, >= 1.
  std::int64_t interval_us = 0;  ///< Start-to-start interval of fires in µs, >= 0 (0: no wait).
  /// Image ids are "<prefix><counter, 4 digits>-<camera>": "img0007-left".
  std::string image_prefix = "img";
};

struct SequenceSummary {
  int fires = 0;                   ///< Fires done (each exposing every camera that could).
  int records = 0;                 ///< Records appended to the log.
  bool cancelled = false;          ///< The progress callback asked to stop.
  std::int64_t max_skew_ns = 0;    ///< Largest host-side skew of one fire.
  std::int64_t first_counter = 0;  ///< Counter of the first fire (0 if none).
};

/// Fires `options.count` times, `options.interval_us` apart (measured on CLOCK_MONOTONIC from the
/// first fire's start, so delays do not accumulate; a late fire is not made up for), appending
/// every exposure to `log`. After each fire `reporter.Report` gets stage "capture sequence" with
/// done/total; kCancel stops the sequence. A fire's device error is rethrown after its exposures
/// were logged. Throws `InvalidArgumentError` for a count < 1 or a negative interval.
RTCAL_EXPORT SequenceSummary RunSequence(ExposureTrigger& trigger, ExposureLog& log,
                                         const TriggerCalibration& calibration,
                                         const SequenceOptions& options,
                                         const Reporter& reporter = {});

}  // namespace rtcal::capture
