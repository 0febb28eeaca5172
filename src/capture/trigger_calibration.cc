#include "rtcal/capture/trigger_calibration.h"

#include <cmath>
#include <fstream>
#include <locale>
#include <sstream>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"

#include "file_io.h"

namespace rtcal::capture {
namespace {

constexpr const char* kHeader = "# rtcal trigger calibration v1: camera delay_us uncertainty_us";

}  // namespace

void TriggerCalibration::Set(const std::string& camera, const TriggerDelay& delay) {
  // A name is one field of a calibration line (white space separates them).
  if (camera.empty() || camera.find_first_of(" \t\r\n") != std::string::npos) {
    throw InvalidArgumentError("camera name", "non-empty, without white space", '"' + camera + '"');
  }
  internal::RequireArgument(delay.delay_ns >= 0, "delay_ns of camera " + camera, ">= 0",
                            delay.delay_ns);
  internal::RequireArgument(delay.uncertainty_ns >= 0, "uncertainty_ns of camera " + camera, ">= 0",
                            delay.uncertainty_ns);
  delays_[camera] = delay;
}

std::optional<TriggerDelay> TriggerCalibration::Find(const std::string& camera) const {
  const auto it = delays_.find(camera);
  if (it == delays_.end()) return std::nullopt;
  return it->second;
}

ExposureInstant TriggerCalibration::Apply(const std::string& camera,
                                          std::int64_t complete_ns) const {
  ExposureInstant instant{complete_ns, complete_ns, complete_ns, false};
  if (const auto delay = Find(camera)) {
    instant.mid_ns = complete_ns + delay->delay_ns;
    instant.earliest_ns = instant.mid_ns - delay->uncertainty_ns;
    instant.latest_ns = instant.mid_ns + delay->uncertainty_ns;
    instant.calibrated = true;
  }
  return instant;
}

TriggerCalibration TriggerCalibration::Load(const std::string& path) {
  RequireRegularFile(path, "trigger calibration file");
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the trigger calibration file", {path, 0, 0, ""});
  TriggerCalibration calibration;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    fields.imbue(std::locale::classic());  // numbers in the file's C form, whatever the host's
    std::string camera;
    if (!(fields >> camera)) continue;
    double delay_us = 0, uncertainty_us = 0;
    std::string extra;
    if (!(fields >> delay_us >> uncertainty_us) || (fields >> extra) || !std::isfinite(delay_us) ||
        !std::isfinite(uncertainty_us)) {
      throw InputError(
          fmt::format("expected \"camera delay_us uncertainty_us\" (two numbers), got \"{}\"",
                      line),
          {path, number, 0, ""});
    }
    if (delay_us < 0 || uncertainty_us < 0) {
      throw InputError(fmt::format("delay_us and uncertainty_us must be >= 0, got {} and {}",
                                   delay_us, uncertainty_us),
                       {path, number, 0, camera});
    }
    // A trigger delay is milliseconds at most; beyond an hour the number is a unit mistake, and
    // beyond ~9e12 µs the nanosecond count would not fit std::llround's long long.
    constexpr double kLongestDelayUs = 3.6e9;
    if (delay_us > kLongestDelayUs || uncertainty_us > kLongestDelayUs) {
      throw InputError(fmt::format("delay_us and uncertainty_us must be at most {:.0f} (an hour), "
                                   "got {} and {}",
                                   kLongestDelayUs, delay_us, uncertainty_us),
                       {path, number, 0, camera});
    }
    if (calibration.delays_.count(camera) != 0) {
      throw InputError(fmt::format("camera {} is calibrated twice", camera),
                       {path, number, 0, camera});
    }
    calibration.Set(camera, {std::llround(delay_us * 1000), std::llround(uncertainty_us * 1000)});
  }
  return calibration;
}

void TriggerCalibration::Save(const std::string& path) const {
  std::string text = std::string(kHeader) + "\n";
  for (const auto& [camera, delay] : delays_) {
    text += fmt::format("{}\t{:.3f}\t{:.3f}\n", camera, delay.delay_ns / 1000.0,
                        delay.uncertainty_ns / 1000.0);
  }
  WriteFileAtomically(path, text);
  internal::SyncParentDirectory(path);
}

}  // namespace rtcal::capture
