#pragma once

/// \file
/// Reading YAML files against a schema: `io::Field` is one node of a parsed document together with
/// the path of keys that led to it, and every accessor either returns a validated value or throws
/// `rtcal::InputError` naming the file, the 1-based line and column, and the field
/// ("cameras[1].self_calibration[0]"). Every YAML format of rtcal (projects, camera calibrations,
/// target fields, scenarios, epoch sets, range files, surface jobs) is read through it.
///
/// ```cpp
/// const io::Field root = io::Field::LoadFile(path, "surface job file");
/// root.OnlyKeys({"rtcal_surface", "name", "points"});     // a misspelt key is an error
/// const io::Field points = root["points"];                 // missing: "… is missing the required
///                                                          //  field 'points'"
/// const double scale = points.NumberOr("scale", 1.0);
/// const LengthUnit unit = points["unit"].Unit();           // m, mm, um, ft or in
/// const double sigma_m = root["sigma"].Length();           // {value: 5, unit: mm} → 0.005
/// const auto hand = points["handedness"].Handedness();     // right | left
/// ```
///
/// Lengths are always written with their unit as `{value: V, unit: U}`; the reader returns metres.
/// The YAML library stays private to io: this header does not include it.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/io/handedness.h"

namespace rtcal::io {

class RTCAL_EXPORT Field {
 public:
  /// The document in the YAML file at `path`; `what` names the file's kind in errors ("project
  /// file"). An unreadable file or a syntax error is an `InputError` with its line and column.
  static Field LoadFile(const std::filesystem::path& path, const char* what);
  /// The document in `yaml_text`; `source` names it in errors (a path, or a test's name).
  static Field Parse(const std::string& yaml_text, const std::string& source);

  /// Whether this is a mapping with `key` (a key with an empty value counts as given).
  bool Has(const std::string& key) const;
  /// The value of `key`; fails when this is not a mapping or has no such key. The error names the
  /// missing field ("interior.c") at the mapping's line.
  Field operator[](const std::string& key) const;
  /// Element `index` of a sequence.
  Field operator[](std::size_t index) const;
  /// Number of elements of a sequence or entries of a mapping; 0 for a scalar.
  std::size_t size() const;
  bool IsSequence() const;
  bool IsMap() const;
  bool IsScalar() const;

  /// A finite number.
  double Number() const;
  /// A finite number > 0.
  double Positive() const;
  /// A finite number times 10^`power_of_ten`, rounded once (`ParseScaledNumber`): a length
  /// written in mm read as metres is `ScaledNumber(-3)`, which is exact where `Number() * 1e-3`
  /// can be off by an ulp, so that a file written with `FormatScaledNumber` reads back bit for bit.
  double ScaledNumber(int power_of_ten) const;
  /// A whole number; `expected` describes it in the error ("a whole number", "an exposure
  /// counter").
  int Int(const char* expected = "a whole number") const;
  std::int64_t Int64(const char* expected = "a whole number") const;
  std::uint64_t UInt64(const char* expected = "a whole number >= 0") const;
  std::string String() const;
  bool Bool() const;
  /// One of `choices`, returned as written.
  std::string Choice(std::initializer_list<const char*> choices) const;
  /// One of the names in `choices`, returned as its value: `Choice<Kind>({{"a", Kind::kA}, …})`.
  template <typename T>
  T Choice(std::initializer_list<std::pair<const char*, T>> choices) const;

  /// A length `{value: V, unit: U}`, metres.
  double Length() const;
  /// A length unit symbol: m, mm, um, ft or in.
  LengthUnit Unit() const;
  /// right or left.
  io::Handedness Handedness() const;

  /// A sequence of `count` finite numbers (any length when `count` is 0).
  std::vector<double> Numbers(std::size_t count = 0) const;
  /// `[x, y]` and `[x, y, z]`.
  Eigen::Vector2d Vector2() const;
  Eigen::Vector3d Vector3() const;
  /// A sequence of strings (point ids, names).
  std::vector<std::string> Strings() const;
  /// A non-empty sequence of distinct, non-empty names: the `columns` of a table without a
  /// header row.
  std::vector<std::string> ColumnNames() const;

  /// Optional fields: the value of `key` when given, else `fallback`.
  double NumberOr(const std::string& key, double fallback) const;
  double PositiveOr(const std::string& key, double fallback) const;
  std::string StringOr(const std::string& key, const std::string& fallback) const;
  bool BoolOr(const std::string& key, bool fallback) const;

  /// The text of this scalar parsed by `parse(text, name)`, a function that throws
  /// `InvalidArgumentError("<name> must be …, got …")` for text it does not accept (the pattern of
  /// `ParseLengthUnit`); that error becomes an `InputError` at this field.
  template <typename ParseFn>
  auto Parsed(ParseFn&& parse) const -> decltype(parse(std::string(), std::string()));

  /// Fails at `this[key]` unless it is the whole number `version`, the schema version of the
  /// format this document is read as: "rtcal_project must be 1 (the schema this rtcal reads),
  /// got 2".
  void RequireSchemaVersion(const std::string& key, int version) const;

  /// Rejects keys that the schema does not know, and keys given twice: a typo must not be
  /// silently ignored, and YAML would silently keep one of two equal keys.
  void OnlyKeys(const std::vector<std::string>& known) const;

  /// Throws an `InputError` "<field> <problem>" at this node.
  [[noreturn]] void Fail(const std::string& problem) const;
  /// File, line, column and field of this node.
  InputLocation Where() const;

  /// The path of keys: "" for the document, "stations[2].id" below it.
  const std::string& name() const { return name_; }
  const std::string& file() const { return file_; }
  /// 1-based line of the node, 0 when unknown.
  int line() const;

  struct Node;  ///< The YAML library's node (private to io).

  /// A length `{value: V, unit: U}` > 0, metres ("must be > 0" otherwise).
  double PositiveLength() const;

 private:
  Field(std::shared_ptr<const Node> node, std::string name, std::string file);
  [[noreturn]] void FailParse(const std::string& message) const;

  std::shared_ptr<const Node> node_;
  std::string name_;
  std::string file_;
};

template <typename T>
T Field::Choice(std::initializer_list<std::pair<const char*, T>> choices) const {
  const std::string value = String();
  std::string list;
  for (const auto& choice : choices) {
    if (value == choice.first) return choice.second;
    list += (list.empty() ? "" : ", ") + std::string(choice.first);
  }
  Fail("must be one of " + list + ", got '" + value + "'");
}

template <typename ParseFn>
auto Field::Parsed(ParseFn&& parse) const -> decltype(parse(std::string(), std::string())) {
  const std::string text = String();
  try {
    return parse(text, name_);
  } catch (const InvalidArgumentError& e) {
    FailParse(e.what());
  }
}

}  // namespace rtcal::io
