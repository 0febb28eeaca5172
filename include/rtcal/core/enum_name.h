#pragma once

/// \file
/// Names of enum values from a table, for the `…Name` functions:
///
///     const char* DotCentreMethodName(DotCentreMethod method) noexcept {
///       static constexpr const char* kNames[] = {"grey-centroid", "ellipse-fit"};
///       return EnumName<DotCentreMethod::kEllipseFit>(kNames, method, "unknown");
///     }
///
/// The table is indexed by the enum's values, which run 0, 1, … up to `Last`; a table of another
/// length does not compile, so that an enumerator added at the end cannot go unnamed.

#include <cstddef>

namespace rtcal {

/// `names[value]`, or `fallback` for a value outside the enum's range (one cast from a bad
/// integer).
template <auto Last, typename Enum, std::size_t N>
constexpr const char* EnumName(const char* const (&names)[N], Enum value,
                               const char* fallback) noexcept {
  static_assert(N == static_cast<std::size_t>(Last) + 1, "one name for each of the enum's values");
  const auto k = static_cast<std::size_t>(value);
  return k < N ? names[k] : fallback;
}

}  // namespace rtcal
