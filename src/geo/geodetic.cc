#include "rtcal/geo/geodetic.h"

#include <cmath>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "geo/geo_checks.h"

namespace rtcal::geo {

Eigen::Vector3d EcefFromGeodetic(const Geodetic& geodetic) {
  internal::CheckGeodetic(geodetic, "geodetic");
  Eigen::Vector3d point_in_ecef;
  GeographicLib::Geocentric::WGS84().Forward(
      geodetic.latitude_rad / kDegree, geodetic.longitude_rad / kDegree, geodetic.height_m,
      point_in_ecef.x(), point_in_ecef.y(), point_in_ecef.z());
  return point_in_ecef;
}

Geodetic GeodeticFromEcef(const Eigen::Vector3d& point_in_ecef) {
  internal::CheckFinite(point_in_ecef, "point_in_ecef");
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  Geodetic geodetic;
  GeographicLib::Geocentric::WGS84().Reverse(point_in_ecef.x(), point_in_ecef.y(),
                                             point_in_ecef.z(), latitude_deg, longitude_deg,
                                             geodetic.height_m);
  geodetic.latitude_rad = latitude_deg * kDegree;
  geodetic.longitude_rad = longitude_deg * kDegree;
  return geodetic;
}

UtmUps UtmUpsFromGeodetic(const Geodetic& geodetic, int zone) {
  internal::CheckGeodetic(geodetic, "geodetic");
  if (zone > GeographicLib::UTMUPS::MAXZONE) {
    throw InvalidArgumentError("zone", "< 0 (standard), 0 (UPS) or 1-60 (UTM)",
                               fmt::format("{}", zone));
  }
  UtmUps grid;
  const int setzone = zone < 0 ? static_cast<int>(GeographicLib::UTMUPS::STANDARD) : zone;
  try {
    GeographicLib::UTMUPS::Forward(
        geodetic.latitude_rad / kDegree, geodetic.longitude_rad / kDegree, grid.zone,
        grid.northern_hemisphere, grid.easting_m, grid.northing_m, setzone);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InvalidArgumentError(
        fmt::format("geodetic point outside the UTM/UPS range of zone {}: {}", zone, e.what()));
  }
  return grid;
}

Geodetic GeodeticFromUtmUps(const UtmUps& grid, double height_m) {
  if (grid.zone < GeographicLib::UTMUPS::MINZONE || grid.zone > GeographicLib::UTMUPS::MAXZONE) {
    throw InvalidArgumentError("grid.zone", "0 (UPS) or 1-60 (UTM)", fmt::format("{}", grid.zone));
  }
  if (!std::isfinite(grid.easting_m) || !std::isfinite(grid.northing_m) ||
      !std::isfinite(height_m)) {
    throw InvalidArgumentError(
        "grid", "finite easting, northing and height",
        fmt::format("({}, {}, {})", grid.easting_m, grid.northing_m, height_m));
  }
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  try {
    GeographicLib::UTMUPS::Reverse(grid.zone, grid.northern_hemisphere, grid.easting_m,
                                   grid.northing_m, latitude_deg, longitude_deg);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InvalidArgumentError(
        fmt::format("UTM/UPS point (zone {}, {} m E, {} m N) outside the grid's range: {}",
                    grid.zone, grid.easting_m, grid.northing_m, e.what()));
  }
  return {latitude_deg * kDegree, longitude_deg * kDegree, height_m};
}

}  // namespace rtcal::geo
