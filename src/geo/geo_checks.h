#pragma once

// Argument checks shared by the geo sources (private header).

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/geodetic.h"

namespace rtcal::geo::internal {

inline void CheckFinite(const Eigen::Vector3d& point, const char* what) {
  if (!point.allFinite()) {
    throw InvalidArgumentError(what, "finite coordinates",
                               fmt::format("({}, {}, {})", point.x(), point.y(), point.z()));
  }
}

inline void CheckGeodetic(const Geodetic& geodetic, const char* what) {
  if (!std::isfinite(geodetic.latitude_rad) || !std::isfinite(geodetic.longitude_rad) ||
      !std::isfinite(geodetic.height_m)) {
    throw InvalidArgumentError(what, "finite latitude, longitude and height",
                               fmt::format("({}, {}, {})", geodetic.latitude_rad,
                                           geodetic.longitude_rad, geodetic.height_m));
  }
  if (std::abs(geodetic.latitude_rad) > kPi / 2) {
    throw InvalidArgumentError(std::string(what) + ".latitude_rad", "in [-pi/2, pi/2]",
                               fmt::format("{}", geodetic.latitude_rad));
  }
}

}  // namespace rtcal::geo::internal
