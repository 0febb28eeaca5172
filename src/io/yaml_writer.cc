#include "rtcal/io/yaml_writer.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/core/error.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {

struct YamlWriter::Emitter {
  YAML::Emitter out;
};

YamlWriter::YamlWriter() : emitter_(std::make_unique<Emitter>()) {}
YamlWriter::~YamlWriter() = default;

template <typename T>
YamlWriter& YamlWriter::Emit(const T& item) {
  emitter_->out << item;
  return *this;
}

YamlWriter& YamlWriter::BeginMap(Style style) {
  if (style == Style::kFlow) Emit(YAML::Flow);
  return Emit(YAML::BeginMap);
}

YamlWriter& YamlWriter::EndMap() { return Emit(YAML::EndMap); }

YamlWriter& YamlWriter::BeginList(Style style) {
  if (style == Style::kFlow) Emit(YAML::Flow);
  return Emit(YAML::BeginSeq);
}

YamlWriter& YamlWriter::EndList() { return Emit(YAML::EndSeq); }

YamlWriter& YamlWriter::Key(const std::string& key) {
  return Emit(YAML::Key).Emit(key).Emit(YAML::Value);
}

YamlWriter& YamlWriter::Value(const std::string& text) { return Emit(text); }

YamlWriter& YamlWriter::Value(const char* text) { return Value(std::string(text)); }

YamlWriter& YamlWriter::Value(double value) { return Value(FormatNumber(value)); }

// Integers as text of our own: yaml-cpp prints them through a std::stringstream, which takes the
// global locale — under de_DE 1000 became "1.000", read back as one.
YamlWriter& YamlWriter::Value(int value) { return Value(fmt::format("{}", value)); }

YamlWriter& YamlWriter::Value(std::int64_t value) { return Value(fmt::format("{}", value)); }

YamlWriter& YamlWriter::Value(bool value) { return Emit(value); }

YamlWriter& YamlWriter::Length(double metres, LengthUnit unit) {
  return BeginMap(Style::kFlow)
      .Key("value")
      .Value(fmt::format("{:.12g}", metres / MetresPer(unit)))
      .Key("unit")
      .Value(LengthUnitSymbol(unit))
      .EndMap();
}

YamlWriter& YamlWriter::Strings(const std::vector<std::string>& texts, Style style) {
  BeginList(style);
  for (const std::string& text : texts) Value(text);
  return EndList();
}

YamlWriter& YamlWriter::Numbers(const std::vector<double>& values, Style style) {
  BeginList(style);
  for (const double value : values) Value(value);
  return EndList();
}

std::string YamlWriter::str() const {
  if (!emitter_->out.good()) {
    throw InternalError(fmt::format("YAML emitter: {}", emitter_->out.GetLastError()));
  }
  return emitter_->out.c_str();
}

}  // namespace rtcal::io
