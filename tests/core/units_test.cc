#include "rtcal/core/units.h"

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

namespace rtcal {
namespace {

TEST(Units, DefinitionsAreExact) {
  // The 1959 international yard and pound agreement: 1 ft = 12 in = 0.3048 m exactly.
  EXPECT_DOUBLE_EQ(kFoot, 12 * kInch);
  EXPECT_EQ(MetresPer(LengthUnit::kFeet), 0.3048);
  EXPECT_EQ(MetresPer(LengthUnit::kMillimetres) * 1000.0, 1.0);
  EXPECT_DOUBLE_EQ(180 * kDegree, kPi);
  EXPECT_DOUBLE_EQ(3600 * kArcSecond, kDegree);
  EXPECT_DOUBLE_EQ(200 * kGon, kPi);
}

TEST(Units, OhioStateFocalLengthInMetres) {
  // The design surface x² + y² = 72 z (feet) has 4f = 72 ft, f = 18 ft.
  EXPECT_NEAR(72.0 / 4.0 * kFoot, 5.4864, 1e-12);
}

TEST(Units, SymbolsRoundTrip) {
  for (LengthUnit unit : {LengthUnit::kMetres, LengthUnit::kMillimetres, LengthUnit::kMicrometres,
                          LengthUnit::kFeet, LengthUnit::kInches}) {
    EXPECT_EQ(ParseLengthUnit(LengthUnitSymbol(unit)), unit);
  }
  EXPECT_EQ(ParseLengthUnit("\xC2\xB5m"), LengthUnit::kMicrometres);
}

TEST(Units, UnknownSymbolNamesFieldAndChoices) {
  try {
    ParseLengthUnit("furlong", "points.units");
    FAIL() << "expected InvalidArgumentError";
  } catch (const InvalidArgumentError& e) {
    EXPECT_STREQ(e.what(), "points.units must be one of m, mm, um, ft, in, got 'furlong'");
  }
}

}  // namespace
}  // namespace rtcal
