#pragma once

// Escapes text for XML and HTML character data and attribute values (SVG, the HTML report).
// `&#39;` rather than `&apos;` so that HTML 4 readers understand it too.

#include <string>

namespace rtcal {

inline std::string XmlEscaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace rtcal
