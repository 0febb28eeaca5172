// The report toolkit: ticks, the SVG writer, charts, the colour scale, documents.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/report/document.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {
namespace {

void ExpectTicks(const std::vector<double>& got, const std::vector<double>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_NEAR(got[k], expected[k], 1e-12 * std::max(1.0, std::abs(expected[k]))) << k;
  }
}

TEST(Ticks, KnownAnswers) {
  ExpectTicks(NiceTicks(0, 10), {0, 2, 4, 6, 8, 10});
  ExpectTicks(NiceTicks(-250, 730), {-200, 0, 200, 400, 600});
  ExpectTicks(NiceTicks(-0.37, 1.42), {0, 0.5, 1.0});
  ExpectTicks(NiceTicks(1e-6, 9e-6), {1e-6, 2e-6, 3e-6, 4e-6, 5e-6, 6e-6, 7e-6, 8e-6, 9e-6});
  ExpectTicks(NiceTicks(5, 5), {5.0, 5.2, 5.4, 5.6, 5.8, 6.0});  // an empty range: [low, low + 1]
  ExpectTicks(NiceTicks(-3, 3, 4), {-2, 0, 2});
  // A tick within rounding of zero is zero, so that it prints as "0", not "-0" or "5.6e-17".
  const std::vector<double> across = NiceTicks(-0.3, 0.3);
  EXPECT_EQ(std::count(across.begin(), across.end(), 0.0), 1);
  EXPECT_DOUBLE_EQ(NiceStep(1.0, 10), 0.1);
  EXPECT_DOUBLE_EQ(NiceStep(7.0, 1), 10.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.0, 8), 1.0);
  ExpectTicks(LogTicks(3, 600), {5, 10, 20, 50, 100, 200, 500});
  EXPECT_TRUE(LogTicks(0, 10).empty());
  EXPECT_EQ(DecimalsFor(0.25), 2);
  EXPECT_EQ(DecimalsFor(5), 0);
  EXPECT_EQ(DecimalsFor(0.1), 1);
  EXPECT_EQ(FixedLabel(-0.0001, 2), "0.00");
  EXPECT_EQ(FixedLabel(-1.26, 1), "-1.3");
}

TEST(ColourScale, DivergingRunsBlueWhiteRed) {
  EXPECT_EQ(Diverging(-1).Hex(), "#2166ac");
  EXPECT_EQ(Diverging(0).Hex(), "#f7f7f7");
  EXPECT_EQ(Diverging(1).Hex(), "#b2182b");
  EXPECT_EQ(Diverging(0.25).Hex(), "#fddbc7");          // exactly the sixth anchor
  EXPECT_EQ(Diverging(-7).Hex(), Diverging(-1).Hex());  // clamped
  EXPECT_EQ(Diverging(std::numeric_limits<double>::quiet_NaN()).Hex(), "#f7f7f7");
  const Rgb half = Diverging(0.125);  // halfway between the fifth and sixth anchors
  EXPECT_EQ(half.r, 250);
  EXPECT_EQ(half.g, 233);
  EXPECT_EQ(half.b, 223);
  EXPECT_STREQ(SeriesColour(0), "#1f77b4");
  EXPECT_STREQ(SeriesColour(10), SeriesColour(0));
}

