#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/statistics.h"

#include "range/evaluation_internal.h"
#include "range/time_checks.h"

namespace rtcal::range {
namespace {

struct ReferenceAt {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d systematic = Eigen::Matrix3d::Zero();
};

// The reference at `time_s` (inside its span): the cubic through the four nearest epochs (fewer
// near a short track), covariances linear between the bracketing two.
ReferenceAt Interpolate(const std::vector<SmoothedPoint>& points, double time_s) {
  const auto after =
      std::lower_bound(points.begin(), points.end(), time_s,
                       [](const SmoothedPoint& p, double t) { return p.time_s < t; });
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(points.size());
  const std::ptrdiff_t next = std::clamp<std::ptrdiff_t>(after - points.begin(), 1, count - 1);
  const SmoothedPoint& a = points[next - 1];
  const SmoothedPoint& b = points[next];
  const double u = std::clamp((time_s - a.time_s) / (b.time_s - a.time_s), 0.0, 1.0);
  return {CubicPositionAt(points, next, time_s), (1.0 - u) * a.covariance_m2 + u * b.covariance_m2,
          (1.0 - u) * a.systematic_covariance_m2 + u * b.systematic_covariance_m2};
}

const char* const kPositionNames[3] = {"east", "north", "up"};
const char* const kPolarNames[3] = {"azimuth", "elevation", "range"};

}  // namespace

Evaluation EvaluateInstrument(const SmoothedTrack& reference, const InstrumentTrack& instrument,
                              const InstrumentFrame& frame, const EvaluationOptions& options) {
  if (reference.points.size() < 2) {
    throw InvalidArgumentError("reference.points", "at least 2 epochs",
                               fmt::format("{}", reference.points.size()));
  }
  if (!(instrument.sigma.array() > 0.0).all() || !instrument.sigma.allFinite()) {
    throw InvalidArgumentError(
        fmt::format("instrument '{}' sigma", instrument.id), "three values > 0",
        fmt::format("{} {} {}", instrument.sigma.x(), instrument.sigma.y(), instrument.sigma.z()));
  }
  if (!(options.significance_level > 0.0 && options.significance_level < 1.0)) {
    throw InvalidArgumentError("significance_level", "in (0, 1)",
                               fmt::format("{}", options.significance_level));
  }
  std::vector<double> times;
  for (const InstrumentSample& s : instrument.samples) times.push_back(s.time_s);
  CheckStrictlyIncreasing(times, fmt::format("instrument '{}' sample times", instrument.id));

  const bool polar = instrument.measurement == InstrumentMeasurement::kAzimuthElevationRange;
  Evaluation result;
  result.instrument_id = instrument.id;
  result.measurement = instrument.measurement;
  const double t_first = reference.points.front().time_s;
  const double t_last = reference.points.back().time_s;
  std::vector<Eigen::Vector3d> systematic_variances;
  for (const InstrumentSample& sample : instrument.samples) {
    const double t = sample.time_s + options.time_offset_s;
    if (t < t_first || t > t_last) {
      ++result.outside_reference;
      continue;
    }
    const ReferenceAt ref = Interpolate(reference.points, t);
    Eigen::Vector3d value = sample.value;
    Eigen::Vector3d computed = ref.position;
    Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
    if (polar) {
      const Eigen::Vector3d d = frame.local_from_site * (ref.position - frame.position_in_site);
      // Straight above or below the site the azimuth, and its Jacobian, are undetermined.
      if (!(d.head<2>().norm() > 1e-9 * d.norm())) {
        throw GeometryError(fmt::format(
            "instrument '{}': the reference at t = {} s is straight above or below its site, "
            "where azimuth is undetermined",
            instrument.id, t));
      }
      computed << AzimuthElevationOf(d), d.norm();
      jacobian.topRows<2>() = AzimuthElevationJacobian(d) * frame.local_from_site;
      jacobian.row(2) = d.transpose() / d.norm() * frame.local_from_site;
    } else if (instrument.measurement == InstrumentMeasurement::kPositionInEcef) {
      value = frame.site_from_ecef(sample.value);
    }
    EvaluationEpoch epoch;
    epoch.time_s = t;
    epoch.reference = computed;
    epoch.error = value - computed;
    if (polar) epoch.error.x() = WrappedAngle(epoch.error.x());
    const Eigen::Matrix3d ref_cov = jacobian * ref.covariance * jacobian.transpose();
    epoch.sigma = (instrument.sigma.array().square() + ref_cov.diagonal().array()).sqrt();
    systematic_variances.push_back((jacobian * ref.systematic * jacobian.transpose()).diagonal());
    result.epochs.push_back(epoch);
  }
  const int n = static_cast<int>(result.epochs.size());
  if (n < 3) {
    throw InvalidArgumentError(
        fmt::format("instrument '{}' samples inside the reference's span {:.3f} … {:.3f} s",
                    instrument.id, t_first, t_last),
        "at least 3", fmt::format("{}", n));
  }
  result.critical_value = NormalCriticalValue(options.significance_level);
  for (int axis = 0; axis < 3; ++axis) {
    ComponentBias& c = result.components[axis];
    c.name = polar ? kPolarNames[axis] : kPositionNames[axis];
    c.unit = polar && axis < 2 ? "rad" : "m";
    double sum = 0.0, sum_square = 0.0, sigma_square = 0.0, systematic = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = result.epochs[k].error[axis];
      sum += e;
      sum_square += e * e;
      sigma_square += result.epochs[k].sigma[axis] * result.epochs[k].sigma[axis];
      systematic += systematic_variances[k][axis];
    }
    c.bias = sum / n;
    c.rms = std::sqrt(sum_square / n);
    double spread = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = result.epochs[k].error[axis] - c.bias;
      spread += e * e;
    }
    c.scatter = std::sqrt(spread / (n - 1));
    c.standard_error = std::sqrt(c.scatter * c.scatter / n + systematic / n);
    c.t = c.bias / c.standard_error;
    c.significant = std::abs(c.t) > result.critical_value;
    c.noise_ratio = c.scatter / std::sqrt(sigma_square / n);
  }
  return result;
}

}  // namespace rtcal::range
