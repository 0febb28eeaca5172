#include "rtcal/io/yaml_field.h"

#include <cctype>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "rtcal/core/input_file.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {

struct Field::Node {
  YAML::Node yaml;
};

namespace {

std::string Join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

InputLocation LocationOf(const YAML::Node& node, const std::string& file,
                         const std::string& field) {
  const YAML::Mark mark = node.Mark();
  return {file, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0, field};
}

}  // namespace

Field::Field(std::shared_ptr<const Node> node, std::string name, std::string file)
    : node_(std::move(node)), name_(std::move(name)), file_(std::move(file)) {}

Field Field::LoadFile(const std::filesystem::path& path, const char* what) {
  const std::string file = path.string();
  RequireRegularFile(path, what);
  try {
    return Field(std::make_shared<Node>(Node{YAML::LoadFile(file)}), "", file);
  } catch (const YAML::BadFile&) {
    throw InputError(fmt::format("cannot open the {}", what), {file, 0, 0, ""});
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("YAML syntax error: {}", e.msg),
                     {file, e.mark.line + 1, e.mark.column + 1, ""});
  } catch (const std::ios_base::failure& e) {
    // A read error after the open (the file vanished, an I/O error): yaml-cpp lets the stream's
    // exception through.
    throw InputError(fmt::format("cannot read the {}: {}", what, e.what()), {file, 0, 0, ""});
  }
}

Field Field::Parse(const std::string& yaml_text, const std::string& source) {
  try {
    return Field(std::make_shared<Node>(Node{YAML::Load(yaml_text)}), "", source);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("YAML syntax error: {}", e.msg),
                     {source, e.mark.line + 1, e.mark.column + 1, ""});
  }
}

bool Field::Has(const std::string& key) const { return node_->yaml.IsMap() && node_->yaml[key]; }

Field Field::operator[](const std::string& key) const {
  if (!node_->yaml.IsMap()) Fail("must be a mapping");
  const YAML::Node child = node_->yaml[key];
  if (!child) {
    throw InputError(fmt::format("{} is missing the required field '{}'",
                                 name_.empty() ? "the document" : name_, key),
                     LocationOf(node_->yaml, file_, Join(name_, key)));
  }
  return Field(std::make_shared<Node>(Node{child}), Join(name_, key), file_);
}

Field Field::operator[](std::size_t index) const {
  if (!node_->yaml.IsSequence()) Fail("must be a list");
  if (index >= node_->yaml.size()) {
    Fail(fmt::format("has {} elements, element {} is missing", node_->yaml.size(), index + 1));
  }
  return Field(std::make_shared<Node>(Node{node_->yaml[index]}),
               fmt::format("{}[{}]", name_, index), file_);
}

std::size_t Field::size() const {
  return node_->yaml.IsScalar() || node_->yaml.IsNull() ? 0 : node_->yaml.size();
}
bool Field::IsSequence() const { return node_->yaml.IsSequence(); }
bool Field::IsMap() const { return node_->yaml.IsMap(); }
bool Field::IsScalar() const { return node_->yaml.IsScalar(); }

namespace {

// What a node holds, for "got …" in messages.
std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsMap()) return "(a mapping)";
  if (node.IsSequence()) return "(a list)";
  return "(nothing)";
}

}  // namespace

double Field::Number() const {
  const YAML::Node& node = node_->yaml;
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (const std::optional<double> value = ParseNumber(text)) return *value;
    // YAML writes infinities and not-a-number as .inf and .nan; so may a careless number.
    std::string lower;
    for (const char c : text)
      lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos) {
      Fail("must be finite");
    }
  }
  Fail(fmt::format("must be a number, got '{}'", Describe(node)));
}

double Field::ScaledNumber(int power_of_ten) const {
  if (node_->yaml.IsScalar()) {
    if (const std::optional<double> value = ParseScaledNumber(node_->yaml.Scalar(), power_of_ten)) {
      return *value;
    }
  }
  const double value = Number();  // throws for what is no finite number, as any number field
  Fail(fmt::format("is {} × 1e{} once converted, which is not a finite number", value,
                   power_of_ten));
}

double Field::Positive() const {
  const double value = Number();
  if (!(value > 0)) Fail(fmt::format("must be > 0, got {}", value));
  return value;
}

int Field::Int(const char* expected) const {
  const std::int64_t value = Int64(expected);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    Fail(fmt::format("must be {}, got '{}'", expected, value));
  }
  return static_cast<int>(value);
}

std::int64_t Field::Int64(const char* expected) const {
  if (node_->yaml.IsScalar()) {
    if (const std::optional<std::int64_t> value = ParseInteger(node_->yaml.Scalar())) return *value;
  }
  Fail(fmt::format("must be {}, got '{}'", expected, Describe(node_->yaml)));
}

