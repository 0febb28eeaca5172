#include "rtcal/core/units.h"

#include <iterator>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {
namespace {

struct UnitEntry {
  const char* symbol;
  double metres;
};

// Indexed by LengthUnit. (A value outside the enumeration has none: 0 m, symbol "?".)
constexpr UnitEntry kUnits[] = {
    {"m", kMetre}, {"mm", kMillimetre}, {"um", kMicrometre}, {"ft", kFoot}, {"in", kInch}};
static_assert(std::size(kUnits) == static_cast<std::size_t>(LengthUnit::kInches) + 1,
              "one entry per LengthUnit");

}  // namespace

double MetresPer(LengthUnit unit) noexcept {
  const auto k = static_cast<std::size_t>(unit);
  return k < std::size(kUnits) ? kUnits[k].metres : 0.0;
}

const char* LengthUnitSymbol(LengthUnit unit) noexcept {
  const auto k = static_cast<std::size_t>(unit);
  return k < std::size(kUnits) ? kUnits[k].symbol : "?";
}

LengthUnit ParseLengthUnit(std::string_view symbol, std::string_view what) {
  if (symbol == "\xC2\xB5m") return LengthUnit::kMicrometres;  // "µm", the other spelling
  for (int k = 0; k < static_cast<int>(std::size(kUnits)); ++k) {
    if (symbol == kUnits[k].symbol) return static_cast<LengthUnit>(k);
  }
  throw InvalidArgumentError(std::string(what), "one of m, mm, um, ft, in",
                             fmt::format("'{}'", symbol));
}

}  // namespace rtcal