TEST(Text, EscapesAndFormats) {
  EXPECT_EQ(XmlEscaped("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(Base64({'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(Base64({'M', 'a'}), "TWE=");
  EXPECT_EQ(Base64({'M'}), "TQ==");
  EXPECT_EQ(OneIn(412345), "1 : 412,000");
  EXPECT_EQ(OneIn(999.6), "1 : 1,000");
  EXPECT_EQ(OneIn(87.25), "1 : 87");
  EXPECT_EQ(OneIn(2.5e6), "1 : 2,500,000");
  EXPECT_EQ(OneIn(0), "1 : 0");
  EXPECT_EQ(OneIn(std::numeric_limits<double>::infinity()), "1 : 0");
}

// A small XML well-formedness check: every element closed in order, attributes quoted, no raw
// '<' or stray '&' in text or values, one root element. Returns the root's name ("" on error,
// with `why`).
std::string CheckXml(const std::string& xml, std::string* why) {
  std::vector<std::string> open;
  std::string root;
  std::size_t i = 0;
  const auto fail = [&](const std::string& what) {
    *why = what + " at " + std::to_string(i);
    return std::string();
  };
  const auto entity_ok = [&](std::size_t at) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&#39;"}) {
      if (xml.compare(at, std::string(e).size(), e) == 0) return true;
    }
    return false;
  };
  if (xml.compare(0, 5, "<?xml") == 0) i = xml.find("?>") + 2;
  while (i < xml.size()) {
    if (xml[i] == '&' && !entity_ok(i)) return fail("a bare &");
    if (xml[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(xml[i]))) {
        return fail("text outside the root");
      }
      ++i;
      continue;
    }
    const bool closing = xml[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    std::string name;
    while (j < xml.size() && (std::isalnum(static_cast<unsigned char>(xml[j])) || xml[j] == ':')) {
      name += xml[j++];
    }
    if (name.empty()) return fail("a tag without a name");
    if (closing) {
      if (open.empty() || open.back() != name) return fail("</" + name + "> closes nothing open");
      open.pop_back();
      i = xml.find('>', j) + 1;
      continue;
    }
    if (open.empty() && !root.empty()) return fail("a second root");
    if (root.empty()) root = name;
    // Attributes: name="value" pairs up to '>' or '/>'.
    while (true) {
      while (std::isspace(static_cast<unsigned char>(xml[j]))) ++j;
      if (xml.compare(j, 2, "/>") == 0) {
        j += 2;
        break;
      }
      if (xml[j] == '>') {
        open.push_back(name);
        ++j;
        break;
      }
      const std::size_t eq = xml.find('=', j);
      if (eq == std::string::npos || xml[eq + 1] != '"') return fail("an unquoted attribute");
      const std::size_t end = xml.find('"', eq + 2);
      for (std::size_t k = eq + 2; k < end; ++k) {
        if (xml[k] == '<') return fail("'<' in an attribute");
        if (xml[k] == '&' && !entity_ok(k)) return fail("a bare & in an attribute");
      }
      j = end + 1;
    }
    i = j;
  }
  if (!open.empty()) return fail("<" + open.back() + "> left open");
  return root;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Svg, WritesAWellFormedDocument) {
  Svg svg(300, 200);
  svg.Line(0, 0, 10, 10, Stroke("#444444", 1.5, "4 2"));
  svg.Polyline({{0, 0}, {5, 5}, {10, 0}}, Stroke("#1f77b4"));
  svg.Polygon({{0, 0}, {5, 5}, {10, 0}}, Fill("#ff0000", 0.5));
  svg.Circle(5, 5, 2, Fill("#000000"));
  svg.Rect(1, 2, 3, 4, Stroke("#000000"));
  TextStyle rotated = Font(12, Anchor::kMiddle);
  rotated.rotate = -90;
  svg.Text(50, 50, "a < b & \"c\"", rotated);
  svg.BeginGroup("class=\"group\"");
  svg.LineWithTitle(0, 0, 1, 1, Stroke("#000000"), "P<1>: 2 µm");
  svg.EndGroup();
  svg.Png(0, 0, 2, 2, {0x89, 'P', 'N', 'G'});
  const std::string doc = svg.Finish();
  std::string why;
  EXPECT_EQ(CheckXml(doc, &why), "svg") << why << "\n" << doc;
  EXPECT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_NE(doc.find(">a &lt; b &amp; &quot;c&quot;</text>"), std::string::npos);
  EXPECT_NE(doc.find("transform=\"rotate(-90 50.00 50.00)\""), std::string::npos);
  EXPECT_NE(doc.find("stroke-dasharray=\"4 2\""), std::string::npos);
  EXPECT_NE(doc.find("fill-opacity=\"0.5\""), std::string::npos);
  EXPECT_NE(doc.find("<title>P&lt;1&gt;: 2 µm</title>"), std::string::npos);
  EXPECT_NE(doc.find("data:image/png;base64,iVBORw=="), std::string::npos);
  EXPECT_EQ(Svg(10, 10, false).Finish().rfind("<svg", 0), 0u);
}

