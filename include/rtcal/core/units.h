#pragma once

/// \file
/// Units. Inside rtcal every length is in metres and every angle in radians; files and reports say
/// their units and are converted here, at the io boundary. The constants are exact by definition
/// (the international foot of 1959 is 0.3048 m exactly).

#include <string>
#include <string_view>

#include "rtcal/export.h"

namespace rtcal {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double kMetre = 1.0;
inline constexpr double kMillimetre = 1e-3;
inline constexpr double kMicrometre = 1e-6;
inline constexpr double kFoot = 0.3048;  // international foot (1959), exact
inline constexpr double kInch = 0.0254;  // exact
inline constexpr double kRadian = 1.0;
inline constexpr double kDegree = kPi / 180.0;
inline constexpr double kArcSecond = kDegree / 3600.0;
inline constexpr double kGon = kPi / 200.0;
inline constexpr double kSpeedOfLight = 299792458.0;  // m/s, exact (SI)

/// A length unit as files name it.
enum class LengthUnit { kMetres, kMillimetres, kMicrometres, kFeet, kInches };

/// Metres per one `unit`.
RTCAL_EXPORT double MetresPer(LengthUnit unit) noexcept;

/// The unit's symbol as files write it: "m", "mm", "um", "ft", "in".
RTCAL_EXPORT const char* LengthUnitSymbol(LengthUnit unit) noexcept;

/// Parses a symbol ("m", "mm", "um" or "µm", "ft", "in"). Throws `InvalidArgumentError` naming the
/// accepted symbols when `symbol` is none of them; `what` names the field for the message.
RTCAL_EXPORT LengthUnit ParseLengthUnit(std::string_view symbol, std::string_view what = "unit");

}  // namespace rtcal
