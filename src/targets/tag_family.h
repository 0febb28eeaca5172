#pragma once

// apriltag's families by name, owned: the one place that maps a name to its create/destroy pair,
// for the detector and the renderer. Private: apriltag stays out of the public headers.

#include <memory>
#include <string>

#include <apriltag/apriltag.h>

namespace rtcal::targets::internal {

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*) = nullptr;
  void operator()(apriltag_family_t* family) const {
    if (family != nullptr && destroy != nullptr) destroy(family);
  }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

// The family called `name`; throws InvalidArgumentError naming the known ones otherwise.
FamilyPtr CreateFamily(const std::string& name);

}  // namespace rtcal::targets::internal
