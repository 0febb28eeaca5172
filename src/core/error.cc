#include "rtcal/core/error.h"

#include <iterator>
#include <utility>

#include <fmt/format.h>

#include "rtcal/core/enum_name.h"

namespace rtcal {

const char* ErrorKindName(ErrorKind kind) noexcept {
  static constexpr const char* kNames[] = {"invalid-argument", "input",  "geometry", "solve",
                                           "device",           "output", "internal"};
  return EnumName<ErrorKind::kInternal>(kNames, kind, "unknown");
}

std::string InputLocation::ToString() const {
  std::string parts;
  auto append = [&parts](const std::string& part) {
    if (!parts.empty()) parts += ", ";
    parts += part;
  };
  if (line > 0) append(fmt::format("line {}", line));
  if (column > 0) append(fmt::format("column {}", column));
  if (!field.empty()) append(fmt::format("field {}", field));
  if (file.empty()) return parts;
  return parts.empty() ? file : fmt::format("{}: {}", file, parts);
}

namespace {

std::string WithLocation(const std::string& problem, const InputLocation& where) {
  const std::string location = where.ToString();
  return location.empty() ? problem : fmt::format("{} ({})", problem, location);
}

// The length of the UTF-8 sequence starting at `text[i]` (1–4), or 0 when it is not valid there.
std::size_t Utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // no overlong forms
    if (lead == 0xED) high = 0x9F;  // no surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

// `message` safe to print: control characters but newline and tab, and bytes that are not UTF-8,
// become \xNN. Messages quote what an input held, and an input can hold anything: a NUL would cut
// what() short, a carriage return or an escape sequence rewrite the user's terminal.
std::string Printable(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (std::size_t i = 0; i < message.size();) {
    const auto c = static_cast<unsigned char>(message[i]);
    const std::size_t length = Utf8SequenceLength(message, i);
    const bool control = c < 0x20 ? (c != '\n' && c != '\t') : c == 0x7F;
    if (length == 0 || control) {
      out += fmt::format("\\x{:02X}", c);
      ++i;
    } else {
      out.append(message, i, length);
      i += length;
    }
  }
  return out;
}

}  // namespace

Error::Error(ErrorKind kind, const std::string& message)
    : std::runtime_error(Printable(message)), kind_(kind) {}
// Out-of-line destructors anchor each class's vtable and type_info in the library, so that a
// program catching these types across the shared-library boundary sees one type, not two.
Error::~Error() = default;

InvalidArgumentError::InvalidArgumentError(const std::string& parameter,
                                           const std::string& expected, const std::string& found)
    : Error(ErrorKind::kInvalidArgument,
            fmt::format("{} must be {}, got {}", parameter, expected, found)) {}
InvalidArgumentError::InvalidArgumentError(const std::string& message)
    : Error(ErrorKind::kInvalidArgument, message) {}
InvalidArgumentError::~InvalidArgumentError() = default;

InputError::InputError(const std::string& problem, InputLocation where)
    : Error(ErrorKind::kInput, WithLocation(problem, where)),
      problem_(problem),
      location_(std::move(where)) {}
InputError::~InputError() = default;

GeometryError::GeometryError(const std::string& message) : Error(ErrorKind::kGeometry, message) {}
GeometryError::~GeometryError() = default;

SolveError::SolveError(const std::string& message) : Error(ErrorKind::kSolve, message) {}
SolveError::~SolveError() = default;

DeviceError::DeviceError(const std::string& operation, int code, const std::string& code_name,
                         const std::string& code_text)
    : Error(ErrorKind::kDevice,
            fmt::format("{}: {} ({}): {}", operation, code_name, code, code_text)),
      code_(code),
      code_name_(code_name) {}
DeviceError::DeviceError(const std::string& message) : Error(ErrorKind::kDevice, message) {}
DeviceError::~DeviceError() = default;

OutputError::OutputError(const std::string& problem, std::string path)
    : Error(ErrorKind::kOutput, path.empty() ? problem : fmt::format("{}: {}", problem, path)),
      path_(std::move(path)) {}
OutputError::~OutputError() = default;

InternalError::InternalError(const std::string& message) : Error(ErrorKind::kInternal, message) {}
InternalError::~InternalError() = default;

}  // namespace rtcal
