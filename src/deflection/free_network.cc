#include "deflection/free_network.h"

#include <algorithm>
#include <map>
#include <set>

namespace rtcal::deflection {

namespace {

// The elements of `items` whose index is not in `removed`.
template <typename T>
std::vector<T> Kept(const std::vector<T>& items, const std::set<int>& removed) {
  std::vector<T> kept;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!removed.count(static_cast<int>(k))) kept.push_back(items[k]);
  }
  return kept;
}

}  // namespace

adjust::Network FreeNetworkOf(const adjust::Network& network,
                              const std::vector<io::ProjectControlPoint>& control,
                              const std::vector<adjust::RemovedObservation>& removed,
                              std::vector<std::string>& dropped_points) {
  std::map<adjust::ObservationKind, std::set<int>> removed_indices;
  for (const adjust::RemovedObservation& r : removed) removed_indices[r.kind].insert(r.index);
  adjust::Network free = network;
  free.control.clear();
  free.image_points =
      Kept(network.image_points, removed_indices[adjust::ObservationKind::kImagePoint]);
  free.distances = Kept(network.distances, removed_indices[adjust::ObservationKind::kDistance]);
  // A sighting holds a direction and a zenith angle: it goes whole when either was removed.
  std::set<int> sightings = removed_indices[adjust::ObservationKind::kDirection];
  sightings.insert(removed_indices[adjust::ObservationKind::kZenithAngle].begin(),
                   removed_indices[adjust::ObservationKind::kZenithAngle].end());
  free.theodolite = Kept(network.theodolite, sightings);
  // Without control a point is fixed by intersection only: at least two rays, each an image
  // point or a theodolite's sighting.
  std::map<std::string, int> rays;
  for (const adjust::ImagePointObservation& o : free.image_points) ++rays[o.point_id];
  for (const adjust::TheodoliteObservation& o : free.theodolite) ++rays[o.target_id];
  std::set<std::string> dropped;
  for (const adjust::ObjectPoint& point : free.points) {
    if (rays[point.id] < 2) dropped.insert(point.id);
  }
  if (!dropped.empty()) {
    auto unseen = [&](const std::string& id) { return dropped.count(id) > 0; };
    free.points.erase(std::remove_if(free.points.begin(), free.points.end(),
                                     [&](const adjust::ObjectPoint& p) { return unseen(p.id); }),
                      free.points.end());
    free.image_points.erase(
        std::remove_if(free.image_points.begin(), free.image_points.end(),
                       [&](const adjust::ImagePointObservation& o) { return unseen(o.point_id); }),
        free.image_points.end());
    free.distances.erase(std::remove_if(free.distances.begin(), free.distances.end(),
                                        [&](const adjust::DistanceObservation& d) {
                                          return unseen(d.point_a) || unseen(d.point_b);
                                        }),
                         free.distances.end());
    dropped_points.insert(dropped_points.end(), dropped.begin(), dropped.end());
  }
  std::map<std::string, Eigen::Vector3d> known;
  for (const io::ProjectControlPoint& c : control) {
    if (!c.control.check_only) known[c.control.point_id] = c.control.point_in_world;
  }
  for (adjust::ObjectPoint& point : free.points) {
    const auto it = known.find(point.id);
    if (it != known.end()) point.point_in_world = it->second;
  }
  return free;
}

adjust::AdjustmentResult AdjustFreeNetwork(const adjust::Network& network,
                                           const std::vector<std::string>& datum_points,
                                           const adjust::AdjustmentOptions& options,
                                           bool covariance) {
  adjust::AdjustmentOptions free = options;
  free.datum = {};
  free.datum.kind = adjust::DatumKind::kInnerConstraints;
  free.datum.inner_constraint_points = datum_points;
  free.data_snooping.enabled = false;
  free.estimate_variance_components = false;
  free.robust_loss = adjust::RobustLoss::kNone;
  free.compute_covariance = covariance;
  return adjust::AdjustBundle(network, free);
}

}  // namespace rtcal::deflection
