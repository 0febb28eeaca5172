// Unit tests of the range session: intersections with answers computed by independent code
// (GeographicLib's frames through rtcal::geo), frames, interpolation, smoothing, evaluation and
// the degenerate cases.

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/units.h"
#include "rtcal/geo/site_frame.h"
#include "rtcal/range/range.h"

namespace rtcal::range {
namespace {

const geo::Geodetic kSite{32.38 * kDegree, -106.48 * kDegree, 1200.0};

struct AzimuthElevation {
  double azimuth_rad;  // as a theodolite's circle reads it, [0, 2π)
  double elevation_rad;
};

// Azimuth and elevation of `target_in_site` from a station at `station_in_site`, in the station's
// own east-north-up frame — through ECEF and a SiteFrame at the station, not the code under test.
AzimuthElevation Reading(const Eigen::Vector3d& station_in_site,
                         const Eigen::Vector3d& target_in_site) {
  const geo::SiteFrame site(kSite);
  const geo::SiteFrame local(site.GeodeticFromPointInSite(station_in_site));
  const Eigen::Vector3d d = local.PointInSiteFromEcef(site.EcefFromPointInSite(target_in_site));
  const Eigen::Vector2d reading = AzimuthElevationOf(d);
  return {reading.x() < 0.0 ? reading.x() + 2.0 * kPi : reading.x(), reading.y()};
}

TheodoliteStation Theodolite(const std::string& id, const Eigen::Vector3d& station_in_site,
                             const std::vector<double>& times,
                             const std::function<Eigen::Vector3d(double)>& target) {
  const geo::SiteFrame site(kSite);
  TheodoliteStation t;
  t.id = id;
  t.position = SurveyedPosition::Geodetic(site.GeodeticFromPointInSite(station_in_site));
  t.sigma_azimuth_rad = 2.0 * kArcSecond;
  t.sigma_elevation_rad = 2.0 * kArcSecond;
  for (const double time : times) {
    const AzimuthElevation r = Reading(station_in_site, target(time));
    t.samples.push_back({time, r.azimuth_rad, r.elevation_rad});
  }
  return t;
}

Eigen::Vector3d Fixed(double) { return {200.0, 3000.0, 500.0}; }

// Tolerances: noise-free readings reproduce the point to rounding of the angle computations
// (~1e-15 rad over km: well under a micrometre); 1e-6 m is loose enough for any platform.
constexpr double kExact_m = 1e-6;

TEST(RangeIntersection, TwoStationsRecoverThePointAndItsCovariance) {
  const Eigen::Vector3d s1(-1000.0, 0.0, 0.0), s2(1000.0, 50.0, 10.0);
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("A", s1, {0.0}, Fixed));
  session.AddTheodolite(Theodolite("B", s2, {0.0}, Fixed));
  const Track track = session.Triangulate();
  ASSERT_EQ(track.points.size(), 1u);
  const TrackPoint& p = track.points.front();
  EXPECT_LT((p.position_in_site - Fixed(0)).norm(), kExact_m);
  EXPECT_EQ(p.stations, 2);
  EXPECT_EQ(p.redundancy, 1);
  EXPECT_NEAR(p.sigma0, 0.0, 1e-6);

  // The covariance (AᵀPA)⁻¹ with A by central differences of the independent reading function.
  Eigen::Matrix<double, 4, 3> a;
  const double h = 0.01;  // m: angles are smooth over cm at km distances
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[axis] = h;
    int row = 0;
    for (const Eigen::Vector3d& s : {s1, s2}) {
      const AzimuthElevation plus = Reading(s, Fixed(0) + step);
      const AzimuthElevation minus = Reading(s, Fixed(0) - step);
      a(row++, axis) = (plus.azimuth_rad - minus.azimuth_rad) / (2 * h);
      a(row++, axis) = (plus.elevation_rad - minus.elevation_rad) / (2 * h);
    }
  }
  const double weight = 1.0 / std::pow(2.0 * kArcSecond, 2);
  const Eigen::Matrix3d expected = (weight * a.transpose() * a).inverse();
  EXPECT_LT((p.covariance_m2 - expected).norm(), 1e-6 * expected.norm());
  EXPECT_NEAR(p.systematic_covariance_m2.norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.mean_range_m, 0.5 * ((Fixed(0) - s1).norm() + (Fixed(0) - s2).norm()), 1e-9);
}

