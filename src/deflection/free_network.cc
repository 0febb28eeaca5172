#include "deflection/free_network.h"

#include <map>

namespace rtcal::deflection {

adjust::Network FreeNetworkOf(const adjust::Network& network,
                              const std::vector<io::ProjectControlPoint>& control) {
  adjust::Network free = network;
  free.control.clear();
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
