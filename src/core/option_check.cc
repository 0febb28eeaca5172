#include "rtcal/core/option_check.h"

#include <utility>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal {

OptionCheck::OptionCheck(std::string owner) : owner_(std::move(owner)) {}

void OptionCheck::operator()(bool ok, const char* name, const char* expected, double value) const {
  if (!ok) (*this)(false, name, expected, fmt::format("{}", value));
}

void OptionCheck::operator()(bool ok, const char* name, const char* expected,
                             const std::string& found) const {
  if (ok) return;
  throw InvalidArgumentError(owner_.empty() ? name : fmt::format("{}::{}", owner_, name), expected,
                             found);
}

}  // namespace rtcal
