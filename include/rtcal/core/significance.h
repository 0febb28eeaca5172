#pragma once

/// \file
/// The one domain of a significance level α, wherever a file or a caller gives one: the data
/// snooping and χ² levels of an adjustment, a surface fit's snooping, a deflection analysis, a
/// range evaluation.

#include <string>

#include <fmt/format.h>

namespace rtcal {

/// The smallest level a test may be given: below it 1 − α/2 rounds to 1 and the critical value
/// Φ⁻¹(1 − α/2) cannot be computed (a snooping level of 1e-300 failed only after the whole fit,
/// as "probability must be in (0, 1), got 1"); no test is that strict.
inline constexpr double kSmallestSignificanceLevel = 1e-12;

/// True when kSmallestSignificanceLevel ≤ `alpha` < `upper` (0.5 for a level, 1 for a power).
inline bool IsSignificanceLevel(double alpha, double upper = 0.5) {
  return alpha >= kSmallestSignificanceLevel && alpha < upper;
}

/// "in [1e-12, 0.5)": the domain `IsSignificanceLevel` accepts, for messages.
inline std::string SignificanceLevelDomain(double upper = 0.5) {
  return fmt::format("in [{:g}, {:g})", kSmallestSignificanceLevel, upper);
}

/// What a data-snooping significance level α is the level of — the bundle adjustment's w-tests
/// and the surface fits' tests of their points alike.
enum class SnoopingLevel {
  /// Each two-sided test (Baarda's classical rule). A blunder-free set of n tested observations
  /// then loses about α·n good ones: 2 of 2,000 at α = 0.001, 1,000 of a dish's 10⁶ points.
  kPerTest,
  /// All tests of a round together: each test is made at Šidák's 1 − (1 − α)^(1/n) for the n
  /// tested observations, so that a blunder-free set of any size loses none with probability
  /// 1 − α (the tests treated as independent; correlated ones make it conservative). The minimal
  /// detectable blunder grows with it (√(2 ln n) roughly).
  kFamily,
};

/// "test" or "family", as files spell the level.
inline const char* SnoopingLevelName(SnoopingLevel level) {
  return level == SnoopingLevel::kFamily ? "family" : "test";
}

}  // namespace rtcal
