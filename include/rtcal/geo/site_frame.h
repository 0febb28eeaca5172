#pragma once

/// \file
/// The local site frame: east-north-up Cartesian coordinates (metres, right-handed) tangent to the
/// WGS84 ellipsoid at a chosen site origin. Directions in it as azimuth and elevation:
/// rtcal/core/geometry.h.
///
/// Control given as WGS84 latitude/longitude/height, UTM/UPS or ECEF is converted into the site
/// frame before orientation; results are reported back the same way. The conversion is
/// GeographicLib's LocalCartesian, kept out of this header (pimpl).
///
///     rtcal::geo::SiteFrame site({40.0 * kDegree, -83.0 * kDegree, 250.0});
///     Eigen::Vector3d pin_in_site = site.PointInSiteFromGeodetic(pin_geodetic);
///     Eigen::Vector2d axis = rtcal::AzimuthElevationOf(axis_in_site);  // from north through east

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

}  // namespace rtcal::geo
