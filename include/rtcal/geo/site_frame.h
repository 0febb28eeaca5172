#pragma once

/// \file
/// The local site frame: east-north-up Cartesian coordinates (metres, right-handed) tangent to the
/// WGS84 ellipsoid at a chosen site origin, and directions in it as azimuth and elevation.
///
/// Control given as WGS84 latitude/longitude/height, UTM/UPS or ECEF is converted into the site
/// frame before orientation; results are reported back the same way. The conversion is
/// GeographicLib's LocalCartesian, kept out of this header (pimpl).
///
///     rtcal::geo::SiteFrame site({40.0 * kDegree, -83.0 * kDegree, 250.0});
///     Eigen::Vector3d pin_in_site = site.PointInSiteFromGeodetic(pin_geodetic);
///     rtcal::geo::AzimuthElevation axis = rtcal::geo::AzimuthElevationFromDirection(
///         axis_in_site);   // axis.azimuth_rad from north through east, axis.elevation_rad

#include <memory>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/geo/geodetic.h"

namespace rtcal::geo {

/// An east-north-up frame at a site origin: x east, y north, z up along the ellipsoid normal of
/// the origin, origin at the given geodetic point. Coordinates in metres. Copyable and movable;
/// every method is const and thread-safe.
class RTCAL_EXPORT SiteFrame {
 public:
  /// The frame at `origin` (WGS84). Throws `InvalidArgumentError` for a latitude outside
  /// [−π/2, π/2] or non-finite values.
  explicit SiteFrame(const Geodetic& origin);
  SiteFrame(const SiteFrame& other);
  SiteFrame& operator=(const SiteFrame& other);
  SiteFrame(SiteFrame&& other) noexcept;
  SiteFrame& operator=(SiteFrame&& other) noexcept;
  ~SiteFrame();

  /// The origin as given.
  const Geodetic& origin() const noexcept;
  /// The origin in ECEF, metres.
  Eigen::Vector3d origin_in_ecef() const;
  /// The rotation taking ECEF directions into the site frame (rows: east, north, up in ECEF).
  Eigen::Matrix3d site_from_ecef_rotation() const;

  /// Site coordinates of a geodetic point, metres.
  Eigen::Vector3d PointInSiteFromGeodetic(const Geodetic& geodetic) const;
  /// Geodetic coordinates of a point given in the site frame.
  Geodetic GeodeticFromPointInSite(const Eigen::Vector3d& point_in_site) const;
  /// Site coordinates of an ECEF point (both metres).
  Eigen::Vector3d PointInSiteFromEcef(const Eigen::Vector3d& point_in_ecef) const;
  /// ECEF coordinates of a point given in the site frame (both metres).
  Eigen::Vector3d EcefFromPointInSite(const Eigen::Vector3d& point_in_site) const;
  /// Site coordinates of a UTM/UPS point at `height_m` above the ellipsoid.
  Eigen::Vector3d PointInSiteFromUtmUps(const UtmUps& grid, double height_m) const;
  /// UTM/UPS coordinates (standard zone unless `zone` ≥ 0, see `UtmUpsFromGeodetic`) of a site
  /// point; its ellipsoidal height is returned in `height_m` when that is not null.
  UtmUps UtmUpsFromPointInSite(const Eigen::Vector3d& point_in_site, int zone = -1,
                               double* height_m = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A direction as surveyors give it in a site frame.
struct AzimuthElevation {
  /// Azimuth from north, positive towards east (clockwise seen from above), radians in [0, 2π).
  double azimuth_rad = 0.0;
  /// Elevation above the site's horizontal plane, radians in [−π/2, π/2].
  double elevation_rad = 0.0;
};

/// Azimuth and elevation of `direction_in_site` (any length > 0, east-north-up). A vertical
/// direction gets azimuth 0. Throws `InvalidArgumentError` for a zero or non-finite vector.
RTCAL_EXPORT AzimuthElevation
AzimuthElevationFromDirection(const Eigen::Vector3d& direction_in_site);

/// The unit vector (east-north-up) of an azimuth and elevation in radians.
RTCAL_EXPORT Eigen::Vector3d DirectionFromAzimuthElevation(const AzimuthElevation& direction);

}  // namespace rtcal::geo
