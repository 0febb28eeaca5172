#pragma once

// A relative precision as reports write it: "1 : 412,000", N to three significant digits with
// thousands grouped (the study and range reports share it).

#include <cmath>
#include <string>

#include <fmt/format.h>

namespace rtcal {

inline std::string OneIn(double n) {
  const double rounded = [&] {
    if (!(n > 0.0) || !std::isfinite(n)) return 0.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(n)) - 2.0);
    return std::round(n / magnitude) * magnitude;
  }();
  std::string digits = fmt::format("{:.0f}", rounded);
  for (int k = static_cast<int>(digits.size()) - 3; k > 0; k -= 3) digits.insert(k, ",");
  return "1 : " + digits;
}

}  // namespace rtcal
