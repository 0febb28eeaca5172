#include "rtcal/core/units.h"

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {

double MetresPer(LengthUnit unit) noexcept {
  switch (unit) {
    case LengthUnit::kMetres:
      return kMetre;
    case LengthUnit::kMillimetres:
      return kMillimetre;
    case LengthUnit::kMicrometres:
      return kMicrometre;
    case LengthUnit::kFeet:
      return kFoot;
    case LengthUnit::kInches:
      return kInch;
  }
  return 0.0;
}

const char* LengthUnitSymbol(LengthUnit unit) noexcept {
  switch (unit) {
    case LengthUnit::kMetres:
      return "m";
    case LengthUnit::kMillimetres:
      return "mm";
    case LengthUnit::kMicrometres:
      return "um";
    case LengthUnit::kFeet:
      return "ft";
    case LengthUnit::kInches:
      return "in";
  }
  return "?";
}

LengthUnit ParseLengthUnit(std::string_view symbol, std::string_view what) {
  if (symbol == "m") return LengthUnit::kMetres;
  if (symbol == "mm") return LengthUnit::kMillimetres;
  if (symbol == "um" || symbol == "\xC2\xB5m") return LengthUnit::kMicrometres;
  if (symbol == "ft") return LengthUnit::kFeet;
  if (symbol == "in") return LengthUnit::kInches;
  throw InvalidArgumentError(std::string(what), "one of m, mm, um, ft, in",
                             fmt::format("'{}'", symbol));
}

}  // namespace rtcal
