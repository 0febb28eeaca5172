#pragma once

/// \file
/// Documents: one model of a report — sections of paragraphs, tables, figures, notes and
/// warnings — rendered to Markdown and to self-contained HTML, and the writer that puts a
/// report's files into a folder. Every report of rtcal (the project report, deflection, range,
/// the accuracy studies) is built as a `Document` and written through `WriteFiles`.
///
///     report::Document doc{"Deflection measurement: wing", {}};
///     report::Section& epochs = doc.Add("Epochs");
///     epochs.Paragraph("Each epoch adjusted on the **control** grid.");
///     report::Table t{"", {"epoch", "σ0"}, {report::Align::kLeft, report::Align::kRight}, {}};
///     t.rows.push_back({"T01", "1.02"});
///     epochs.Add(t);
///     report::WriteFiles("out", {{"report.md", doc.Markdown()}});
///
/// Text. Paragraphs, captions and cells are plain text with Markdown's `**bold**` and
/// `` `code` ``: the Markdown keeps them, the HTML turns them into <strong> and <code> after
/// escaping everything else. Part of the report toolkit: needs only core and fmt.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rtcal/export.h"

namespace rtcal::report {

/// Column alignment. kDefault writes Markdown's plain `---` rule (the HTML's style decides).
enum class Align { kDefault, kLeft, kRight, kCentre };

struct Table {
  explicit Table(std::string table_caption = {}, std::vector<std::string> column_names = {},
                 std::vector<Align> column_align = {},
                 std::vector<std::vector<std::string>> table_rows = {})
      : caption(std::move(table_caption)),
        header(std::move(column_names)),
        align(std::move(column_align)),
        rows(std::move(table_rows)) {}

  /// Written in bold above the table (Markdown) or as its <caption> (HTML); may be empty.
  std::string caption;
  std::vector<std::string> header;
  /// One per column, or fewer (the rest kDefault).
  std::vector<Align> align;
  std::vector<std::vector<std::string>> rows;
};

/// A picture beside the report file.
struct Figure {
  std::string file;     ///< Its file name, linked from the Markdown.
  std::string alt;      ///< The Markdown image's alternative text.
  std::string caption;  ///< In italics below it; may be empty.
  /// The SVG document, inlined into the HTML; empty: the HTML links `file` with <img>.
  std::string svg;
};

struct Block {
  enum class Kind { kParagraph, kTable, kFigure, kFigureRow, kNote, kWarning };
  Kind kind = Kind::kParagraph;
  std::string text;  ///< Paragraph, note or warning text.
  Table table;
  Figure figure;
  std::vector<Figure>
      row;  ///< kFigureRow: figures side by side (HTML), one after another (Markdown).
};

struct RTCAL_EXPORT Section {
  std::string title;
  /// Heading level: 2 for "##", 3 for "###", …; 0: no heading (text right under the title or
  /// continuing the section before).
  int level = 2;
  std::vector<Block> blocks;

  void Paragraph(std::string text);
  void Add(Table table);
  void Add(Figure figure);
  /// Figures to compare, side by side in the HTML (stacked when the page or paper is narrow).
  void Add(std::vector<Figure> figures);
  /// A remark set apart: "> **Note.** …" in Markdown.
  void Note(std::string text);
  /// A warning: "> **Warning.** …" in Markdown, highlighted in HTML.
  void Warning(std::string text);
};

struct RTCAL_EXPORT Document {
  std::string title;
  std::vector<Section> sections;

  /// Appends a section and returns it (valid until the next `Add`).
  Section& Add(std::string title, int level = 2);

  /// "# title", then each section's heading and blocks, one blank line between blocks; the
  /// text ends with a single newline.
  std::string Markdown() const;
  /// A complete HTML page (UTF-8, its own style sheet, figures inlined where they have SVG).
  std::string Html() const;
};

/// One file of a report: its name inside the report's folder and its bytes.
struct OutputFile {
  std::string name;
  std::string content;
};

/// Writes each file atomically (core's WriteFileAtomically) into `directory`, created with its
/// parents when missing; other files there are left alone. Returns the paths written, in order.
/// Throws `OutputError` naming the directory or file that cannot be created or written.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteFiles(const std::filesystem::path& directory,
                                                           const std::vector<OutputFile>& files);

/// A relative precision as the reports print it: "1 : 412,000" — N to three significant digits,
/// thousands grouped with commas; "1 : 0" for N not finite or not positive.
RTCAL_EXPORT std::string OneIn(double n);

}  // namespace rtcal::report
