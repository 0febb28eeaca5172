// The congruence test of the control between two epochs by joint adjustment
// (deflection_analysis.h): Ω_joint − Ω_ref − Ω_k equals the quadratic form of the control's
// differences with the pseudo-inverse of their cofactor matrix, so the cross-covariances between
// points, which the bundle adjustment does not return, are never needed.

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/deflection/deflection_analysis.h"

#include "deflection/free_network.h"

namespace rtcal::deflection {
namespace {

// Appends every element of `from` to `to` after `rename` has changed its ids.
template <typename T, typename Rename>
void AppendRenamed(const std::vector<T>& from, std::vector<T>& to, const Rename& rename) {
  for (T item : from) {
    rename(item);
    to.push_back(std::move(item));
  }
}

// Prefixes every id of `network` with `prefix` except the points in `shared`, and appends it to
// `joint` (the shared points once).
void AppendPrefixed(const adjust::Network& network, const std::string& prefix,
                    const std::set<std::string>& shared, adjust::Network& joint) {
  auto point = [&](std::string& id) {
    if (!shared.count(id)) id = prefix + id;
  };
  auto own = [&](std::string& id) { id = prefix + id; };
  AppendRenamed(network.cameras, joint.cameras, [&](adjust::Camera& c) { own(c.id); });
  AppendRenamed(network.images, joint.images, [&](adjust::Image& i) {
    own(i.id);
    own(i.camera_id);
  });
  for (const adjust::ObjectPoint& p : network.points) {
    const bool seen = std::any_of(joint.points.begin(), joint.points.end(),
                                  [&](const adjust::ObjectPoint& q) { return q.id == p.id; });
    if (shared.count(p.id) && seen) continue;
    joint.points.push_back(p);
    point(joint.points.back().id);
  }
  AppendRenamed(network.image_points, joint.image_points, [&](adjust::ImagePointObservation& o) {
    own(o.image_id);
    point(o.point_id);
  });
  AppendRenamed(network.control, joint.control,
                [&](adjust::ControlPoint& c) { point(c.point_id); });
  AppendRenamed(network.distances, joint.distances, [&](adjust::DistanceObservation& d) {
    point(d.point_a);
    point(d.point_b);
  });
  AppendRenamed(network.stations, joint.stations, [&](adjust::TheodoliteStation& t) {
    own(t.id);
    point(t.point_id);
  });
  AppendRenamed(network.theodolite, joint.theodolite, [&](adjust::TheodoliteObservation& t) {
    own(t.station_id);
    point(t.target_id);
  });
}

// vᵀPv: twice the solver's final cost (no robust loss in a free network of free_network.h); the
// statistics' χ² is only filled in with the covariance, which the congruence test does not need.
double Omega(const adjust::AdjustmentResult& result) { return 2.0 * result.solver.final_cost; }

// vᵀPv of the two epochs adjusted together with `shared` control points common to both.
double JointOmega(const adjust::Network& reference, const adjust::Network& epoch,
                  const std::vector<std::string>& shared,
                  const adjust::AdjustmentOptions& options) {
  const std::set<std::string> shared_set(shared.begin(), shared.end());
  adjust::Network joint;
  AppendPrefixed(reference, "reference/", shared_set, joint);
  AppendPrefixed(epoch, "epoch/", shared_set, joint);
  return Omega(AdjustFreeNetwork(joint, shared, options, false));
}

// A free network's datum defect: 7, or 6 when distances give the scale.
int DatumDefect(const adjust::Network& reference, const adjust::Network& epoch) {
  return reference.distances.empty() && epoch.distances.empty() ? 7 : 6;
}

}  // namespace

CongruenceTest TestCongruence(const adjust::Network& reference, const adjust::Network& epoch,
                              const std::vector<std::string>& control_ids,
                              const adjust::AdjustmentOptions& options, double alpha) {
  const int defect = DatumDefect(reference, epoch);
  auto dof = [&](std::size_t n) { return 3 * static_cast<int>(n) - defect; };
  if (dof(control_ids.size()) < 1) {
    throw InvalidArgumentError(
        "control points common to both epochs",
        fmt::format("enough for a congruence test (> {} coordinates)", defect),
        fmt::format("{}", control_ids.size()));
  }
  // The separate adjustments with their statistics: Ω, and the redundancy f of the F test.
  const adjust::AdjustmentResult alone_reference =
      AdjustFreeNetwork(reference, control_ids, options, true);
  const adjust::AdjustmentResult alone_epoch = AdjustFreeNetwork(epoch, control_ids, options, true);
  const double separate = Omega(alone_reference) + Omega(alone_epoch);
  CongruenceTest test;
  test.control_points = static_cast<int>(control_ids.size());
  test.degrees_of_freedom = dof(control_ids.size());
  test.redundancy = alone_reference.statistics.redundancy + alone_epoch.statistics.redundancy;
  if (test.redundancy < 1) {
    throw GeometryError(
        "the congruence test needs redundant epochs: their free networks have no "
        "redundancy to estimate the variance factor from");
  }
  test.variance_factor = separate / test.redundancy;
  if (!(test.variance_factor > 0.0)) {
    throw GeometryError("the congruence test's variance factor is zero: the epochs fit exactly");
  }
  auto f_statistic = [&](double joint_omega, std::size_t n) {
    return std::max(0.0, joint_omega - separate) / dof(n) / test.variance_factor;
  };
  auto critical = [&](std::size_t n) {
    return FisherQuantile(1.0 - alpha, dof(n), test.redundancy);
  };
  double joint = JointOmega(reference, epoch, control_ids, options);
  test.statistic = std::max(0.0, joint - separate);
  test.f_statistic = f_statistic(joint, control_ids.size());
  test.critical = critical(control_ids.size());
  test.congruent = test.f_statistic <= test.critical;

  // Localisation: release the point whose own coordinates per epoch lower Ω_joint most, until
  // the rest passes (or too few remain to test).
  std::vector<std::string> stable = control_ids;
  while (f_statistic(joint, stable.size()) > critical(stable.size()) &&
         dof(stable.size() - 1) >= 1) {
    double best_joint = joint;
    std::size_t best = stable.size();
    for (std::size_t j = 0; j < stable.size(); ++j) {
      std::vector<std::string> rest = stable;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(j));
      const double candidate = JointOmega(reference, epoch, rest, options);
      if (best == stable.size() || candidate < best_joint) {
        best_joint = candidate;
        best = j;
      }
    }
    test.moved.push_back(stable[best]);
    test.moved_reduction.push_back(joint - best_joint);
    stable.erase(stable.begin() + static_cast<std::ptrdiff_t>(best));
    joint = best_joint;
  }
  test.remaining_f_statistic = f_statistic(joint, stable.size());
  test.remaining_critical = critical(stable.size());
  test.stable = stable;
  test.remaining_degrees_of_freedom = dof(stable.size());
  return test;
}

}  // namespace rtcal::deflection
