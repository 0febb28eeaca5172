#include "rtcal/geo/site_frame.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/geodetic.h"

namespace rtcal::geo {
namespace {

using ::testing::HasSubstr;

// The round-trip requirement: 1 mm anywhere on and near the Earth.
constexpr double kRoundTripTolerance_m = 1e-3;
// GeographicLib's published values are printed to 0.01 m (CartConvert) or 1e-6 m (GeoConvert -p 6);
// half a unit of the last printed digit.
constexpr double kCentimetrePrintTolerance_m = 0.005;
constexpr double kMicrometrePrintTolerance_m = 0.5e-6;

Geodetic Degrees(double latitude_deg, double longitude_deg, double height_m) {
  return {latitude_deg * kDegree, longitude_deg * kDegree, height_m};
}

// GeographicLib's CartConvert(1) manual, EXAMPLES (geographiclib/geographiclib,
// man/CartConvert.usage; https://geographiclib.sourceforge.io/C++/doc/CartConvert.1.html):
//   echo 33.3 44.4 6000 | CartConvert            => 3816209.60 3737108.55 3485109.57
//   echo 33.3 44.4 6000 | CartConvert -l 33 44 20 => 37288.97 33374.29 5783.64
TEST(Geodetic, AgreesWithCartConvertManualGeocentricExample) {
  const Eigen::Vector3d point_in_ecef = EcefFromGeodetic(Degrees(33.3, 44.4, 6000.0));
  EXPECT_NEAR(point_in_ecef.x(), 3816209.60, kCentimetrePrintTolerance_m);
  EXPECT_NEAR(point_in_ecef.y(), 3737108.55, kCentimetrePrintTolerance_m);
  EXPECT_NEAR(point_in_ecef.z(), 3485109.57, kCentimetrePrintTolerance_m);
}

TEST(SiteFrame, AgreesWithCartConvertManualLocalExample) {
  const SiteFrame site(Degrees(33.0, 44.0, 20.0));
  const Eigen::Vector3d point_in_site = site.PointInSiteFromGeodetic(Degrees(33.3, 44.4, 6000.0));
  EXPECT_NEAR(point_in_site.x(), 37288.97, kCentimetrePrintTolerance_m);
  EXPECT_NEAR(point_in_site.y(), 33374.29, kCentimetrePrintTolerance_m);
  // GeographicLib 2.1.2 (Debian 12) computes 5783.6466 m here, 6.6 mm from the manual's printed
  // 5783.64 — more than the print rounding, so this one coordinate is held to 1 cm only.
  constexpr double kManualUpTolerance_m = 0.01;
  EXPECT_NEAR(point_in_site.z(), 5783.64, kManualUpTolerance_m);
  // The same point reached through ECEF.
  const Eigen::Vector3d via_ecef =
      site.PointInSiteFromEcef(EcefFromGeodetic(Degrees(33.3, 44.4, 6000.0)));
  EXPECT_LT((via_ecef - point_in_site).norm(), 1e-6);
}

// GeographicLib's own ctest GeoConvert8 (geographiclib/geographiclib, tools/CMakeLists.txt):
//   GeoConvert -u -p 6 --input-string "86 0"  must match  "n 2000000\.0* 1555731\.570643".
TEST(Geodetic, AgreesWithGeographicLibUpsTest) {
  const UtmUps grid = UtmUpsFromGeodetic(Degrees(86.0, 0.0, 0.0));
  EXPECT_EQ(grid.zone, 0);
  EXPECT_TRUE(grid.northern_hemisphere);
  EXPECT_NEAR(grid.easting_m, 2000000.0, kMicrometrePrintTolerance_m);
  EXPECT_NEAR(grid.northing_m, 1555731.570643, kMicrometrePrintTolerance_m);
}

TEST(Geodetic, EcefRoundTripWithinOneMillimetre) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> latitude(-90.0, 90.0);
  std::uniform_real_distribution<double> longitude(-180.0, 180.0);
  std::uniform_real_distribution<double> height(-500.0, 20000.0);
  for (int i = 0; i < 200; ++i) {
    const Geodetic point = Degrees(latitude(rng), longitude(rng), height(rng));
    const Eigen::Vector3d point_in_ecef = EcefFromGeodetic(point);
    const Geodetic back = GeodeticFromEcef(point_in_ecef);
    EXPECT_LT((EcefFromGeodetic(back) - point_in_ecef).norm(), kRoundTripTolerance_m);
    EXPECT_NEAR(back.height_m, point.height_m, kRoundTripTolerance_m);
  }
}

TEST(Geodetic, UtmUpsRoundTripWithinOneMillimetre) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> latitude(-89.9, 89.9);
  std::uniform_real_distribution<double> longitude(-180.0, 180.0);
  for (int i = 0; i < 200; ++i) {
    const Geodetic point = Degrees(latitude(rng), longitude(rng), 100.0);
    const UtmUps grid = UtmUpsFromGeodetic(point);
    if (point.latitude_rad > 84.0 * kDegree || point.latitude_rad < -80.0 * kDegree) {
      EXPECT_EQ(grid.zone, 0) << "UPS beyond 84 N / 80 S";
    } else {
      EXPECT_GE(grid.zone, 1);
    }
    const Geodetic back = GeodeticFromUtmUps(grid, point.height_m);
    EXPECT_LT((EcefFromGeodetic(back) - EcefFromGeodetic(point)).norm(), kRoundTripTolerance_m);
  }
}

