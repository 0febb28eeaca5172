#include "rtcal/io/text_table.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "rtcal/core/input_file.h"

namespace rtcal::io {

namespace {

template <typename T>
std::optional<T> FromChars(std::string_view text) {
  // from_chars takes no '+'; a number written with one is still a number.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> ParseNumber(std::string_view text) {
  const std::optional<double> value = FromChars<double>(text);
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  return FromChars<std::int64_t>(text);
}

std::optional<std::uint64_t> ParseUnsigned(std::string_view text) {
  if (!text.empty() && text[0] == '-') return std::nullopt;
  return FromChars<std::uint64_t>(text);
}

std::string FormatNumber(double value) { return fmt::format("{}", value); }

namespace {

// A decimal number as its significant digits and exponent: value = ±digits · 10^exponent.
struct Decimal {
  bool negative = false;
  std::string digits;  // no leading or trailing zeros; empty for zero
  long long exponent = 0;
};

constexpr long long kExponentBound = 1000000000;  // far beyond any double, far inside long long

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// The decimal that `text` denotes, for exactly the texts ParseNumber reads (one optional sign,
// digits with an optional point, an optional exponent with an optional sign), whatever their
// magnitude; nothing for any other text. An exponent beyond ±1e9 is held at the bound: either
// way no finite non-zero double is left.
std::optional<Decimal> DecimalOf(std::string_view text) {
  Decimal d;
  std::size_t at = 0;
  if (at < text.size() && (text[at] == '+' || text[at] == '-')) d.negative = text[at++] == '-';
  bool any_digit = false;
  bool point = false;
  for (; at < text.size() && (IsDigit(text[at]) || (text[at] == '.' && !point)); ++at) {
    if (text[at] == '.') {
      point = true;
      continue;
    }
    any_digit = true;
    d.digits += text[at];
    if (point) --d.exponent;
  }
  if (!any_digit) return std::nullopt;
  if (at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
    ++at;
    bool negative = false;
    if (at < text.size() && (text[at] == '+' || text[at] == '-')) negative = text[at++] == '-';
    if (at == text.size()) return std::nullopt;
    long long exponent = 0;
    for (; at < text.size() && IsDigit(text[at]); ++at) {
      exponent = std::min(10 * exponent + (text[at] - '0'), kExponentBound);
    }
    d.exponent += negative ? -exponent : exponent;
  }
  if (at != text.size()) return std::nullopt;
  d.digits.erase(0, std::min(d.digits.find_first_not_of('0'), d.digits.size()));
  while (!d.digits.empty() && d.digits.back() == '0') {
    d.digits.pop_back();
    ++d.exponent;
  }
  return d;
}

// `d` as text that ParseNumber reads exactly: plain from 1e-4 up to 16 digits before the point
// (about where FormatNumber changes too), d.ddde±n beyond.
std::string DecimalText(const Decimal& d) {
  std::string text = d.negative ? "-" : "";
  if (d.digits.empty()) return text + "0";
  const long long n = static_cast<long long>(d.digits.size());
  const long long first = n - 1 + d.exponent;  // the power of ten of the first digit
  if (first < -4 || first > 15) {
    text += d.digits.substr(0, 1);
    if (n > 1) text += "." + d.digits.substr(1);
    return text + fmt::format("e{}", first);
  }
  if (d.exponent >= 0) return text + d.digits + std::string(static_cast<size_t>(d.exponent), '0');
  const long long point = n + d.exponent;  // digits before the decimal point
  if (point > 0) {
    return text + d.digits.substr(0, static_cast<size_t>(point)) + "." +
           d.digits.substr(static_cast<size_t>(point));
  }
  return text + "0." + std::string(static_cast<size_t>(-point), '0') + d.digits;
}

}  // namespace

std::optional<double> ParseScaledNumber(std::string_view text, int power_of_ten) {
  if (power_of_ten == 0) return ParseNumber(text);
  std::optional<Decimal> decimal = DecimalOf(text);
  if (!decimal) return std::nullopt;
  decimal->exponent += power_of_ten;
  return ParseNumber(DecimalText(*decimal));
}

std::string FormatScaledNumber(double value, int power_of_ten) {
  const std::string shortest = FormatNumber(value);
  std::optional<Decimal> decimal = DecimalOf(shortest);
  if (!decimal) return shortest;  // "inf", "nan": nothing to shift
  decimal->exponent -= power_of_ten;
  return DecimalText(*decimal);
}

namespace {

bool IsBlankOrComment(std::string_view line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

char DetectSeparator(std::string_view header) {
  if (header.find('\t') != std::string::npos) return '\t';
  if (header.find(',') != std::string::npos) return ',';
  return ' ';
}

// The fields of one line. With ' ' any run of spaces and tabs separates; otherwise each separator
// does, and the spaces around a field are not part of it. A quoted field is taken as written.
std::vector<std::string> SplitFields(std::string_view line, char separator,
                                     const InputLocation& where) {
  std::vector<std::string> fields;
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  std::size_t at = 0;
  const std::size_t n = line.size();
  while (true) {
    if (separator == ' ') {
      while (at < n && is_space(line[at])) ++at;
      if (at == n) break;
    } else {
      while (at < n && is_space(line[at]) && line[at] != separator) ++at;
    }
    std::string field;
    if (at < n && line[at] == '"') {
      const std::size_t open = at++;
      while (true) {
        if (at == n) {
          InputLocation quote = where;
          quote.column = static_cast<int>(open) + 1;
          throw InputError("a quoted field has no closing quote", quote);
        }
        if (line[at] == '"') {
          if (at + 1 < n && line[at + 1] == '"') {
            field += '"';
            at += 2;
            continue;
          }
          ++at;
          break;
        }
        field += line[at++];
      }
      if (separator != ' ') {
        while (at < n && is_space(line[at]) && line[at] != separator) ++at;
      }
      if (at < n && line[at] != separator && !(separator == ' ' && is_space(line[at]))) {
        InputLocation junk = where;
        junk.column = static_cast<int>(at) + 1;
        throw InputError("a quoted field is followed by text before the next separator", junk);
      }
    } else {
      const std::size_t begin = at;
      while (at < n && line[at] != separator && !(separator == ' ' && is_space(line[at]))) ++at;
      std::string_view text = line.substr(begin, at - begin);
      while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
      field = std::string(text);
    }
    fields.push_back(std::move(field));
    if (at == n) break;
    if (separator != ' ') {
      ++at;  // past the separator; a separator at the end of the line leaves an empty field
      if (at == n) {
        fields.emplace_back();
        break;
      }
    }
  }
  return fields;
}

TextTable ParseTable(std::istream& in, const std::string& source, const char* what,
                     bool allow_empty, const std::vector<std::string>& columns) {
  TextTable table;
  table.path = source;
  std::string text;
  int line = 0;
  std::optional<char> separator;                  // the header's, or the first row's
  if (!columns.empty()) table.columns = columns;  // no header row: every row is a record
  while (std::getline(in, text)) {
    ++line;
    if (const auto nul = text.find('\0'); nul != std::string::npos) {
      throw InputError("the line holds a NUL byte (is this a text file?)",
                       {source, line, static_cast<int>(nul) + 1, ""});
    }
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (IsBlankOrComment(text)) continue;
    const InputLocation where{source, line, 0, ""};
    if (!separator) {
      separator = DetectSeparator(text);
      if (columns.empty()) {
        table.columns = SplitFields(text, *separator, where);
        table.header_line = line;
        continue;
      }
    }
    std::vector<std::string> fields = SplitFields(text, *separator, where);
    // Empty fields past the last column (a trailing separator) say nothing.
    while (fields.size() > table.columns.size() && fields.back().empty()) fields.pop_back();
    if (fields.size() > table.columns.size()) {
      throw InputError(
          columns.empty()
              ? fmt::format("row has {} fields, but the header (line {}) names {} columns",
                            fields.size(), table.header_line, table.columns.size())
              : fmt::format("row has {} fields, but {} columns are named", fields.size(),
                            table.columns.size()),
          {source, line, static_cast<int>(table.columns.size()) + 1, ""});
    }
    table.rows.push_back({line, std::move(fields)});
  }
  if (columns.empty() && table.header_line == 0)
    throw InputError(fmt::format("{} has no header row", what), {source, line, 0, ""});
  if (table.rows.empty() && !allow_empty) {
    throw InputError(fmt::format("{} has no rows", what), {source, line, 0, ""});
  }
  return table;
}

}  // namespace

int TextTable::Find(const std::string& name, std::string* suffix) const {
  int found = -1;
  for (int i = 0; i < static_cast<int>(columns.size()); ++i) {
    const std::string& column = columns[static_cast<std::size_t>(i)];
    const bool exact = column == name;
    const bool suffixed = column.size() > name.size() + 1 &&
                          column.compare(0, name.size(), name) == 0 && column[name.size()] == '_';
    if (!exact && !suffixed) continue;
    if (found >= 0) {
      throw InputError(fmt::format("column '{}' given twice (also column {})", column, found + 1),
                       {path, header_line, i + 1, column});
    }
    found = i;
    if (suffix) *suffix = exact ? "" : column.substr(name.size() + 1);
  }
  return found;
}

int TextTable::Require(const std::string& name, const std::string& expected) const {
  const int column = Find(name);
  if (column < 0) {
    throw InputError(fmt::format("header has no '{}' column, expected {}", name, expected),
                     {path, header_line, 0, ""});
  }
  return column;
}

InputLocation TextTable::Where(const Row& row, int column) const {
  return {path, row.line, column + 1,
          column >= 0 && column < static_cast<int>(columns.size())
              ? columns[static_cast<std::size_t>(column)]
              : ""};
}

bool TextTable::HasValue(const Row& row, int column) const {
  return column >= 0 && column < static_cast<int>(row.fields.size()) &&
         !row.fields[static_cast<std::size_t>(column)].empty();
}

const std::string& TextTable::Text(const Row& row, int column) const {
  if (!HasValue(row, column)) {
    throw InputError(fmt::format("row has {} fields, expected a value in column {}",
                                 row.fields.size(), column + 1),
                     Where(row, column));
  }
  return row.fields[static_cast<std::size_t>(column)];
}

double TextTable::Number(const Row& row, int column) const {
  const std::string& text = Text(row, column);
  const std::optional<double> value = ParseNumber(text);
  if (!value)
    throw InputError(fmt::format("'{}' is not a finite number", text), Where(row, column));
  return *value;
}

double TextTable::NumberIn(const Row& row, int column, double low, double high) const {
  const double value = Number(row, column);
  if (!(value >= low && value <= high)) {
    throw InputError(fmt::format("{} is outside [{}, {}]", Text(row, column), low, high),
                     Where(row, column));
  }
  return value;
}

TextTable ReadTextTable(const std::filesystem::path& path, const char* what, bool allow_empty,
                        const std::vector<std::string>& columns) {
  RequireRegularFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("cannot open {}: {}", what, std::strerror(errno)),
                     {path.string(), 0, 0, ""});
  }
  return ParseTable(in, path.string(), what, allow_empty, columns);
}

TextTable ParseTextTable(const std::string& text, const std::string& source, const char* what,
                         bool allow_empty, const std::vector<std::string>& columns) {
  std::istringstream in(text);
  return ParseTable(in, source, what, allow_empty, columns);
}

TableCell::TableCell(double value) : text(FormatNumber(value)) {}

TableCell TableCell::Digits(double value, int digits) {
  return TableCell(fmt::format("{:.{}g}", value, digits));
}

TableCell TableCell::Fixed(double value, int decimals) {
  return TableCell(fmt::format("{:.{}f}", value, decimals));
}

TableWriter::TableWriter(const std::vector<std::string>& columns, char separator,
                         const std::vector<std::string>& comments)
    : columns_(columns.size()), separator_(separator) {
  for (const std::string& comment : comments) text_ += "# " + comment + "\n";
  for (std::size_t i = 0; i < columns.size(); ++i) Field(i, columns[i]);
  text_ += '\n';
}

void TableWriter::Row(const std::vector<TableCell>& cells) {
  if (cells.size() != columns_) {
    throw InvalidArgumentError("table row", fmt::format("{} cells", columns_),
                               std::to_string(cells.size()));
  }
  for (std::size_t i = 0; i < cells.size(); ++i) Field(i, cells[i].text);
  text_ += '\n';
}

void TableWriter::Field(std::size_t i, const std::string& field) {
  if (field.find_first_of(std::string("\r\n\0", 3)) != std::string::npos) {
    throw InvalidArgumentError("table field", "text on one line without NUL bytes",
                               "'" + field + "'");
  }
  const char special[] = {'"', separator_, '\0'};
  const bool spaced = !field.empty() && (std::isspace(static_cast<unsigned char>(field.front())) ||
                                         std::isspace(static_cast<unsigned char>(field.back())));
  const bool quote = field.find_first_of(special) != std::string::npos || spaced ||
                     (separator_ == ' ' && field.find('\t') != std::string::npos) ||
                     (separator_ == ' ' && field.empty()) ||
                     (i == 0 && !field.empty() && field.front() == '#');
  if (i > 0) text_ += separator_;
  if (!quote) {
    text_ += field;
    return;
  }
  text_ += '"';
  for (const char c : field) {
    if (c == '"') text_ += '"';  // doubled, as RFC 4180 escapes it
    text_ += c;
  }
  text_ += '"';
}

}  // namespace rtcal::io
