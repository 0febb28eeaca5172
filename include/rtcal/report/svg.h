#pragma once

/// \file
/// SVG documents, written element by element, and the colours every picture of rtcal uses.
///
/// There is no plotting library among rtcal's dependencies; the pictures are a few kinds of
/// element (lines, polylines, circles, rectangles, text, an embedded raster), so they are
/// written here once and every report draws through `Svg`. Coordinates are SVG pixels, x to the
/// right and y downward, written to two decimals.
///
///     report::Svg svg(400, 300);
///     svg.Line(10, 10, 390, 10, report::Stroke("#444444"));
///     svg.Text(200, 30, "a < b", report::Font(14, report::Anchor::kMiddle));
///     const std::string document = svg.Finish();
///
/// Part of the report toolkit: needs only core and fmt.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rtcal/export.h"

namespace rtcal::report {

/// Text escaped for XML and HTML character data and attribute values; `&#39;` rather than
/// `&apos;` so that HTML 4 readers understand it too.
RTCAL_EXPORT std::string XmlEscaped(const std::string& text);

/// RFC 4648 base64 of `bytes` (for `data:` URIs).
RTCAL_EXPORT std::string Base64(const std::vector<std::uint8_t>& bytes);

/// An 8-bit colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  /// "#rrggbb".
  RTCAL_EXPORT std::string Hex() const;
};

/// The one colour scale of rtcal's pictures: diverging blue–white–red (ColorBrewer RdBu, 9
/// classes, interpolated), `t` in [-1, 1] (clamped; blue for negative, white at 0; a non-finite
/// `t` gives the white of 0).
RTCAL_EXPORT Rgb Diverging(double t);

/// The colour of series `k` (the ten "Tableau" colours, repeating), as "#rrggbb".
RTCAL_EXPORT const char* SeriesColour(std::size_t k);

/// How a shape is painted. Colours are SVG colours ("#1f77b4", "none").
struct Style {
  std::string stroke = "none";
  double stroke_width = 1.0;
  std::string fill = "none";
  double fill_opacity = 1.0;
  double stroke_opacity = 1.0;
  /// SVG stroke-dasharray, e.g. "6 3"; empty: solid.
  std::string dash;
  /// Further attributes written as given (already escaped), e.g. `class="iso-line"`.
  std::string attributes;
};

/// A stroked, unfilled shape.
inline Style Stroke(std::string colour, double width = 1.0, std::string dash = {}) {
  Style s;
  s.stroke = std::move(colour);
  s.stroke_width = width;
  s.dash = std::move(dash);
  return s;
}

/// A filled shape without outline.
inline Style Fill(std::string colour, double opacity = 1.0) {
  Style s;
  s.fill = std::move(colour);
  s.fill_opacity = opacity;
  return s;
}

enum class Anchor { kStart, kMiddle, kEnd };

struct TextStyle {
  double size = 11.0;  ///< Font size, pixels.
  Anchor anchor = Anchor::kStart;
  std::string fill = "#000000";
  bool bold = false;
  bool italic = false;
  /// Degrees, about the text's anchor point (−90: reads upward).
  double rotate = 0.0;
  /// Stretched (or squeezed) to this width, pixels, when > 0 (SVG textLength).
  double length = 0.0;
  /// A white outline under the glyphs, for legibility over colour.
  bool halo = false;
  /// Further attributes written as given (already escaped).
  std::string attributes;
};

inline TextStyle Font(double size, Anchor anchor = Anchor::kStart, std::string fill = "#000000") {
  TextStyle t;
  t.size = size;
  t.anchor = anchor;
  t.fill = std::move(fill);
  return t;
}

/// `style` in bold (a picture's title).
inline TextStyle Bold(TextStyle style) {
  style.bold = true;
  return style;
}

/// One SVG document, white background, sans-serif text.
class RTCAL_EXPORT Svg {
 public:
  /// `xml_declaration`: start with `<?xml version="1.0" encoding="UTF-8"?>` (a standalone file);
  /// without it the document starts with `<svg` (for inlining).
  Svg(double width, double height, bool xml_declaration = true);

  double width() const { return width_; }
  double height() const { return height_; }

  void Line(double x1, double y1, double x2, double y2, const Style& style);
  /// `points` in order; `closed` joins the last to the first.
  void Polyline(const std::vector<std::pair<double, double>>& points, const Style& style,
                bool closed = false);
  void Polygon(const std::vector<std::pair<double, double>>& points, const Style& style);
  void Circle(double cx, double cy, double r, const Style& style);
  void Rect(double x, double y, double width, double height, const Style& style);
  /// `text` is escaped here; (x, y) is the anchor on the baseline.
  void Text(double x, double y, const std::string& text, const TextStyle& style);
  /// An embedded PNG file (its bytes), drawn into the given box.
  void Png(double x, double y, double width, double height, const std::vector<std::uint8_t>& png);
  /// Opens a group `<g ATTRIBUTES>` (already escaped); `EndGroup` closes it.
  void BeginGroup(const std::string& attributes);
  void EndGroup();
  /// A line with a `<title>` tooltip (`title` is escaped here).
  void LineWithTitle(double x1, double y1, double x2, double y2, const Style& style,
                     const std::string& title);

  /// The document, closed.
  std::string Finish() const;

 private:
  double width_, height_;
  std::string body_;
};

}  // namespace rtcal::report
