#pragma once

/// \file
/// Writing YAML: a thin layer over the YAML library's emitter, so that every writer of rtcal's
/// YAML formats (projects, epoch sets) emits the same way and the library stays private to io.
///
/// ```cpp
/// io::YamlWriter out;
/// out.BeginMap();
/// out.Key("rtcal_epochs").Value(1);
/// out.Key("alpha").Value(0.05);                      // shortest text that reads back exactly
/// out.Key("sigma").Length(0.0005, LengthUnit::kMillimetres);   // {value: 0.5, unit: mm}
/// out.Key("ids").Strings({"a", "b"});                // [a, b]
/// out.EndMap();
/// WriteFileAtomically(path, out.str() + "\n");
/// ```

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rtcal/core/units.h"
#include "rtcal/export.h"

namespace rtcal::io {

class RTCAL_EXPORT YamlWriter {
 public:
  /// Block style puts each entry on its own line; flow style writes `{a: 1, b: 2}`, `[1, 2]`.
  enum class Style { kBlock, kFlow };

  YamlWriter();
  ~YamlWriter();
  YamlWriter(const YamlWriter&) = delete;
  YamlWriter& operator=(const YamlWriter&) = delete;

  YamlWriter& BeginMap(Style style = Style::kBlock);
  YamlWriter& EndMap();
  YamlWriter& BeginList(Style style = Style::kBlock);
  YamlWriter& EndList();
  /// The key of the next value in a mapping.
  YamlWriter& Key(const std::string& key);
  YamlWriter& Value(const std::string& text);
  YamlWriter& Value(const char* text);
  /// The shortest text that reads back as exactly `value`.
  YamlWriter& Value(double value);
  YamlWriter& Value(int value);
  YamlWriter& Value(std::int64_t value);
  YamlWriter& Value(bool value);
  /// `{value: V, unit: U}` with V = `metres` in `unit` to 12 significant digits: picometres on a
  /// dish, and a file a person can read (5.4864 m rather than 5.486400000000001 m).
  YamlWriter& Length(double metres, LengthUnit unit);
  /// A list of texts, flow style by default.
  YamlWriter& Strings(const std::vector<std::string>& texts, Style style = Style::kFlow);
  /// A list of numbers, each as `Value(double)` writes it; flow style by default.
  YamlWriter& Numbers(const std::vector<double>& values, Style style = Style::kFlow);

  /// The document so far; throws `InternalError` when the calls did not form one (an unclosed
  /// mapping, a key without a value).
  std::string str() const;

 private:
  /// Passes one item to the YAML library's emitter.
  template <typename T>
  YamlWriter& Emit(const T& item);

  struct Emitter;
  std::unique_ptr<Emitter> emitter_;
};

}  // namespace rtcal::io
