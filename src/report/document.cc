#include "rtcal/report/document.h"

#include <algorithm>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {
namespace {

std::string MdCell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') {
      out += "\\|";
    } else if (ch == '\n') {
      out += ' ';
    } else {
      out += ch;
    }
  }
  return out.empty() ? " " : out;
}

Align AlignOf(const Table& t, std::size_t column) {
  return column < t.align.size() ? t.align[column] : Align::kDefault;
}

const char* MdRule(Align a) {
  static constexpr const char* kRules[] = {"---|", ":---|", "---:|", ":---:|"};  // as Align
  return kRules[static_cast<int>(a)];
}

/// Escapes `text` and turns Markdown's **bold** and `code` into HTML.
std::string HtmlText(const std::string& text) {
  const std::string escaped = XmlEscaped(text);
  std::string out;
  bool bold = false, code = false;
  for (std::size_t i = 0; i < escaped.size(); ++i) {
    if (!code && escaped.compare(i, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++i;
    } else if (escaped[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += escaped[i];
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</strong>";
  return out;
}

std::string HtmlCellTag(const char* tag, Align a, const std::string& text) {
  static constexpr const char* kStyles[] = {"", " style=\"text-align:left\"",
                                            " style=\"text-align:right\"",
                                            " style=\"text-align:center\""};
  return fmt::format("<{0}{1}>{2}</{0}>", tag, EnumName<Align::kCentre>(kStyles, a, ""),
                     HtmlText(text));
}

std::string MarkdownFigure(const Figure& f) {
  std::string out = fmt::format("![{}]({})\n\n", f.alt, f.file);
  if (!f.caption.empty()) out += fmt::format("*{}*\n\n", f.caption);
  return out;
}

std::string HtmlFigure(const Figure& f) {
  std::string picture;
  if (!f.svg.empty()) {
    const auto start = f.svg.find("<svg");  // without its XML declaration
    if (start != std::string::npos) picture = f.svg.substr(start);
  } else {
    picture = fmt::format("<img src=\"{}\" alt=\"{}\">\n", XmlEscaped(f.file), XmlEscaped(f.alt));
  }
  return fmt::format("<figure>\n{}<figcaption>{}</figcaption>\n</figure>\n", picture,
                     HtmlText(f.caption));
}

std::string MarkdownBlock(const Block& b) {
  switch (b.kind) {
    case Block::Kind::kParagraph:
      return b.text + "\n\n";
    case Block::Kind::kNote:
      return "> **Note.** " + b.text + "\n\n";
    case Block::Kind::kWarning:
      return "> **Warning.** " + b.text + "\n\n";
    case Block::Kind::kFigure:
      return MarkdownFigure(b.figure);
    case Block::Kind::kFigureRow: {
      std::string out;
      for (const Figure& f : b.row) out += MarkdownFigure(f);
      return out;
    }
    case Block::Kind::kTable: {
      const Table& t = b.table;
      std::string out;
      if (!t.caption.empty()) out += fmt::format("**{}**\n\n", t.caption);
      const auto line = [](const std::vector<std::string>& cells) {
        std::string text = "|";
        for (const auto& cell : cells) text += " " + MdCell(cell) + " |";
        return text + "\n";
      };
      std::string rule = "|";
      for (std::size_t c = 0; c < t.header.size(); ++c) rule += MdRule(AlignOf(t, c));
      out += line(t.header) + rule + "\n";
      for (const auto& row : t.rows) out += line(row);
      return out + "\n";
    }
  }
  return {};
}

std::string HtmlBlock(const Block& b) {
  switch (b.kind) {
    case Block::Kind::kParagraph:
      return "<p>" + HtmlText(b.text) + "</p>\n";
    case Block::Kind::kNote:
      return "<p class=\"note\"><strong>Note.</strong> " + HtmlText(b.text) + "</p>\n";
    case Block::Kind::kWarning:
      return "<p class=\"warning\"><strong>Warning.</strong> " + HtmlText(b.text) + "</p>\n";
    case Block::Kind::kFigure:
      return HtmlFigure(b.figure);
    case Block::Kind::kFigureRow: {
      std::string out = "<div class=\"figure-row\">\n";
      for (const Figure& f : b.row) out += HtmlFigure(f);
      return out + "</div>\n";
    }
    case Block::Kind::kTable: {
      const Table& t = b.table;
      std::string out = "<table>\n";
      if (!t.caption.empty()) out += "<caption>" + HtmlText(t.caption) + "</caption>\n";
      const auto line = [&](const char* tag, const std::vector<std::string>& cells) {
        out += "<tr>";
        for (std::size_t c = 0; c < cells.size(); ++c) {
          out += HtmlCellTag(tag, AlignOf(t, c), cells[c]);
        }
        out += "</tr>\n";
      };
      line("th", t.header);
      for (const auto& row : t.rows) line("td", row);
      return out + "</table>\n";
    }
  }
  return {};
}

}  // namespace

void Section::Paragraph(std::string text) {
  blocks.push_back({Block::Kind::kParagraph, std::move(text), Table{}, {}, {}});
}
void Section::Note(std::string text) {
  blocks.push_back({Block::Kind::kNote, std::move(text), Table{}, {}, {}});
}
void Section::Warning(std::string text) {
  blocks.push_back({Block::Kind::kWarning, std::move(text), Table{}, {}, {}});
}
void Section::Add(Table table) {
  blocks.push_back({Block::Kind::kTable, "", std::move(table), {}, {}});
}
void Section::Add(std::vector<Figure> figures) {
  Block block{Block::Kind::kFigureRow, "", Table{}, Figure{}, {}};
  block.row = std::move(figures);
  blocks.push_back(std::move(block));
}

void Section::Add(Figure figure) {
  blocks.push_back({Block::Kind::kFigure, "", Table{}, std::move(figure), {}});
}

Section& Document::Add(std::string section_title, int level) {
  sections.push_back({std::move(section_title), level, {}});
  return sections.back();
}

std::string Document::Markdown() const {
  std::string out = fmt::format("# {}\n\n", title);
  for (const Section& section : sections) {
    if (section.level > 0) {
      out += fmt::format("{} {}\n\n", std::string(static_cast<std::size_t>(section.level), '#'),
                         section.title);
    }
    for (const Block& b : section.blocks) out += MarkdownBlock(b);
  }
  while (out.size() > 1 && out[out.size() - 1] == '\n' && out[out.size() - 2] == '\n') {
    out.pop_back();
  }
  return out;
}

std::string Document::Html() const {
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>\n"
      "body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}}\n"
      "h1{{font-size:1.6em}} h2{{font-size:1.25em;border-bottom:1px solid #ccc;margin-top:2em}}\n"
      "h3,h4{{font-size:1.05em}}\n"
      "table{{border-collapse:collapse;margin:0.8em 0 1.4em}}\n"
      "caption{{text-align:left;font-weight:bold;padding-bottom:0.3em}}\n"
      "th,td{{border:1px solid #ccc;padding:0.25em 0.6em;text-align:right}}\n"
      "th{{background:#f0f0f0}} td:first-child,th:first-child{{text-align:left}}\n"
      "figure{{margin:1em 0}} figure svg,figure img{{max-width:100%;height:auto}}\n"
      "figcaption{{font-style:italic}}\n"
      ".note{{border-left:3px solid #888;padding-left:0.6em}}\n"
      ".warning{{border-left:3px solid #d62728;padding-left:0.6em;background:#fff4f4}}\n"
      ".figure-row{{display:flex;flex-wrap:wrap;gap:1em}} .figure-row figure{{flex:1 1 420px;"
      "min-width:0}}\n"
      "@media print{{body{{max-width:none;margin:0;font-size:10pt}} "
      "h2{{break-after:avoid}} h3,h4{{break-after:avoid}} table,figure{{break-inside:avoid}} "
      "caption{{break-after:avoid}} .warning{{-webkit-print-color-adjust:exact;"
      "print-color-adjust:exact}} a{{color:inherit;text-decoration:none}}}}\n"
      "@page{{size:A4;margin:15mm}}\n"
      "</style>\n</head>\n<body>\n<h1>{}</h1>\n",
      XmlEscaped(title), HtmlText(title));
  for (const Section& section : sections) {
    const int level = std::clamp(section.level, 0, 6);
    if (level > 0) {
      out += fmt::format("<section>\n<h{0}>{1}</h{0}>\n", level, HtmlText(section.title));
    }
    for (const Block& b : section.blocks) out += HtmlBlock(b);
    if (level > 0) out += "</section>\n";
  }
  return out + "</body>\n</html>\n";
}

std::vector<std::filesystem::path> WriteFiles(const std::filesystem::path& directory,
                                              const std::vector<OutputFile>& files) {
  const auto create = [](const std::filesystem::path& folder) {
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) {
      throw OutputError(
          fmt::format("cannot write output (create the directory: {})", error.message()),
          folder.string());
    }
  };
  create(directory);
  std::vector<std::filesystem::path> written;
  for (const OutputFile& file : files) {
    written.push_back(directory / file.name);
    // A file in a folder ("colmap/images.txt").
    if (written.back().parent_path() != directory) create(written.back().parent_path());
    WriteFileAtomically(written.back(), file.content);
  }
  return written;
}

std::string OneIn(double n) {
  double rounded = 0.0;
  if (n > 0.0 && std::isfinite(n)) {
    const double magnitude = std::pow(10.0, std::floor(std::log10(n)) - 2.0);
    rounded = std::round(n / magnitude) * magnitude;
  }
  std::string digits = fmt::format("{:.0f}", rounded);
  for (int k = static_cast<int>(digits.size()) - 3; k > 0; k -= 3) digits.insert(k, ",");
  return "1 : " + digits;
}

}  // namespace rtcal::report
