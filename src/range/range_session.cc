#include "rtcal/range/range_session.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/geo/site_frame.h"

#include "range/evaluation_internal.h"
#include "range/intersect.h"
#include "range/smoother.h"
#include "range/station_model.h"
#include "range/time_checks.h"

namespace rtcal::range {

struct RangeSession::Impl {
  explicit Impl(const geo::Geodetic& origin) : site(origin) {}

  void Add(StationModel model) {
    if (model.id().empty()) throw InvalidArgumentError("station id", "a non-empty id", "\"\"");
    for (const StationModel& s : stations) {
      if (s.id() == model.id()) {
        throw InvalidArgumentError("station id", "an id not yet in the session",
                                   fmt::format("'{}' a second time", model.id()));
      }
    }
    stations.push_back(std::move(model));
  }

  geo::SiteFrame site;
  std::vector<StationModel> stations;
};

RangeSession::RangeSession(const geo::Geodetic& site_origin)
    : impl_(std::make_unique<Impl>(site_origin)) {}
RangeSession::RangeSession(RangeSession&& other) noexcept = default;
RangeSession& RangeSession::operator=(RangeSession&& other) noexcept = default;
RangeSession::~RangeSession() = default;

const geo::Geodetic& RangeSession::site_origin() const noexcept { return impl_->site.origin(); }

Eigen::Vector3d RangeSession::PointInSite(const SurveyedPosition& position) const {
  return PointInSiteOf(position, impl_->site);
}

geo::Geodetic RangeSession::GeodeticFromSite(const Eigen::Vector3d& point_in_site) const {
  return impl_->site.GeodeticFromPointInSite(point_in_site);
}

void RangeSession::AddTheodolite(const TheodoliteStation& station) {
  impl_->Add(StationModel::FromTheodolite(station, impl_->site));
}

void RangeSession::AddCamera(const CameraStation& station) {
  impl_->Add(StationModel::FromCamera(station, impl_->site));
}

orient::ResectionResult RangeSession::AddCameraByResection(
    CameraStation station, const std::vector<orient::ResectionPoint>& control,
    const orient::ResectionOptions& options) {
  orient::ResectionResult resection = orient::Resect(station.camera, control, options);
  station.cam_from_site = resection.cam_from_world;
  station.orientation_covariance = resection.covariance;
  AddCamera(station);
  return resection;
}

std::vector<StationInfo> RangeSession::Stations() const {
  std::vector<StationInfo> out;
  for (const StationModel& s : impl_->stations) {
    out.push_back({s.id(), s.camera(), s.position_in_site(), static_cast<int>(s.times_s().size()),
                   s.times_s().front(), s.times_s().back()});
  }
  return out;
}

Track RangeSession::Triangulate(const TrackOptions& options) const {
  const std::vector<StationModel>& stations = impl_->stations;
  if (stations.empty()) throw GeometryError("the session has no stations to triangulate from");
  std::vector<double> epochs = options.epochs_s;
  if (epochs.empty()) {
    const auto station = std::find_if(stations.begin(), stations.end(), [&](const auto& s) {
      return options.epoch_station.empty() || s.id() == options.epoch_station;
    });
    if (station == stations.end()) {
      throw InvalidArgumentError("epoch_station", "the id of a station of the session",
                                 fmt::format("'{}'", options.epoch_station));
    }
    epochs = station->times_s();
  }
  CheckStrictlyIncreasing(epochs, "track epochs");
  Track track;
  for (std::size_t e = 0; e < epochs.size(); ++e) {
    const double t = epochs[e];
    const double spacing =
        epochs.size() < 2
            ? 1.0
            : (epochs[std::min(e + 1, epochs.size() - 1)] - epochs[e > 0 ? e - 1 : 0]) /
                  (e > 0 && e + 1 < epochs.size() ? 2.0 : 1.0);
    std::vector<Ray> rays;
    for (int k = 0; k < static_cast<int>(stations.size()); ++k) {
      if (std::optional<Ray> ray = stations[k].Observe(k, t, spacing, options)) {
        rays.push_back(*ray);
      }
    }
    if (rays.size() < 2 && options.skip_underdetermined_epochs) {
      track.skipped_epochs_s.push_back(t);
      continue;
    }
    track.points.push_back(IntersectRays(stations, rays, t, options));
  }
  return track;
}

SmoothedTrack RangeSession::Smooth(const Track& track, const SmoothingOptions& options) const {
  return SmoothTrack(track, options);
}

Evaluation RangeSession::Evaluate(const SmoothedTrack& reference, const InstrumentTrack& instrument,
                                  const EvaluationOptions& options) const {
  InstrumentFrame frame;
  if (instrument.measurement == InstrumentMeasurement::kAzimuthElevationRange) {
    frame.position_in_site = PointInSite(instrument.site);
    frame.local_from_site = LocalFromSite(impl_->site, frame.position_in_site);
  }
  frame.site_from_ecef = [this](const Eigen::Vector3d& p) {
    return impl_->site.PointInSiteFromEcef(p);
  };
  return EvaluateInstrument(reference, instrument, frame, options);
}

RelativePrecision TrackRelativePrecision(const Track& track) {
  if (track.points.empty()) throw InvalidArgumentError("track.points", "at least 1 point", "0");
  std::vector<double> n;
  for (const TrackPoint& p : track.points) {
    n.push_back(p.mean_range_m / std::sqrt(p.covariance_m2.trace() / 3.0));
  }
  std::sort(n.begin(), n.end());
  const std::size_t mid = n.size() / 2;
  const double median = n.size() % 2 == 1 ? n[mid] : 0.5 * (n[mid - 1] + n[mid]);
  return {median, n.front(), n.back()};  // median, worst, best
}

namespace {

// The fields a per-epoch and a smoothed track point share.
template <typename From, typename To>
To WithCommonFields(const From& from) {
  To to;
  to.time_s = from.time_s;
  to.position_in_site = from.position_in_site;
  to.covariance_m2 = from.covariance_m2;
  to.systematic_covariance_m2 = from.systematic_covariance_m2;
  to.mean_range_m = from.mean_range_m;
  return to;
}

}  // namespace

Track TrackOfSmoothed(const SmoothedTrack& smoothed) {
  Track track;
  for (const SmoothedPoint& s : smoothed.points) {
    track.points.push_back(WithCommonFields<SmoothedPoint, TrackPoint>(s));
  }
  return track;
}

SmoothedTrack ReferenceOfTrack(const Track& track) {
  SmoothedTrack reference;
  for (const TrackPoint& p : track.points) {
    reference.points.push_back(WithCommonFields<TrackPoint, SmoothedPoint>(p));
  }
  return reference;
}

}  // namespace rtcal::range