TEST(SiteFrame, RoundTripsThroughEveryRepresentationWithinOneMillimetre) {
  const SiteFrame site(Degrees(40.0025, -83.0392, 230.0));  // near Columbus, Ohio
  std::mt19937 rng(1959);
  std::uniform_real_distribution<double> offset(-5000.0, 5000.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d point_in_site(offset(rng), offset(rng), 0.1 * offset(rng));
    EXPECT_LT(
        (site.PointInSiteFromGeodetic(site.GeodeticFromPointInSite(point_in_site)) - point_in_site)
            .norm(),
        kRoundTripTolerance_m);
    EXPECT_LT(
        (site.PointInSiteFromEcef(site.EcefFromPointInSite(point_in_site)) - point_in_site).norm(),
        kRoundTripTolerance_m);
    double height_m = 0.0;
    const UtmUps grid = site.UtmUpsFromPointInSite(point_in_site, -1, &height_m);
    EXPECT_EQ(grid.zone, 17);
    EXPECT_LT((site.PointInSiteFromUtmUps(grid, height_m) - point_in_site).norm(),
              kRoundTripTolerance_m);
  }
}

TEST(SiteFrame, AxesAreEastNorthUp) {
  const SiteFrame site(Degrees(0.0, 90.0, 0.0));
  const Eigen::Matrix3d site_from_ecef = site.site_from_ecef_rotation();
  // At 0° N 90° E: east is −x_ecef, north is +z_ecef, up is +y_ecef.
  EXPECT_LT((site_from_ecef.row(0).transpose() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((site_from_ecef.row(1).transpose() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((site_from_ecef.row(2).transpose() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_NEAR((site_from_ecef * site_from_ecef.transpose() - Eigen::Matrix3d::Identity()).norm(),
              0.0, 1e-15);
}

TEST(Geodetic, RejectsBadInputWithReasons) {
  EXPECT_THAT(
      [] {
        EcefFromGeodetic({2.0, 0.0, 0.0});
      },
      ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("latitude_rad")));
  EXPECT_THROW(SiteFrame(Geodetic{0.0, std::nan(""), 0.0}), InvalidArgumentError);
  EXPECT_THROW(UtmUpsFromGeodetic(Degrees(40.0, -83.0, 0.0), 61), InvalidArgumentError);
  // UTM zone 31 cannot reach 83° W.
  EXPECT_THROW(UtmUpsFromGeodetic(Degrees(40.0, -83.0, 0.0), 31), InvalidArgumentError);
  EXPECT_THROW(GeodeticFromUtmUps({17, true, 1e9, 4e6}), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::geo
