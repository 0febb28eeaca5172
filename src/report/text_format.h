#pragma once

// How the reports write numbers: one place for a value with its σ, fixed decimals, significant
// digits and the dash of a missing value (private to the report modules).

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace rtcal::report::detail {

inline std::string Dash() { return "–"; }

/// Value with its standard error, the value to the σ's second significant digit.
inline std::string WithSigma(double value, double sigma) {
  if (!std::isfinite(value)) return Dash();
  if (!(std::isfinite(sigma) && sigma > 0)) return fmt::format("{:.6g}", value);
  const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), 0, 12);
  return fmt::format("{:.{}f} ± {:.{}f}", value, decimals, sigma, decimals);
}

inline std::string Fixed(double value, int decimals) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : Dash();
}

/// The decimals that resolve `resolution_m` in a unit of `metres_per_unit` metres, at most `most`.
inline int DecimalsResolving(double resolution_m, double metres_per_unit, int most) {
  return std::clamp(static_cast<int>(std::ceil(std::log10(metres_per_unit / resolution_m) - 1e-9)),
                    0, most);
}

inline std::string Sig(double value, int digits = 3) {
  return std::isfinite(value) ? fmt::format("{:.{}g}", value, digits) : Dash();
}

}  // namespace rtcal::report::detail
