#pragma once

/// \file
/// Geodetic coordinates on the WGS84 ellipsoid and their conversions to Earth-centred Earth-fixed
/// (ECEF) Cartesian coordinates and to UTM/UPS grid coordinates. The conversions are
/// GeographicLib's (Geocentric, UTMUPS), kept out of this header; angles are radians and lengths
/// metres, as everywhere in rtcal (GeographicLib itself works in degrees).
///
///     rtcal::geo::Geodetic site{40.0 * rtcal::kDegree, -83.0 * rtcal::kDegree, 250.0};
///     Eigen::Vector3d point_in_ecef = rtcal::geo::EcefFromGeodetic(site);
///     rtcal::geo::UtmUps grid = rtcal::geo::UtmUpsFromGeodetic(site);   // zone 17, north

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::geo {

/// WGS84 geodetic coordinates.
struct Geodetic {
  double latitude_rad = 0.0;   ///< Geodetic latitude, radians, [−π/2, π/2], north positive.
  double longitude_rad = 0.0;  ///< Longitude, radians, east positive (any value; reduced mod 2π).
  double height_m = 0.0;       ///< Height above the WGS84 ellipsoid (not above the geoid), metres.
};

/// UTM or UPS grid coordinates on WGS84.
struct UtmUps {
  /// UTM zone 1–60, or 0 for UPS (the polar stereographic grids beyond 84° N and 80° S).
  int zone = 0;
  bool northern_hemisphere = true;  ///< Hemisphere (for UPS: the north or south polar grid).
  double easting_m = 0.0;           ///< Easting with the false easting included, metres.
  double northing_m = 0.0;          ///< Northing with the false northing included, metres.
};

/// ECEF coordinates (metres; x towards 0° latitude 0° longitude, z towards the north pole) of a
/// geodetic point. Throws `InvalidArgumentError` when the latitude lies outside [−π/2, π/2] or a
/// value is not finite.
RTCAL_EXPORT Eigen::Vector3d EcefFromGeodetic(const Geodetic& geodetic);

/// The geodetic coordinates of an ECEF point (metres); exact to rounding anywhere, also far from
/// the ellipsoid. Longitude in (−π, π]. Throws `InvalidArgumentError` for non-finite input.
RTCAL_EXPORT Geodetic GeodeticFromEcef(const Eigen::Vector3d& point_in_ecef);

/// UTM/UPS coordinates of a geodetic point (the height is ignored). `zone` < 0 picks the standard
/// zone (UTM between 80° S and 84° N, UPS beyond, with the Norway and Svalbard exceptions);
/// 0 forces UPS, 1–60 force that UTM zone. Throws `InvalidArgumentError` when the point lies
/// outside the range the grid allows (a forced UTM zone more than about 9° away in longitude, UPS
/// for latitudes of the wrong hemisphere) or the zone is > 60.
RTCAL_EXPORT UtmUps UtmUpsFromGeodetic(const Geodetic& geodetic, int zone = -1);

/// The geodetic point of UTM/UPS coordinates, at `height_m` above the ellipsoid. Throws
/// `InvalidArgumentError` for a zone outside 0–60 or an easting/northing outside the grid's range.
RTCAL_EXPORT Geodetic GeodeticFromUtmUps(const UtmUps& grid, double height_m = 0.0);

}  // namespace rtcal::geo
