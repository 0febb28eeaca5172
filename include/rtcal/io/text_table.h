#pragma once

/// \file
/// Delimited text tables as rtcal's measurement files write them (points, image measurements,
/// fiducials, control, range observations, deviation tables), and the numbers in them.
///
/// A table is one header row naming the columns and one row per record; `#` comment lines and
/// blank lines are skipped. A file without a header row is read with its columns named by the
/// caller (a job's `columns: [id, x, y, z]`): every row is then a record, and `header_line` is 0. Columns are separated by tabs, commas or runs of spaces, whichever the
/// header uses. A field may be quoted (`"Smith, J."`; `""` inside quotes is one `"`), so that ids
/// and names can hold the separator. Numbers are read without regard to the locale: decimal
/// digits with an optional sign, point and exponent, parsed by `std::from_chars`; hexadecimal
/// floats, spaces inside a number, trailing characters, infinities and not-a-number are rejected.
/// Every error is an `InputError` naming the file, the line and the column.
///
/// ```cpp
/// const io::TextTable table = io::ReadTextTable(path, "truth file");
/// const int t = table.Require("time_s", "the time in s");
/// for (const io::TextTable::Row& row : table.rows) samples.push_back(table.Number(row, t));
///
/// io::TableWriter out({"time_s", "east_m"});
/// out.Row({0.1, 1234.5678});   // numbers written in the shortest text that reads back exactly
/// WriteFileAtomically(directory / "truth.csv", out.text());
/// ```

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtcal/core/error.h"
#include "rtcal/export.h"

namespace rtcal::io {

/// `text` as a finite double, or nothing when it is not exactly such a number (see the file
/// comment). A leading '+' is accepted.
RTCAL_EXPORT std::optional<double> ParseNumber(std::string_view text);
/// `text` as a decimal whole number, or nothing.
RTCAL_EXPORT std::optional<std::int64_t> ParseInteger(std::string_view text);
/// `text` as a decimal whole number ≥ 0, or nothing.
RTCAL_EXPORT std::optional<std::uint64_t> ParseUnsigned(std::string_view text);
/// The shortest text that `ParseNumber` reads back as exactly `value` ("0.1", "1e-05").
RTCAL_EXPORT std::string FormatNumber(double value);

/// `text` (a number in the syntax `ParseNumber` accepts) times 10^`power_of_ten`, rounded once:
/// the decimal exponent is shifted before the text is converted, so that "165" millimetres read
/// as metres (−3) is the double nearest 0.165. `*ParseNumber("165") * 1e-3` rounds twice (1e-3
/// itself is not a double) and can miss that by an ulp. Nothing when `text` is not such a number
/// or the product is not a finite double (the text alone may be beyond a double's range).
RTCAL_EXPORT std::optional<double> ParseScaledNumber(std::string_view text, int power_of_ten);
/// The shortest text that `ParseScaledNumber(text, power_of_ten)` reads back as exactly `value`:
/// `value` ÷ 10^`power_of_ten`, exact, being the digits of `FormatNumber(value)` with the decimal
/// exponent shifted (0.165, −3 → "165"; 4.35e-06, −6 → "4.35"). Written plain from 1e-4 up to
/// 16 digits before the point, else as d.ddde±n.
/// With `ParseScaledNumber` it converts a file's unit to SI and back without losing a bit.
RTCAL_EXPORT std::string FormatScaledNumber(double value, int power_of_ten);

struct RTCAL_EXPORT TextTable {
  struct Row {
    int line = 0;  ///< 1-based.
    std::vector<std::string> fields;
  };
  std::string path;
  int header_line = 0;  ///< 0: the columns were named by the caller (no header row).
  std::vector<std::string> columns;
  std::vector<Row> rows;

  /// The index of the column named `name`, or of one named `name_<suffix>` (its suffix returned
  /// in `suffix`); -1 when there is none. Two matching columns are an error.
  int Find(const std::string& name, std::string* suffix = nullptr) const;
  /// Like Find, but a missing column is an error naming what was expected.
  int Require(const std::string& name, const std::string& expected) const;
  /// Whether the row has a non-empty field in `column` (-1: no such column, false).
  bool HasValue(const Row& row, int column) const;
  /// The text of a field; a missing or empty field is an error.
  const std::string& Text(const Row& row, int column) const;
  /// A finite number; anything else is an error naming the row and column.
  double Number(const Row& row, int column) const;
  /// A finite number in [low, high] (an angle in degrees, a range); anything else is an error
  /// naming the row and column and the interval.
  double NumberIn(const Row& row, int column, double low, double high) const;
  InputLocation Where(const Row& row, int column) const;
};

/// Reads the whole table; `what` names the file's kind in errors ("measurement file"). With
/// `columns` the file has no header row and its columns are these, in order; the separator is
/// then the first row's. Throws `InputError` for an unreadable file, a missing header, a NUL byte,
/// an unterminated quote, a row with more fields than there are columns and (unless
/// `allow_empty`) no rows.
RTCAL_EXPORT TextTable ReadTextTable(const std::filesystem::path& path, const char* what,
                                     bool allow_empty = false,
                                     const std::vector<std::string>& columns = {});
/// The same for a table in memory; `source` names it in errors.
RTCAL_EXPORT TextTable ParseTextTable(const std::string& text, const std::string& source,
                                      const char* what, bool allow_empty = false,
                                      const std::vector<std::string>& columns = {});

/// One field of a row being written: text, or a number.
struct RTCAL_EXPORT TableCell {
  TableCell(const std::string& cell_text) : text(cell_text) {}  // NOLINT: a cell is its text
  TableCell(const char* cell_text) : text(cell_text) {}         // NOLINT
  /// The shortest text that reads back as exactly `value`.
  TableCell(double value);  // NOLINT: a cell is its number
  /// `value` to `digits` significant digits (printf's %.<digits>g), where a file's numbers are
  /// meant to be read by people more than to round-trip.
  static TableCell Digits(double value, int digits);
  /// `value` with `decimals` places (printf's %.<decimals>f), for quantities of a fixed resolution.
  static TableCell Fixed(double value, int decimals);
  std::string text;
};

/// Writes a table that `ReadTextTable` reads back field for field: fields that hold the separator
/// or a quote, have surrounding spaces or, first in a row, start with '#' are quoted; a field
/// with a line break or a NUL byte, which no line of the table could hold, is an
/// `InvalidArgumentError`.
class RTCAL_EXPORT TableWriter {
 public:
  /// A table with `columns`, after `comments` (each written as a `# ` line).
  explicit TableWriter(const std::vector<std::string>& columns, char separator = ',',
                       const std::vector<std::string>& comments = {});
  /// Adds a row of as many cells as there are columns.
  void Row(const std::vector<TableCell>& cells);
  /// The table so far.
  const std::string& text() const { return text_; }

 private:
  /// Appends field `i` of the current line.
  void Field(std::size_t i, const std::string& field);
  std::size_t columns_;
  char separator_;
  std::string text_;
};

}  // namespace rtcal::io