TEST(RangeIntersection, ConstantStationErrorsEnterTheCovarianceAsItsSystematicPart) {
  const Eigen::Vector3d s1(-1000.0, 0.0, 0.0), s2(1000.0, 50.0, 10.0);
  RangeSession plain(kSite), oriented(kSite);
  TheodoliteStation a = Theodolite("A", s1, {0.0}, Fixed);
  TheodoliteStation b = Theodolite("B", s2, {0.0}, Fixed);
  plain.AddTheodolite(a);
  plain.AddTheodolite(b);
  for (TheodoliteStation* t : {&a, &b}) {
    t->azimuth_zero_sigma_rad = 3.0 * kArcSecond;
    t->level_sigma_rad = 2.0 * kArcSecond;
    t->position_sigma_m = 0.01;
  }
  oriented.AddTheodolite(a);
  oriented.AddTheodolite(b);
  const TrackPoint p0 = plain.Triangulate().points.front();
  const TrackPoint p1 = oriented.Triangulate().points.front();
  EXPECT_LT((p1.position_in_site - Fixed(0)).norm(), kExact_m);
  // More uncertainty, and the extra part reported as systematic. The random part (covariance −
  // systematic) is the reading noise propagated through weights that also allow for the station
  // errors: positive definite and, by Gauss–Markov, no smaller than the reading-only covariance,
  // whose weights are optimal for the readings alone.
  EXPECT_GT(p1.covariance_m2.trace(), p0.covariance_m2.trace());
  EXPECT_GT(p1.systematic_covariance_m2.trace(), 0.0);
  const Eigen::Matrix3d random = p1.covariance_m2 - p1.systematic_covariance_m2;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(random).eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(random - p0.covariance_m2)
                .eigenvalues()
                .minCoeff(),
            -1e-9 * p0.covariance_m2.norm());
}

TEST(RangeIntersection, CameraStationRayMeetsTheodoliteRay) {
  const Eigen::Vector3d s1(-1000.0, 0.0, 0.0);
  const Eigen::Vector3d centre(800.0, 400.0, 3.0);
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("T", s1, {0.0, 0.05}, Fixed));
  CameraStation c;
  c.id = "C";
  c.camera = camera::CollinearityModel::Ideal(0.05);
  // Looking north-west and up at the target: camera z towards it, x to the right.
  const Eigen::Vector3d z = (Fixed(0) - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = z.cross(x);
  r.row(2) = z;
  // Turned a little so that the target is off the axis.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).matrix();
  c.cam_from_site = Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(turn * r), centre);
  c.image_sigma_m = 2e-6;
  for (const double t : {0.0, 0.05}) {
    const std::optional<Eigen::Vector2d> xy = c.camera.ImageFromCam(c.cam_from_site * Fixed(t));
    ASSERT_TRUE(xy.has_value());
    c.samples.push_back({t, *xy});
  }
  session.AddCamera(c);
  const Track track = session.Triangulate();
  ASSERT_EQ(track.points.size(), 2u);
  for (const TrackPoint& p : track.points) {
    EXPECT_LT((p.position_in_site - Fixed(0)).norm(), kExact_m);
  }
  EXPECT_EQ(session.Stations()[1].position_in_site, centre);
}

TEST(RangeFrames, SurveyedPositionsAgreeInEverySystem) {
  const geo::SiteFrame site(kSite);
  const Eigen::Vector3d station(2500.0, -300.0, 12.0);
  const geo::Geodetic geodetic = site.GeodeticFromPointInSite(station);
  double height = 0.0;
  const geo::UtmUps grid = site.UtmUpsFromPointInSite(station, -1, &height);
  RangeSession session(kSite);
  // GeographicLib round trips: nanometres over km (its documented accuracy is ~5 nm for UTM).
  constexpr double kRoundTrip_m = 1e-6;
  EXPECT_LT((session.PointInSite(SurveyedPosition::Geodetic(geodetic)) - station).norm(),
            kRoundTrip_m);
  EXPECT_LT((session.PointInSite(SurveyedPosition::UtmUps(grid, height)) - station).norm(),
            kRoundTrip_m);
  EXPECT_LT(
      (session.PointInSite(SurveyedPosition::Ecef(site.EcefFromPointInSite(station))) - station)
          .norm(),
      kRoundTrip_m);
  EXPECT_EQ(grid.zone, 13);
  const geo::Geodetic back = session.GeodeticFromSite(station);
  EXPECT_NEAR(back.latitude_rad, geodetic.latitude_rad, 1e-12);
  EXPECT_NEAR(back.height_m, geodetic.height_m, 1e-6);
}

