#include "rtcal/core/error.h"

#include <iterator>
#include <utility>

#include <fmt/format.h>

namespace rtcal {

const char* ErrorKindName(ErrorKind kind) noexcept {
  // Indexed by ErrorKind.
  static constexpr const char* kNames[] = {"invalid-argument", "input",  "geometry", "solve",
                                           "device",           "output", "internal"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(ErrorKind::kInternal) + 1);
  const auto k = static_cast<std::size_t>(kind);
  return k < std::size(kNames) ? kNames[k] : "unknown";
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

}  // namespace

Error::Error(ErrorKind kind, const std::string& message)
    : std::runtime_error(message), kind_(kind) {}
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
