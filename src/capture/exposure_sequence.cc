#include "rtcal/capture/exposure_sequence.h"

#include <algorithm>

#include <fmt/format.h>

#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"

#include "file_io.h"

namespace rtcal::capture {
SequenceSummary RunSequence(ExposureTrigger& trigger, ExposureLog& log,
                            const TriggerCalibration& calibration, const SequenceOptions& options,
                            const Reporter& reporter) {
  internal::RequireArgument(options.count >= 1, "count", ">= 1", options.count);
  internal::RequireArgument(options.interval_us >= 0, "interval_us", ">= 0", options.interval_us);
  if (options.image_prefix.find_first_of("\t\r\n") != std::string::npos) {
    throw InvalidArgumentError("image_prefix", "without tabs or newlines",
                               '"' + options.image_prefix + '"');
  }
  SequenceSummary summary;
  const std::int64_t start_ns = MonotonicNowNs();
  for (int i = 0; i < options.count; ++i) {
    if (i > 0 && options.interval_us > 0)
      SleepUntilMonotonicNs(start_ns + i * options.interval_us * 1000);
    const std::int64_t counter = log.next_counter();
    FireResult fired = trigger.Fire();
    if (!fired.events.empty()) {
      if (summary.first_counter == 0) summary.first_counter = counter;
      log.UseCounter(counter);
      ++summary.fires;
    }
    for (const ExposureEvent& event : fired.events) {
      log.Append(MakeExposureRecord(
          counter, fmt::format("{}{:04}-{}", options.image_prefix, counter, event.camera), event,
          calibration));
      ++summary.records;
    }
    summary.max_skew_ns = std::max(summary.max_skew_ns, fired.skew_ns);
    fired.Check();
    const std::string message =
        fmt::format("exposure {} ({} camera{}, skew {} us)", counter, fired.events.size(),
                    fired.events.size() == 1 ? "" : "s", fired.skew_ns / 1000);
    if (reporter.Report({"capture sequence", i + 1, options.count, message}) ==
        ProgressAction::kCancel) {
      summary.cancelled = i + 1 < options.count;
      break;
    }
  }
  return summary;
}

}  // namespace rtcal::capture
