#pragma once

// What the range file and the range scenario file read alike: the version key, the stated units
// (fixed: metres, degrees, seconds) and the WGS84 site.

#include "rtcal/core/units.h"
#include "rtcal/geo/geodetic.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::range {

// Checks `version_key: 1` and `units: {length: m, angle: deg, time: s}`.
inline void CheckVersionAndUnits(const io::Field& root, const char* version_key) {
  root.RequireSchemaVersion(version_key, 1);
  const io::Field units = root["units"];
  units.OnlyKeys({"length", "angle", "time"});
  units["length"].Choice({"m"});
  units["angle"].Choice({"deg"});
  units["time"].Choice({"s"});
}

// {latitude_deg, longitude_deg, height_m} (WGS84, ellipsoidal height).
inline geo::Geodetic ReadSite(const io::Field& site) {
  site.OnlyKeys({"latitude_deg", "longitude_deg", "height_m"});
  return {site["latitude_deg"].Number() * kDegree, site["longitude_deg"].Number() * kDegree,
          site["height_m"].Number()};
}

}  // namespace rtcal::range
