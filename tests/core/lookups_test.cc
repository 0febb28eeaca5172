// The small pieces every module's names, look-ups and options checks go through.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/option_check.h"

namespace rtcal {
namespace {

using testing::HasSubstr;

enum class Colour { kRed, kGreen, kBlue };

const char* ColourName(Colour colour) {
  static constexpr const char* kNames[] = {"red", "green", "blue"};
  return EnumName<Colour::kBlue>(kNames, colour, "unknown");
}

TEST(EnumName, NamesEachValueAndFallsBackOutsideTheEnum) {
  EXPECT_STREQ(ColourName(Colour::kRed), "red");
  EXPECT_STREQ(ColourName(Colour::kBlue), "blue");
  EXPECT_STREQ(ColourName(static_cast<Colour>(3)), "unknown");   // cast from a bad integer
  EXPECT_STREQ(ColourName(static_cast<Colour>(-1)), "unknown");  // wraps to a huge index
}

struct Item {
  std::string id;
  int value = 0;
};

TEST(FindBy, FindsTheFirstMatchOrNothing) {
  std::vector<Item> items{{"a", 1}, {"b", 2}, {"b", 3}};
  Item* b = FindBy(items, &Item::id, std::string("b"));
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->value, 2);  // the first of two
  b->value = 20;           // a mutable list gives a mutable element
  EXPECT_EQ(items[1].value, 20);
  const std::vector<Item>& constant = items;
  const Item* one = FindBy(constant, &Item::value, 1);
  ASSERT_NE(one, nullptr);
  EXPECT_EQ(one->id, "a");
  EXPECT_EQ(FindBy(constant, &Item::id, std::string("c")), nullptr);
  const std::vector<Item> none;
  EXPECT_EQ(FindBy(none, &Item::id, std::string("a")), nullptr);
}

TEST(OptionCheck, ThrowsNamingTheFieldWhatWasExpectedAndFound) {
  const OptionCheck require("ThingOptions");
  EXPECT_NO_THROW(require(true, "size", "> 0", -1.0));
  try {
    require(false, "size", "> 0", -1.5);
    FAIL() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ThingOptions::size"));
    EXPECT_THAT(e.what(), HasSubstr("> 0"));
    EXPECT_THAT(e.what(), HasSubstr("-1.5"));
  }
  try {
    OptionCheck()(false, "unit", "mm or m", std::string("furlong"));
    FAIL() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unit"));
    EXPECT_THAT(e.what(), testing::Not(HasSubstr("::")));
    EXPECT_THAT(e.what(), HasSubstr("furlong"));
  }
}

}  // namespace
}  // namespace rtcal
