#include "io/text_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace rtcal::io {

std::vector<std::string> SplitFields(const std::string& line, char separator) {
  std::vector<std::string> fields;
  if (separator == ' ') {
    std::istringstream words(line);
    std::string word;
    while (words >> word) fields.push_back(word);
    return fields;
  }
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, separator)) {
    const auto begin = field.find_first_not_of(" \t\r");
    const auto end = field.find_last_not_of(" \t\r");
    fields.push_back(begin == std::string::npos ? "" : field.substr(begin, end - begin + 1));
  }
  return fields;
}

char DetectSeparator(const std::string& header) {
  if (header.find('\t') != std::string::npos) return '\t';
  if (header.find(',') != std::string::npos) return ',';
  return ' ';
}

bool IsBlankOrComment(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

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

const std::string& TextTable::Text(const Row& row, int column) const {
  if (column >= static_cast<int>(row.fields.size()) ||
      row.fields[static_cast<std::size_t>(column)].empty()) {
    throw InputError(fmt::format("row has {} fields, expected a value in column {}",
                                 row.fields.size(), column + 1),
                     Where(row, column));
  }
  return row.fields[static_cast<std::size_t>(column)];
}

double TextTable::Number(const Row& row, int column) const {
  const std::string& text = Text(row, column);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    throw InputError(fmt::format("'{}' is not a finite number", text), Where(row, column));
  }
  return value;
}

TextTable ReadTextTable(const std::filesystem::path& path, const char* what, bool allow_empty) {
  TextTable table;
  table.path = path.string();
  std::ifstream in(path);
  if (!in) {
    throw InputError(fmt::format("cannot open {}: {}", what, std::strerror(errno)),
                     {table.path, 0, 0, ""});
  }
  std::string text;
  int line = 0;
  char separator = ' ';
  while (std::getline(in, text)) {
    ++line;
    if (IsBlankOrComment(text)) continue;
    if (table.header_line == 0) {
      separator = DetectSeparator(text);
      table.columns = SplitFields(text, separator);
      table.header_line = line;
      continue;
    }
    table.rows.push_back({line, SplitFields(text, separator)});
  }
  if (table.header_line == 0)
    throw InputError(fmt::format("{} has no header row", what), {table.path, line, 0, ""});
  if (table.rows.empty() && !allow_empty) {
    throw InputError(fmt::format("{} has no rows", what), {table.path, line, 0, ""});
  }
  return table;
}

}  // namespace rtcal::io
