#pragma once

/// \file
/// The check of an options struct's fields, for its `CheckOptions`:
///
///     const OptionCheck require("DotDetectorOptions");
///     require(o.min_contrast > 0 && o.min_contrast < 1, "min_contrast", "in (0, 1)",
///             o.min_contrast);
///
/// throws `InvalidArgumentError("DotDetectorOptions::min_contrast", "in (0, 1)", "1.5")` unless
/// the condition holds.

#include <string>

#include "rtcal/export.h"

namespace rtcal {

class RTCAL_EXPORT OptionCheck {
 public:
  /// `owner` names the struct ("DotDetectorOptions"); empty: the bare field names.
  explicit OptionCheck(std::string owner = {});

  /// Throws `InvalidArgumentError("<owner>::<name>", expected, found)` unless `ok`: a number is
  /// written as fmt's "{}" writes a double (whole numbers without a decimal point), a string as
  /// it is.
  void operator()(bool ok, const char* name, const char* expected, double value) const;
  void operator()(bool ok, const char* name, const char* expected, const std::string& found) const;

 private:
  std::string owner_;
};

}  // namespace rtcal
