#include "rtcal/report/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <fmt/format.h>

namespace rtcal::report {
namespace {

// Shape attributes, the defaults left out: `fill` always (SVG's default is black), the stroke
// only when there is one.
std::string Paint(const Style& s) {
  std::string out = fmt::format(" fill=\"{}\"", s.fill);
  if (s.fill != "none" && s.fill_opacity < 1.0) {
    out += fmt::format(" fill-opacity=\"{:g}\"", s.fill_opacity);
  }
  if (s.stroke != "none") {
    out += fmt::format(" stroke=\"{}\" stroke-width=\"{:g}\"", s.stroke, s.stroke_width);
    if (s.stroke_opacity < 1.0) out += fmt::format(" stroke-opacity=\"{:g}\"", s.stroke_opacity);
    if (!s.dash.empty()) out += fmt::format(" stroke-dasharray=\"{}\"", s.dash);
  }
  if (!s.attributes.empty()) out += " " + s.attributes;
  return out;
}

std::string Points(const std::vector<std::pair<double, double>>& points) {
  std::string out;
  for (const auto& [x, y] : points)
    out += fmt::format("{}{:.2f},{:.2f}", out.empty() ? "" : " ", x, y);
  return out;
}

}  // namespace

std::string XmlEscaped(const std::string& text) {
  static const std::map<char, const char*> kEntities{
      {'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}, {'\'', "&#39;"}};
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto entity = kEntities.find(ch);
    if (entity == kEntities.end()) {
      out += ch;
    } else {
      out += entity->second;
    }
  }
  return out;
}

std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    const std::uint32_t b0 = bytes[k];
    const std::uint32_t b1 = k + 1 < bytes.size() ? bytes[k + 1] : 0;
    const std::uint32_t b2 = k + 2 < bytes.size() ? bytes[k + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += k + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += k + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

std::string Rgb::Hex() const { return fmt::format("#{:02x}{:02x}{:02x}", r, g, b); }

Rgb Diverging(double t) {
  static constexpr std::array<Rgb, 9> kAnchors{{{33, 102, 172},
                                                {67, 147, 195},
                                                {146, 197, 222},
                                                {209, 229, 240},
                                                {247, 247, 247},
                                                {253, 219, 199},
                                                {244, 165, 130},
                                                {214, 96, 77},
                                                {178, 24, 43}}};
  if (!std::isfinite(t)) t = 0.0;
  const double s = (std::clamp(t, -1.0, 1.0) + 1.0) * 0.5 * (kAnchors.size() - 1);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(s), kAnchors.size() - 2);
  const double f = s - static_cast<double>(k);
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  return {mix(kAnchors[k].r, kAnchors[k + 1].r), mix(kAnchors[k].g, kAnchors[k + 1].g),
          mix(kAnchors[k].b, kAnchors[k + 1].b)};
}

const char* SeriesColour(std::size_t k) {
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                             "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  return kColours[k % (sizeof kColours / sizeof *kColours)];
}

Svg::Svg(double width, double height, bool xml_declaration) : width_(width), height_(height) {
  if (xml_declaration) body_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  body_ += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "width=\"{0:g}\" height=\"{1:g}\" viewBox=\"0 0 "
      "{0:g} {1:g}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n",
      width, height);
}

void Svg::Line(double x1, double y1, double x2, double y2, const Style& style) {
  body_ += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"{}/>\n", x1,
                       y1, x2, y2, Paint(style));
}

void Svg::LineWithTitle(double x1, double y1, double x2, double y2, const Style& style,
                        const std::string& title) {
  body_ += fmt::format(
      "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"{}><title>{}</title></line>\n",
      x1, y1, x2, y2, Paint(style), XmlEscaped(title));
}

void Svg::Polyline(const std::vector<std::pair<double, double>>& points, const Style& style,
                   bool closed) {
  body_ += fmt::format("<{} points=\"{}\"{} stroke-linejoin=\"round\"/>\n",
                       closed ? "polygon" : "polyline", Points(points), Paint(style));
}

void Svg::Polygon(const std::vector<std::pair<double, double>>& points, const Style& style) {
  Polyline(points, style, true);
}

void Svg::Circle(double cx, double cy, double r, const Style& style) {
  body_ += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\"{}/>\n", cx, cy, r,
                       Paint(style));
}

void Svg::Rect(double x, double y, double width, double height, const Style& style) {
  body_ += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\"{}/>\n",
                       x, y, width, height, Paint(style));
}

void Svg::Text(double x, double y, const std::string& text, const TextStyle& style) {
  std::string attributes = fmt::format(" font-size=\"{:g}\"", style.size);
  if (style.anchor != Anchor::kStart) {
    attributes +=
        fmt::format(" text-anchor=\"{}\"", style.anchor == Anchor::kMiddle ? "middle" : "end");
  }
  if (style.fill != "#000000") attributes += fmt::format(" fill=\"{}\"", style.fill);
  if (style.bold) attributes += " font-weight=\"bold\"";
  if (style.italic) attributes += " font-style=\"italic\"";
  if (style.rotate != 0.0) {
    attributes += fmt::format(" transform=\"rotate({:g} {:.2f} {:.2f})\"", style.rotate, x, y);
  }
  if (style.length > 0.0) {
    attributes +=
        fmt::format(" textLength=\"{:.2f}\" lengthAdjust=\"spacingAndGlyphs\"", style.length);
  }
  if (style.halo) {
    attributes +=
        " stroke=\"#ffffff\" stroke-width=\"3\" stroke-opacity=\"0.8\" paint-order=\"stroke\"";
  }
  if (!style.attributes.empty()) attributes += " " + style.attributes;
  body_ += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\"{}>{}</text>\n", x, y, attributes,
                       XmlEscaped(text));
}

void Svg::Png(double x, double y, double width, double height,
              const std::vector<std::uint8_t>& png) {
  body_ += fmt::format(
      "<image x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
      "preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,{}\"/>\n",
      x, y, width, height, Base64(png));
}

void Svg::BeginGroup(const std::string& attributes) {
  body_ += attributes.empty() ? std::string("<g>\n") : "<g " + attributes + ">\n";
}

void Svg::EndGroup() { body_ += "</g>\n"; }

std::string Svg::Finish() const { return body_ + "</svg>\n"; }

}  // namespace rtcal::report
