// Text tables: quoted fields, numbers read without regard to the locale, errors with file, line
// and column, and a writer whose tables read back field for field and number for number.

#include "rtcal/io/text_table.h"

#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <locale>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rtcal::io {
namespace {

using ::testing::HasSubstr;

InputError ErrorFor(const std::string& text) {
  try {
    ParseTextTable(text, "t.csv", "test table");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << text;
  return InputError("", {});
}

TEST(TextTable, ParseNumberTakesDecimalNumbersOnly) {
  EXPECT_EQ(ParseNumber("1.25"), 1.25);
  EXPECT_EQ(ParseNumber("+1.25"), 1.25);
  EXPECT_EQ(ParseNumber("-2e-3"), -2e-3);
  EXPECT_EQ(ParseNumber(".5"), 0.5);
  EXPECT_EQ(ParseNumber("7"), 7.0);
  for (const char* bad : {"", "+", "-", "0x1p3", "0x10", "1.5abc", "1,5", " 1", "1 ", "inf", "nan",
                          "-inf", "1e999", "++1", "+-1", "1..2"}) {
    EXPECT_FALSE(ParseNumber(bad).has_value()) << "'" << bad << "'";
  }
  EXPECT_FALSE(ParseNumber(std::string_view("1\0"
                                            "5",
                                            3))
                   .has_value());
  EXPECT_EQ(ParseInteger("-42"), -42);
  EXPECT_FALSE(ParseInteger("4.0").has_value());
  EXPECT_FALSE(ParseInteger("0x10").has_value());
  EXPECT_FALSE(ParseUnsigned("-1").has_value());
  EXPECT_EQ(ParseUnsigned("18446744073709551615"), 18446744073709551615u);
}

// strtod (glibc, correctly rounded) of `text` × 10^`power`: the scaled parse computed by other
// code than the library's.
double StrtodScaled(const std::string& text, int power) {
  const std::size_t e = text.find_first_of("eE");
  const long exponent = e == std::string::npos ? 0 : std::strtol(text.c_str() + e + 1, nullptr, 10);
  return std::strtod((text.substr(0, e) + "e" + std::to_string(exponent + power)).c_str(), nullptr);
}

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

TEST(TextTable, ScaledNumbersRoundOnce) {
  EXPECT_EQ(ParseScaledNumber("165", -3), 0.165);
  EXPECT_EQ(ParseScaledNumber("4.35", -6), 4.35e-6);
  EXPECT_EQ(ParseScaledNumber("-4.0e-5", 6), -40.0);
  EXPECT_EQ(ParseScaledNumber("+2.5E+2", -2), 2.5);
  EXPECT_EQ(ParseScaledNumber(".5", 1), 5.0);
  EXPECT_EQ(ParseScaledNumber("1e400", -100), 1e300) << "the text alone may exceed a double";
  EXPECT_EQ(ParseScaledNumber("1e-400", 300), 1e-100);
  EXPECT_EQ(Bits(*ParseScaledNumber("-0", -3)), Bits(-0.0));
  EXPECT_FALSE(ParseScaledNumber("1e300", 10).has_value()) << "beyond a double once scaled";
  for (const char* bad :
       {"",    "+",   "-",    ".",   "0x1p3", "0x10", "1.5abc", "1,5", " 1",    "1 ",
        "inf", "nan", "-inf", "++1", "+-1",   "1..2", "1e",     "1e+", "1e+-5", "1e5e3"}) {
    EXPECT_FALSE(ParseScaledNumber(bad, -3).has_value()) << "'" << bad << "'";
  }
  // Millimetres to metres for every whole number below 20000: the nearest double each time, which
  // multiplying by 1e-3 misses now and then (so the test would notice a library that does that).
  int naive_misses = 0;
  for (int mm = 1; mm < 20000; ++mm) {
    const std::string text = std::to_string(mm);
    ASSERT_EQ(ParseScaledNumber(text, -3), StrtodScaled(text, -3)) << text;
    naive_misses += (mm * 1e-3 != StrtodScaled(text, -3));
  }
  EXPECT_GT(naive_misses, 0);
}

TEST(TextTable, ScaledNumbersReadBackBitForBit) {
  EXPECT_EQ(FormatScaledNumber(0.165, -3), "165");
  EXPECT_EQ(FormatScaledNumber(4.35e-6, -6), "4.35");
  EXPECT_EQ(FormatScaledNumber(-4e-5, 6), "-4e-11");
  EXPECT_EQ(FormatScaledNumber(24.35e-3, -3), "24.35");
  EXPECT_EQ(FormatScaledNumber(1e-3, -3), "1");
  EXPECT_EQ(FormatScaledNumber(0.0, -3), "0");
  EXPECT_EQ(FormatScaledNumber(-0.0, 3), "-0");
  EXPECT_EQ(FormatScaledNumber(1.5, 0), FormatNumber(1.5));
  // Any finite double through any power of ten: the text reads back as exactly the double, by
  // the library and by strtod alike, and has no more digits than FormatNumber's shortest.
  std::mt19937_64 random(23);
  std::uniform_int_distribution<int> power(-40, 40);
  auto digit_count = [](const std::string& text) {
    const std::string mantissa = text.substr(0, text.find_first_of("eE"));
    std::string digits;
    for (const char c : mantissa) {
      if (c >= '0' && c <= '9') digits += c;
    }
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
    while (!digits.empty() && digits.back() == '0') digits.pop_back();
    return digits.size();
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const std::uint64_t bits = random();
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof value);
    if (!std::isfinite(value)) continue;
    const int p = power(random);
    const std::string text = FormatScaledNumber(value, p);
    const std::optional<double> back = ParseScaledNumber(text, p);
    ASSERT_TRUE(back.has_value()) << text << " · 1e" << p;
    ASSERT_EQ(Bits(*back), Bits(value)) << text << " · 1e" << p;
    if (value != 0.0 && std::isnormal(StrtodScaled(text, p))) {
      ASSERT_EQ(Bits(StrtodScaled(text, p)), Bits(value)) << text << " · 1e" << p;
    }
    ASSERT_LE(digit_count(text), digit_count(FormatNumber(value))) << text;
  }
}

TEST(TextTable, NumbersIgnoreTheLocale) {
  // A comma-decimal locale must not change how "1.5" reads or how 1.5 is written. Where none is
  // installed, the locale cannot matter by construction: from_chars and fmt never consult it.
  const std::locale previous = std::locale::global(std::locale::classic());
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "nl_NL.UTF-8"}) {
    try {
      std::locale::global(std::locale(name));
      std::setlocale(LC_ALL, name);
      break;
    } catch (const std::runtime_error&) {
    }
  }
  EXPECT_EQ(ParseNumber("1.5"), 1.5);
  EXPECT_FALSE(ParseNumber("1,5").has_value());
  EXPECT_EQ(FormatNumber(1.5), "1.5");
  const TextTable table = ParseTextTable("x\ty\n1.5\t-0.25\n", "t.tsv", "test table");
  EXPECT_EQ(table.Number(table.rows[0], 0), 1.5);
  EXPECT_EQ(table.Number(table.rows[0], 1), -0.25);
  std::locale::global(previous);
  std::setlocale(LC_ALL, "C");
}

