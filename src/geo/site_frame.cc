#include "rtcal/geo/site_frame.h"

#include <vector>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

#include "geo/geo_checks.h"

namespace rtcal::geo {

struct SiteFrame::Impl {
  Geodetic origin;
  GeographicLib::LocalCartesian local;
  Eigen::Vector3d origin_in_ecef;
  Eigen::Matrix3d site_from_ecef;
};

SiteFrame::SiteFrame(const Geodetic& origin) {
  internal::CheckGeodetic(origin, "origin");
  const double latitude_deg = origin.latitude_rad / kDegree;
  const double longitude_deg = origin.longitude_rad / kDegree;
  // Geocentric::Forward returns, with the origin's ECEF position, the matrix M (row-major) that
  // takes east-north-up components into ECEF ones: v_ecef = M · v_enu.
  std::vector<double> ecef_from_enu(9);
  Eigen::Vector3d origin_in_ecef;
  GeographicLib::Geocentric::WGS84().Forward(latitude_deg, longitude_deg, origin.height_m,
                                             origin_in_ecef.x(), origin_in_ecef.y(),
                                             origin_in_ecef.z(), ecef_from_enu);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> m(ecef_from_enu.data());
  impl_ = std::make_unique<Impl>(
      Impl{origin, GeographicLib::LocalCartesian(latitude_deg, longitude_deg, origin.height_m),
           origin_in_ecef, m.transpose()});
}

SiteFrame::SiteFrame(const SiteFrame& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
SiteFrame& SiteFrame::operator=(const SiteFrame& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
SiteFrame::SiteFrame(SiteFrame&& other) noexcept = default;
SiteFrame& SiteFrame::operator=(SiteFrame&& other) noexcept = default;
SiteFrame::~SiteFrame() = default;

const Geodetic& SiteFrame::origin() const noexcept { return impl_->origin; }
Eigen::Vector3d SiteFrame::origin_in_ecef() const { return impl_->origin_in_ecef; }
Eigen::Matrix3d SiteFrame::site_from_ecef_rotation() const { return impl_->site_from_ecef; }

Eigen::Vector3d SiteFrame::PointInSiteFromGeodetic(const Geodetic& geodetic) const {
  internal::CheckGeodetic(geodetic, "geodetic");
  Eigen::Vector3d point_in_site;
  impl_->local.Forward(geodetic.latitude_rad / kDegree, geodetic.longitude_rad / kDegree,
                       geodetic.height_m, point_in_site.x(), point_in_site.y(), point_in_site.z());
  return point_in_site;
}

Geodetic SiteFrame::GeodeticFromPointInSite(const Eigen::Vector3d& point_in_site) const {
  internal::CheckFinite(point_in_site, "point_in_site");
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  Geodetic geodetic;
  impl_->local.Reverse(point_in_site.x(), point_in_site.y(), point_in_site.z(), latitude_deg,
                       longitude_deg, geodetic.height_m);
  geodetic.latitude_rad = latitude_deg * kDegree;
  geodetic.longitude_rad = longitude_deg * kDegree;
  return geodetic;
}

// LocalCartesian offers no ECEF entry point; the rigid motion below is exactly what it applies
// internally (rotation of the offset from the origin), so no accuracy is lost.
Eigen::Vector3d SiteFrame::PointInSiteFromEcef(const Eigen::Vector3d& point_in_ecef) const {
  return impl_->site_from_ecef * (point_in_ecef - impl_->origin_in_ecef);
}

Eigen::Vector3d SiteFrame::EcefFromPointInSite(const Eigen::Vector3d& point_in_site) const {
  return impl_->origin_in_ecef + impl_->site_from_ecef.transpose() * point_in_site;
}

Eigen::Vector3d SiteFrame::PointInSiteFromUtmUps(const UtmUps& grid, double height_m) const {
  return PointInSiteFromGeodetic(GeodeticFromUtmUps(grid, height_m));
}

UtmUps SiteFrame::UtmUpsFromPointInSite(const Eigen::Vector3d& point_in_site, int zone,
                                        double* height_m) const {
  const Geodetic geodetic = GeodeticFromPointInSite(point_in_site);
  if (height_m != nullptr) *height_m = geodetic.height_m;
  return UtmUpsFromGeodetic(geodetic, zone);
}

}  // namespace rtcal::geo
