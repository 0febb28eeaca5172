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

YamlWriter& YamlWriter::BeginMap(Style style) {
  if (style == Style::kFlow) emitter_->out << YAML::Flow;
  emitter_->out << YAML::BeginMap;
  return *this;
}

YamlWriter& YamlWriter::EndMap() {
  emitter_->out << YAML::EndMap;
  return *this;
}

YamlWriter& YamlWriter::BeginList(Style style) {
  if (style == Style::kFlow) emitter_->out << YAML::Flow;
  emitter_->out << YAML::BeginSeq;
  return *this;
}

YamlWriter& YamlWriter::EndList() {
  emitter_->out << YAML::EndSeq;
  return *this;
}

YamlWriter& YamlWriter::Key(const std::string& key) {
  emitter_->out << YAML::Key << key << YAML::Value;
  return *this;
}

YamlWriter& YamlWriter::Value(const std::string& text) {
  emitter_->out << text;
  return *this;
}

YamlWriter& YamlWriter::Value(const char* text) { return Value(std::string(text)); }

YamlWriter& YamlWriter::Value(double value) { return Value(FormatNumber(value)); }

YamlWriter& YamlWriter::Value(int value) {
  emitter_->out << value;
  return *this;
}

YamlWriter& YamlWriter::Value(std::int64_t value) {
  emitter_->out << value;
  return *this;
}

YamlWriter& YamlWriter::Value(bool value) {
  emitter_->out << value;
  return *this;
}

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

std::string YamlWriter::str() const {
  if (!emitter_->out.good()) {
    throw InternalError(fmt::format("YAML emitter: {}", emitter_->out.GetLastError()));
  }
  return emitter_->out.c_str();
}

}  // namespace rtcal::io