TEST(TextTable, SeparatorsQuotesAndComments) {
  const TextTable commas =
      ParseTextTable("# comment\n\npoint, x_mm ,label\n\"a, b\",1.5,\"say \"\"hi\"\"\"\nc , 2,\n",
                     "t.csv", "test table");
  EXPECT_EQ(commas.header_line, 3);
  EXPECT_EQ(commas.columns, (std::vector<std::string>{"point", "x_mm", "label"}));
  ASSERT_EQ(commas.rows.size(), 2u);
  EXPECT_EQ(commas.rows[0].fields, (std::vector<std::string>{"a, b", "1.5", "say \"hi\""}));
  EXPECT_EQ(commas.rows[1].line, 5);
  EXPECT_EQ(commas.Text(commas.rows[1], 0), "c");
  EXPECT_FALSE(commas.HasValue(commas.rows[1], 2));
  std::string suffix;
  EXPECT_EQ(commas.Find("x", &suffix), 1);
  EXPECT_EQ(suffix, "mm");

  const TextTable spaces =
      ParseTextTable("id   x  y\r\n\"tag 1\" 1 2\r\nb\t3 4\r\n", "t.txt", "test table");
  ASSERT_EQ(spaces.rows.size(), 2u);
  EXPECT_EQ(spaces.rows[0].fields, (std::vector<std::string>{"tag 1", "1", "2"}));
  EXPECT_EQ(spaces.rows[1].fields, (std::vector<std::string>{"b", "3", "4"}));
}