TEST(RangeFrames, StationsTwentyKilometresApartUseTheirOwnVertical) {
  // 20 km apart the verticals differ by ~11 arc minutes; a session that took the site's vertical
  // for each station's would miss the point by metres.
  const Eigen::Vector3d s1(-10000.0, 0.0, 0.0), s2(10000.0, 2000.0, 0.0);
  const auto target = [](double) { return Eigen::Vector3d(500.0, 15000.0, 3000.0); };
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("A", s1, {0.0}, target));
  session.AddTheodolite(Theodolite("B", s2, {0.0}, target));
  EXPECT_LT((session.Triangulate().points.front().position_in_site - target(0)).norm(), kExact_m);
}

// A target moving on a ballistic path, read by one station at the epochs and one 13 ms later.
Eigen::Vector3d Ballistic(double t) {
  return Eigen::Vector3d(-1500.0, 5000.0, 300.0) + t * Eigen::Vector3d(150.0, 0.0, 160.0) +
         Eigen::Vector3d(0.0, 0.0, -4.903325 * t * t);
}

std::vector<double> Times(double offset, double rate, int count) {
  std::vector<double> t;
  for (int k = 0; k < count; ++k) t.push_back(offset + k / rate);
  return t;
}

TEST(RangeInterpolation, NonSimultaneousReadingsAreInterpolatedToTheEpoch) {
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("A", {-2000.0, 0.0, 5.0}, Times(0.0, 20.0, 40), Ballistic));
  session.AddTheodolite(Theodolite("B", {2500.0, -300.0, 12.0}, Times(0.013, 20.0, 40), Ballistic));
  TrackOptions options;
  options.skip_underdetermined_epochs = true;
  const Track track = session.Triangulate(options);
  // B needs two readings each side: at 0 and 0.05 s it has fewer than two before (its first is at
  // 0.013 s), at 1.95 s fewer than two after (its last is at 1.963 s).
  EXPECT_EQ(track.skipped_epochs_s, (std::vector<double>{0.0, 0.05, 1.95}));
  ASSERT_EQ(track.points.size(), 37u);
  for (const TrackPoint& p : track.points) {
    EXPECT_EQ(p.interpolated, 1);
    // The cubic's truncation error at 20 Hz: ~h⁴·(angular 4th derivative)/24 ≪ 1 mm here.
    EXPECT_LT((p.position_in_site - Ballistic(p.time_s)).norm(), 1e-3);
  }
  options.skip_underdetermined_epochs = false;
  EXPECT_THROW(session.Triangulate(options), GeometryError);
}

TEST(RangeSmoothing, NoiseFreeBallisticTrackIsReproducedWithItsVelocity) {
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("A", {-2000.0, 0.0, 5.0}, Times(0.0, 10.0, 60), Ballistic));
  session.AddTheodolite(Theodolite("B", {2500.0, -300.0, 12.0}, Times(0.0, 10.0, 60), Ballistic));
  const Track track = session.Triangulate();
  for (const MotionModel model :
       {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity}) {
    SmoothingOptions options;
    options.model = model;
    options.process_noise = model == MotionModel::kConstantVelocity ? 100.0 : 1.0;
    const SmoothedTrack smoothed = session.Smooth(track, options);
    ASSERT_EQ(smoothed.points.size(), track.points.size());
    for (const SmoothedPoint& s : smoothed.points) {
      const double t = s.time_s;
      const Eigen::Vector3d velocity(150.0, 0.0, 160.0 - 9.80665 * t);
      // Constant acceleration is the exact model of a drag-free path: the smoother reproduces
      // it. Constant velocity lags the curvature by a little (process noise large).
      const double tolerance = model == MotionModel::kConstantAcceleration ? 1e-4 : 0.05;
      EXPECT_LT((s.position_in_site - Ballistic(t)).norm(), tolerance) << t;
      EXPECT_LT((s.velocity_in_site - velocity).norm(), 20 * tolerance) << t;
      EXPECT_LE(s.covariance_m2.trace(), track.points.front().covariance_m2.trace() * 1.0001);
    }
  }
}

