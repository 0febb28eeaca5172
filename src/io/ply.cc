#include "rtcal/io/ply.h"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"

namespace rtcal::io {

namespace {

const char* TypeName(PlyType type) {
  static constexpr const char* kNames[] = {"double", "int", "uchar"};  // indexed by PlyType
  return EnumName<PlyType::kUchar>(kNames, type, "double");
}

void CheckName(const std::string& name, const char* what) {
  if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
    throw InvalidArgumentError(what, "a PLY name without white space", "'" + name + "'");
  }
}

}  // namespace

std::string PlyText(const std::vector<std::string>& comments,
                    const std::vector<PlyElement>& elements) {
  std::string out = "ply\nformat ascii 1.0\n";
  auto to = std::back_inserter(out);
  for (std::string comment : comments) {
    for (char& c : comment) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    fmt::format_to(to, "comment {}\n", comment);
  }
  for (const PlyElement& element : elements) {
    CheckName(element.name, "element name");
    fmt::format_to(to, "element {} {}\n", element.name, element.rows.size());
    for (const PlyProperty& property : element.properties) {
      CheckName(property.name, "property name");
      fmt::format_to(to, "property {} {}\n", TypeName(property.type), property.name);
    }
  }
  out += "end_header\n";
  for (const PlyElement& element : elements) {
    for (std::size_t r = 0; r < element.rows.size(); ++r) {
      const std::vector<double>& row = element.rows[r];
      if (row.size() != element.properties.size()) {
        throw InvalidArgumentError(fmt::format("{} {}", element.name, r),
                                   fmt::format("{} values", element.properties.size()),
                                   fmt::format("{}", row.size()));
      }
      for (std::size_t k = 0; k < row.size(); ++k) {
        const double value = row[k];
        const PlyType type = element.properties[k].type;
        const double low = type == PlyType::kUchar ? 0.0 : -2147483648.0;
        const double high = type == PlyType::kUchar ? 255.0 : 2147483647.0;
        if (!std::isfinite(value) || (type != PlyType::kDouble && (value != std::floor(value) ||
                                                                   value < low || value > high))) {
          throw InvalidArgumentError(
              fmt::format("{} {} {}", element.name, r, element.properties[k].name),
              fmt::format("a finite {}", TypeName(type)), fmt::format("{}", value));
        }
        if (k > 0) out += ' ';
        if (type == PlyType::kDouble) {
          fmt::format_to(to, "{}", value);
        } else {
          fmt::format_to(to, "{}", static_cast<long long>(value));
        }
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace rtcal::io
