#pragma once

// Delimited text tables as rtcal's measurement files write them: one header row naming the
// columns, one row per record, `#` comment lines and blank lines skipped; columns separated by
// tabs, commas or runs of spaces (whichever the header uses). The readers of points, image
// measurements, fiducials and control files build on this; each knows its own columns.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rtcal/core/error.h"

namespace rtcal::io {

std::vector<std::string> SplitFields(const std::string& line, char separator);
char DetectSeparator(const std::string& header);
bool IsBlankOrComment(const std::string& line);

struct TextTable {
  struct Row {
    int line = 0;  // 1-based
    std::vector<std::string> fields;
  };
  std::string path;
  int header_line = 0;
  std::vector<std::string> columns;
  std::vector<Row> rows;

  // The index of the column named `name`, or of one named `name_<suffix>` (its suffix returned
  // in `suffix`); -1 when there is none. Two matching columns are an error.
  int Find(const std::string& name, std::string* suffix = nullptr) const;
  // Like Find, but a missing column is an error naming what was expected.
  int Require(const std::string& name, const std::string& expected) const;
  // The text of a field; a missing or empty field is an error.
  const std::string& Text(const Row& row, int column) const;
  // A finite number; anything else is an error naming the row and column.
  double Number(const Row& row, int column) const;
  InputLocation Where(const Row& row, int column) const;
};

// Reads the whole table; `what` names the file's kind in errors ("measurement file"). Throws
// `InputError` for an unreadable file, a missing header and (unless `allow_empty`) no rows.
TextTable ReadTextTable(const std::filesystem::path& path, const char* what,
                        bool allow_empty = false);

}  // namespace rtcal::io