TEST(Chart, DrawsAxesSeriesLegendAndTitles) {
  Plot plot;
  plot.title = "panel <1>";
  plot.x.label = "time (ms)";
  plot.y.label = "dz (mm)";
  Series line;
  line.label = "P1";
  line.x = {0, 1, 2, 3};
  line.y = {0.0, 0.4, 0.7, 0.9};
  line.y_low = {-0.1, 0.3, 0.6, 0.8};
  line.y_high = {0.1, 0.5, 0.8, 1.0};
  Series points;
  points.kind = Series::Kind::kPoints;
  points.x = {0.5, 1.5};
  points.y = {0.2, 0.6};
  Series bars;
  bars.kind = Series::Kind::kBars;
  bars.label = "counts";
  bars.x = {1, 2};
  bars.y = {0.5, 0.0};  // a zero bar is not drawn
  bars.attributes = "class=\"bin\"";
  plot.series = {line, points, bars};
  plot.y_references = {{0.5, "half", "#888888", "5 3"}};
  const std::string svg = ChartSvg({"Deflection & time", "±1σ", {plot}});
  std::string why;
  EXPECT_EQ(CheckXml(svg, &why), "svg") << why;
  EXPECT_EQ(Count(svg, "<polyline"), 1);          // the joined series
  EXPECT_EQ(Count(svg, "<circle"), 4 + 2 + 1);    // markers and the legend's marker
  EXPECT_EQ(Count(svg, "class=\"bin\""), 1 + 1);  // one bar and its legend swatch
  EXPECT_NE(svg.find(">Deflection &amp; time</text>"), std::string::npos);
  EXPECT_NE(svg.find(">±1σ</text>"), std::string::npos);
  EXPECT_NE(svg.find(">panel &lt;1&gt;</text>"), std::string::npos);
  EXPECT_NE(svg.find(">P1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">counts</text>"), std::string::npos);
  EXPECT_NE(svg.find(">half</text>"), std::string::npos);
  EXPECT_NE(svg.find(">dz (mm)</text>"), std::string::npos);
  // The x ticks of [0, 3] padded by 5 %: 0, 0.5, … 3.0, labelled with one decimal.
  EXPECT_NE(svg.find(">1.5</text>"), std::string::npos);
  EXPECT_NE(svg.find(">3.0</text>"), std::string::npos);

  Plot log;
  log.x.scale = AxisScale::kLog;
  log.y.scale = AxisScale::kLog;
  log.y.format = [](double n) { return OneIn(n); };
  Series s;
  s.x = {8, 16};
  s.y = {1e5, 3e5};
  log.series = {s};
  const std::string log_svg = ChartSvg({"", "", {log, log}, 2, 600, 300, false});
  EXPECT_EQ(CheckXml(log_svg, &why), "svg") << why;
  EXPECT_EQ(log_svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(Count(log_svg, "<polyline"), 2);
  EXPECT_NE(log_svg.find(">1 : 200,000</text>"), std::string::npos);
  EXPECT_NE(log_svg.find(">10</text>"), std::string::npos);
}

TEST(Chart, RefusesValuesALogarithmicAxisCannotShow) {
  // log10 of 0 or less would write inf or NaN into the SVG: the chart says which axis instead.
  Plot plot;
  plot.y.label = "precision";
  plot.y.scale = AxisScale::kLog;
  Series s;
  s.x = {1, 2, 3};
  s.y = {1e5, 0.0, 3e5};
  plot.series = {s};
  try {
    ChartSvg({"", "", {plot}});
    ADD_FAILURE() << "no error for a zero on a logarithmic axis";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("logarithmic y axis 'precision'"), std::string::npos)
        << e.what();
  }
  plot.series.front().y = {1e5, 2e5, 3e5};
  plot.y_references = {{-1.0, "below zero", "#888888", "5 3"}};
  EXPECT_THROW(ChartSvg({"", "", {plot}}), InvalidArgumentError);
  plot.y_references.clear();
  plot.y.low = 0.0;  // a given range must be positive too
  plot.y.high = 1e6;
  EXPECT_THROW(ChartSvg({"", "", {plot}}), InvalidArgumentError);
  plot.y.low = 1e4;
  EXPECT_EQ(ChartSvg({"", "", {plot}}).find("inf"), std::string::npos);
}

Document SmallDocument() {
  Document doc{"T & U", {}};
  doc.Add("", 0).Paragraph("Under the **title**, with `code`.");
  Section& s = doc.Add("Numbers");
  s.Add(Table{"Caption", {"name", "value"}, {Align::kLeft, Align::kRight}, {{"a|b", "1.5"}}});
  s.Note("a note");
  s.Warning("a warning");
  doc.Add("Sub", 3).Add(Figure{"plot.svg", "plot", "The plot.", "<svg xmlns=\"x\"></svg>\n"});
  return doc;
}

TEST(Document, RendersMarkdown) {
  EXPECT_EQ(SmallDocument().Markdown(),
            "# T & U\n\n"
            "Under the **title**, with `code`.\n\n"
            "## Numbers\n\n"
            "**Caption**\n\n"
            "| name | value |\n"
            "|:---|---:|\n"
            "| a\\|b | 1.5 |\n\n"
            "> **Note.** a note\n\n"
            "> **Warning.** a warning\n\n"
            "### Sub\n\n"
            "![plot](plot.svg)\n\n"
            "*The plot.*\n");
}

TEST(Document, RendersHtml) {
  const std::string html = SmallDocument().Html();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>T &amp; U</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>T &amp; U</h1>"), std::string::npos);
  EXPECT_NE(html.find("<p>Under the <strong>title</strong>, with <code>code</code>.</p>"),
            std::string::npos);
  EXPECT_NE(html.find("<section>\n<h2>Numbers</h2>"), std::string::npos);
  EXPECT_NE(html.find("<caption>Caption</caption>"), std::string::npos);
  EXPECT_NE(html.find("<tr><th style=\"text-align:left\">name</th><th "
                      "style=\"text-align:right\">value</th></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<td style=\"text-align:left\">a|b</td>"), std::string::npos);
  EXPECT_NE(html.find("class=\"warning\""), std::string::npos);
  EXPECT_NE(html.find("<h3>Sub</h3>"), std::string::npos);
  EXPECT_NE(html.find("<figure>\n<svg xmlns=\"x\"></svg>\n<figcaption>The plot.</figcaption>"),
            std::string::npos);
  EXPECT_EQ(Count(html, "<section>"), Count(html, "</section>"));
  EXPECT_EQ(html.substr(html.size() - 16), "</body>\n</html>\n");
  // Without SVG the figure links its file.
  Document linked{"x", {}};
  linked.Add("s").Add(Figure{"a.png", "a", "", ""});
  EXPECT_NE(linked.Html().find("<img src=\"a.png\" alt=\"a\">"), std::string::npos);
}

TEST(WriteFiles, WritesEachFileAndCreatesTheDirectory) {
  const auto dir = std::filesystem::temp_directory_path() / "rtcal_report_write_files";
  std::filesystem::remove_all(dir);
  const auto written = WriteFiles(dir / "sub", {{"a.md", "# a\n"}, {"b.svg", "<svg/>"}});
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[0], dir / "sub" / "a.md");
  std::ifstream in(written[1]);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "<svg/>");
  // A file where the directory should be.
  EXPECT_THROW(WriteFiles(dir / "sub" / "a.md", {{"c", "x"}}), OutputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rtcal::report