std::uint64_t Field::UInt64(const char* expected) const {
  if (node_->yaml.IsScalar()) {
    if (const std::optional<std::uint64_t> value = ParseUnsigned(node_->yaml.Scalar())) {
      return *value;
    }
  }
  Fail(fmt::format("must be {}, got '{}'", expected, Describe(node_->yaml)));
}

std::string Field::String() const {
  if (!node_->yaml.IsScalar()) {
    Fail(fmt::format("must be a string, got '{}'", Describe(node_->yaml)));
  }
  const std::string& text = node_->yaml.Scalar();
  // A NUL byte ("\0" in a quoted string) would cut every message that quotes the value, and
  // the file names and ids rtcal reads never hold one.
  if (text.find('\0') != std::string::npos) Fail("holds a NUL byte");
  return text;
}

bool Field::Bool() const {
  try {
    return node_->yaml.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(fmt::format("must be true or false, got '{}'", Describe(node_->yaml)));
  }
}

std::string Field::Choice(std::initializer_list<const char*> choices) const {
  const std::string value = String();
  for (const char* c : choices) {
    if (value == c) return value;
  }
  Fail(fmt::format("must be one of {}, got '{}'", fmt::join(choices, ", "), value));
}

double Field::Length() const {
  OnlyKeys({"value", "unit"});
  return (*this)["value"].Number() * MetresPer((*this)["unit"].Unit());
}

LengthUnit Field::Unit() const {
  return Parsed(
      [](const std::string& text, const std::string& name) { return ParseLengthUnit(text, name); });
}

io::Handedness Field::Handedness() const {
  return Choice<io::Handedness>(
      {{"right", io::Handedness::kRight}, {"left", io::Handedness::kLeft}});
}

std::vector<double> Field::Numbers(std::size_t count) const {
  if (!IsSequence() || (count > 0 && size() != count)) {
    Fail(count > 0 ? fmt::format("must be a list of {} numbers", count)
                   : std::string("must be a list of numbers"));
  }
  std::vector<double> numbers;
  for (std::size_t i = 0; i < size(); ++i) numbers.push_back((*this)[i].Number());
  return numbers;
}

Eigen::Vector2d Field::Vector2() const {
  const std::vector<double> v = Numbers(2);
  return {v[0], v[1]};
}

Eigen::Vector3d Field::Vector3() const {
  const std::vector<double> v = Numbers(3);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> Field::Strings() const {
  if (!IsSequence()) Fail("must be a list");
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < size(); ++i) strings.push_back((*this)[i].String());
  return strings;
}

std::vector<std::string> Field::ColumnNames() const {
  const std::vector<std::string> names = Strings();
  if (names.empty()) Fail("must name at least one column");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) (*this)[i].Fail("must be a column name, got an empty string");
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) (*this)[i].Fail("names column '" + names[i] + "' a second time");
    }
  }
  return names;
}

double Field::NumberOr(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].Number() : fallback;
}
double Field::PositiveOr(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].Positive() : fallback;
}
std::string Field::StringOr(const std::string& key, const std::string& fallback) const {
  return Has(key) ? (*this)[key].String() : fallback;
}
bool Field::BoolOr(const std::string& key, bool fallback) const {
  return Has(key) ? (*this)[key].Bool() : fallback;
}

void Field::RequireSchemaVersion(const std::string& key, int version) const {
  const Field field = (*this)[key];
  const int found = field.Int(fmt::format("the schema version {}", version).c_str());
  if (found != version) {
    field.Fail(fmt::format("must be {} (the schema this rtcal reads), got {}", version, found));
  }
}

void Field::OnlyKeys(const std::vector<std::string>& known) const {
  if (!node_->yaml.IsMap()) Fail("must be a mapping");
  const std::set<std::string> allowed(known.begin(), known.end());
  std::set<std::string> seen;
  for (const auto& entry : node_->yaml) {
    if (!entry.first.IsScalar()) {
      throw InputError(
          fmt::format("{} has a key that is not a name", name_.empty() ? "the document" : name_),
          LocationOf(entry.first, file_, name_));
    }
    const std::string key = entry.first.Scalar();
    const std::string field = Join(name_, key);
    if (!seen.insert(key).second) {
      throw InputError(fmt::format("{} is given twice", field),
                       LocationOf(entry.first, file_, field));
    }
    if (!allowed.count(key)) {
      throw InputError(
          fmt::format("{} is not a known field here (known: {})", field, fmt::join(known, ", ")),
          LocationOf(entry.first, file_, field));
    }
  }
}

InputLocation Field::Where() const { return LocationOf(node_->yaml, file_, name_); }

int Field::line() const { return Where().line; }

void Field::Fail(const std::string& problem) const {
  throw InputError(fmt::format("{} {}", name_.empty() ? "the document" : name_, problem), Where());
}

void Field::FailParse(const std::string& message) const { throw InputError(message, Where()); }

double Field::PositiveLength() const {
  const double metres = Length();
  if (!(metres > 0)) Fail("must be > 0");
  return metres;
}

}  // namespace rtcal::io