TEST(RangeEvaluation, KnownBiasOfNoiseFreeRadarIsFoundExactly) {
  RangeSession session(kSite);
  session.AddTheodolite(Theodolite("A", {-2000.0, 0.0, 5.0}, Times(0.0, 10.0, 60), Ballistic));
  session.AddTheodolite(Theodolite("B", {2500.0, -300.0, 12.0}, Times(0.0, 10.0, 60), Ballistic));
  const SmoothedTrack reference = session.Smooth(session.Triangulate());
  const geo::SiteFrame site(kSite);
  const Eigen::Vector3d radar_site(300.0, -1200.0, 2.0);
  InstrumentTrack radar;
  radar.id = "radar";
  radar.site = SurveyedPosition::Geodetic(site.GeodeticFromPointInSite(radar_site));
  radar.sigma << 40 * kArcSecond, 40 * kArcSecond, 1.5;
  const Eigen::Vector3d bias(30 * kArcSecond, -20 * kArcSecond, 2.5);
  for (const double t : Times(0.037, 10.0, 60)) {
    const AzimuthElevation r = Reading(radar_site, Ballistic(t));
    const geo::SiteFrame local(site.GeodeticFromPointInSite(radar_site));
    const double range = local.PointInSiteFromEcef(site.EcefFromPointInSite(Ballistic(t))).norm();
    radar.samples.push_back({t, Eigen::Vector3d(r.azimuth_rad, r.elevation_rad, range) + bias});
  }
  const Evaluation e = session.Evaluate(reference, radar);
  EXPECT_EQ(e.outside_reference, 1);  // 5.937 s is past the reference's last epoch, 5.9 s
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(e.components[axis].bias, bias[axis], 1e-3 * std::abs(bias[axis]));
    EXPECT_TRUE(e.components[axis].significant);
  }
  EXPECT_EQ(e.components[2].name, "range");
}

TEST(RangeDegenerate, OneStationParallelRaysAndUnsortedTimesAreErrors) {
  RangeSession one(kSite);
  one.AddTheodolite(Theodolite("A", {-1000.0, 0.0, 0.0}, {0.0}, Fixed));
  EXPECT_THROW(one.Triangulate(), GeometryError);

  // Two stations 10 m apart on the line of sight of a target 10 km away: rays 0.06° apart.
  const auto far = [](double) { return Eigen::Vector3d(0.0, 10000.0, 100.0); };
  RangeSession parallel(kSite);
  parallel.AddTheodolite(Theodolite("A", {0.0, 0.0, 0.0}, {0.0}, far));
  parallel.AddTheodolite(Theodolite("B", {10.0, 0.0, 0.0}, {0.0}, far));
  try {
    parallel.Triangulate();
    ADD_FAILURE() << "near-parallel rays were intersected";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("near-parallel"), std::string::npos) << e.what();
  }

  RangeSession unsorted(kSite);
  TheodoliteStation t = Theodolite("A", {-1000.0, 0.0, 0.0}, {0.0, 0.1, 0.2}, Fixed);
  std::swap(t.samples[1], t.samples[2]);
  EXPECT_THROW(unsorted.AddTheodolite(t), InvalidArgumentError);

  RangeSession two(kSite);
  two.AddTheodolite(Theodolite("A", {-1000.0, 0.0, 0.0}, {0.0, 0.1}, Fixed));
  two.AddTheodolite(Theodolite("B", {1000.0, 0.0, 0.0}, {0.0, 0.1}, Fixed));
  TrackOptions options;
  options.epochs_s = {0.1, 0.0};
  EXPECT_THROW(two.Triangulate(options), InvalidArgumentError);
  Track track = two.Triangulate();
  std::swap(track.points[0], track.points[1]);
  EXPECT_THROW(two.Smooth(track), InvalidArgumentError);
  EXPECT_THROW(two.AddTheodolite(Theodolite("A", {0.0, 0.0, 0.0}, {0.0}, Fixed)),
               InvalidArgumentError);
  options.epochs_s.clear();
  options.epoch_station = "nobody";
  EXPECT_THROW(two.Triangulate(options), InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::range
