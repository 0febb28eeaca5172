#pragma once

// A YAML node with the path of keys that led to it, for the io module's YAML readers (surface
// jobs, projects, scenarios): every error names file, line and field. yaml-cpp reports positions
// but knows nothing of a schema; this is the thin layer that turns its nodes into validated values.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::io {

class Field {
 public:
  Field(YAML::Node node, std::string name, std::string file)
      : node_(std::move(node)), name_(std::move(name)), file_(std::move(file)) {}

  bool Has(const std::string& key) const { return node_.IsMap() && node_[key]; }
  Field operator[](const std::string& key) const {
    if (!node_.IsMap()) Fail("must be a mapping");
    const YAML::Node child = node_[key];
    if (!child) Fail(fmt::format("is missing the required field '{}'", key));
    return Field(child, name_.empty() ? key : name_ + "." + key, file_);
  }
  Field operator[](std::size_t index) const {
    return Field(node_[index], fmt::format("{}[{}]", name_, index), file_);
  }
  std::size_t size() const { return node_.size(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsMap() const { return node_.IsMap(); }

  template <typename T>
  T As(const char* expected) const {
    try {
      return node_.as<T>();
    } catch (const YAML::Exception&) {
      Fail(fmt::format("must be {}, got '{}'", expected, Text()));
    }
  }
  double Number() const {
    const double value = As<double>("a number");
    if (!std::isfinite(value)) Fail("must be finite");
    return value;
  }
  double Positive() const {
    const double value = Number();
    if (!(value > 0)) Fail(fmt::format("must be > 0, got {}", value));
    return value;
  }
  std::string String() const { return As<std::string>("a string"); }
  bool Bool() const { return As<bool>("true or false"); }
  std::string Choice(std::initializer_list<const char*> choices) const {
    const std::string value = String();
    std::string list;
    for (const char* c : choices) {
      if (value == c) return value;
      list += (list.empty() ? "" : ", ") + std::string(c);
    }
    Fail(fmt::format("must be one of {}, got '{}'", list, value));
  }
  // {value: V, unit: U} → metres.
  double Length() const {
    const double value = (*this)["value"].Number();
    const std::string unit = (*this)["unit"].String();
    try {
      return value * MetresPer(ParseLengthUnit(unit, name_ + ".unit"));
    } catch (const InvalidArgumentError& e) {
      (*this)["unit"].Fail(fmt::format("must be one of m, mm, um, ft, in, got '{}'", unit));
    }
  }
  // A length unit symbol.
  LengthUnit Unit() const {
    const std::string unit = String();
    try {
      return ParseLengthUnit(unit, name_);
    } catch (const InvalidArgumentError&) {
      Fail(fmt::format("must be one of m, mm, um, ft, in, got '{}'", unit));
    }
  }
  const std::string& name() const { return name_; }
  const std::string& file() const { return file_; }
  int line() const { return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }
  // Rejects keys that the schema does not know: a typo must not be silently ignored.
  void OnlyKeys(std::initializer_list<const char*> known) const {
    if (!node_.IsMap()) Fail("must be a mapping");
    const std::set<std::string> allowed(known.begin(), known.end());
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar())
        Field(entry.first, name_, file_).Fail("has a key that is not a name");
      const std::string key = entry.first.Scalar();
      // yaml-cpp keeps one of two equal keys silently; a job that says a thing twice is wrong.
      if (!seen.insert(key).second) {
        Field(entry.first, name_.empty() ? key : name_ + "." + key, file_).Fail("is given twice");
      }
      if (!allowed.count(key)) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        Field(entry.first, name_.empty() ? key : name_ + "." + key, file_)
            .Fail(fmt::format("is not a known field here (known: {})", list));
      }
    }
  }
  [[noreturn]] void Fail(const std::string& problem) const {
    const YAML::Mark mark = node_.Mark();
    throw InputError(fmt::format("{} {}", name_.empty() ? "the document" : name_, problem),
                     InputLocation{file_, mark.line >= 0 ? mark.line + 1 : 0,
                                   mark.column >= 0 ? mark.column + 1 : 0, name_});
  }

 private:
  std::string Text() const {
    try {
      return node_.IsScalar() ? node_.Scalar()
                              : "(a " + std::string(node_.IsMap() ? "mapping" : "list") + ")";
    } catch (const YAML::Exception&) {
      return "?";
    }
  }
  YAML::Node node_;
  std::string name_;
  std::string file_;
};

/// A camera parameter by its name (`CollinearityModel::ParameterName`: "c", "x0", "K1", …), as
/// projects and scenarios list a self-calibration set; lower case accepted.
inline camera::CollinearityModel::Parameter CameraParameter(const Field& field) {
  using Model = camera::CollinearityModel;
  const std::string text = field.String();
  std::string list;
  for (int k = 0; k < Model::kNumParameters; ++k) {
    const auto parameter = static_cast<Model::Parameter>(k);
    const std::string name = Model::ParameterName(parameter);
    list += (list.empty() ? "" : ", ") + name;
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (text == name || text == lower) return parameter;
  }
  field.Fail(fmt::format("must be a camera parameter ({}), got '{}'", list, text));
}

/// Loads a YAML file; `what` names it in the errors ("project file").
inline YAML::Node LoadYamlFile(const std::filesystem::path& path, const char* what) {
  const std::string file = path.string();
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(fmt::format("cannot open the {}", what), {file, 0, 0, ""});
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("YAML syntax error: {}", e.msg),
                     {file, e.mark.line + 1, e.mark.column + 1, ""});
  }
}

}  // namespace rtcal::io