TEST(TextTable, ErrorsNameFileLineAndColumn) {
  const TextTable hex = ParseTextTable("id,x\na,0x1p3\n", "t.csv", "test table");
  try {
    hex.Number(hex.rows[0], 1);
    ADD_FAILURE() << "read a hexadecimal float";
  } catch (const InputError& error) {
    EXPECT_EQ(error.location().file, "t.csv");
    EXPECT_EQ(error.location().line, 2);
    EXPECT_EQ(error.location().column, 2);
    EXPECT_EQ(error.location().field, "x");
    EXPECT_THAT(error.what(), HasSubstr("'0x1p3' is not a finite number"));
  }
  for (const char* number : {"0x1p3", "1.5x", "1,5", "nan"}) {
    const TextTable table = ParseTextTable(std::string("id\tx\na\t") + number + "\n", "t.tsv", "t");
    EXPECT_THROW(table.Number(table.rows[0], 1), InputError) << number;
  }
  InputError e = ErrorFor("id,x\na,1,2\n");
  EXPECT_EQ(e.location().line, 2);
  EXPECT_EQ(e.location().column, 3);
  EXPECT_THAT(e.what(), HasSubstr("row has 3 fields, but the header (line 1) names 2 columns"));
  e = ErrorFor(std::string("id,x\na,1\0", 10) + "\n");
  EXPECT_EQ(e.location().line, 2);
  EXPECT_EQ(e.location().column, 4);
  EXPECT_THAT(e.what(), HasSubstr("NUL byte"));
  e = ErrorFor("id,x\n\"a,1\n");
  EXPECT_EQ(e.location().column, 1);
  EXPECT_THAT(e.what(), HasSubstr("no closing quote"));
  e = ErrorFor("id,x\n\"a\"b,1\n");
  EXPECT_THAT(e.what(), HasSubstr("followed by text"));
  EXPECT_THAT(ErrorFor("# nothing\n").what(), HasSubstr("test table has no header row"));
  EXPECT_THAT(ErrorFor("id,x\n").what(), HasSubstr("test table has no rows"));
}

TEST(TextTable, WriterRoundTripsFieldsAndDoublesExactly) {
  std::mt19937_64 random(19);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> values = {0.1, 1.0 / 3.0, 1e-300,       -5e-324, 1.7976931348623157e308,
                                0.0, -0.0,      123456789.125};
  for (int i = 0; i < 200; ++i) values.push_back(uniform(random) * std::pow(10.0, i % 40 - 20));
  const std::vector<std::string> names = {"plain", "a, comma", "a \"quote\"", " spaced ", "#1", ""};
  for (const char separator : {',', '\t', ' '}) {
    TableWriter writer({"name", "value"}, separator, {"a comment"});
    for (std::size_t i = 0; i < values.size(); ++i) {
      writer.Row({names[i % names.size()], values[i]});
    }
    const TextTable table = ParseTextTable(writer.text(), "w", "written table");
    ASSERT_EQ(table.columns, (std::vector<std::string>{"name", "value"}));
    ASSERT_EQ(table.rows.size(), values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto& row = table.rows[i];
      EXPECT_EQ(row.fields[0], names[i % names.size()]) << separator;
      const double read = table.Number(row, 1);
      EXPECT_EQ(read, values[i]);
      EXPECT_EQ(std::signbit(read), std::signbit(values[i]));
    }
  }
  EXPECT_EQ(TableCell::Digits(1.0 / 3.0, 4).text, "0.3333");
  EXPECT_EQ(TableCell::Fixed(-2.0 / 3.0, 4).text, "-0.6667");
  EXPECT_EQ(TableCell::Fixed(12345.5, 0).text, "12346");
  TableWriter writer({"a", "b"});
  EXPECT_THROW(writer.Row({1.0}), InvalidArgumentError);
  EXPECT_THROW(writer.Row({"two\nlines", 1.0}), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::io
