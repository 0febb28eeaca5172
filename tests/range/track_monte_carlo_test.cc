// Monte Carlo consistency of the range module on the bundled simulated range: seeded trials of
// the whole chain (simulation → resection of the cameras → per-epoch intersection → smoothing →
// radar evaluation), the scatter of the results against the covariances the chain predicted.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/statistics.h"
#include "rtcal/range/range_simulation.h"

namespace rtcal::range {
namespace {

constexpr int kTrials = 200;
// Each check's two-sided level. Eight checks: the suite's false-alarm rate stays below 1 %.
constexpr double kAlpha = 1e-3;

// The χ² acceptance interval of a mean of `dof` unit-variance squares.
struct Interval {
  double low, high;
};
Interval MeanSquareInterval(double dof) {
  return {ChiSquareQuantile(kAlpha / 2, dof) / dof, ChiSquareQuantile(1 - kAlpha / 2, dof) / dof};
}

RangeScenario TestScenario() {
  RangeScenario scenario = ReadRangeScenario(RTCAL_SOURCE_DIR "/calib/range.yaml");
  // A third of the bundled flight keeps the suite fast; the geometry is the same.
  scenario.duration_s = 10.0;
  return scenario;
}

struct Accumulated {
  // Σ over trials of eᵀC⁻¹e at the checked epochs (per-epoch and smoothed), and its count.
  std::vector<double> raw, smoothed;
  double radar_z2[3] = {0, 0, 0};
  double raw_error2 = 0, raw_predicted2 = 0, smoothed_error2 = 0, smoothed_predicted2 = 0;
  int trials = 0;
};

double NormalisedSquare(const Eigen::Vector3d& e, const Eigen::Matrix3d& c) {
  return e.dot(c.ldlt().solve(e));
}

const Accumulated& Trials() {
  static const Accumulated result = [] {
    const RangeScenario scenario = TestScenario();
    const std::vector<double> checked = {1.0, 5.0, 9.0};  // s: early, middle, late epochs
    Accumulated a;
    a.raw.assign(checked.size(), 0.0);
    a.smoothed.assign(checked.size(), 0.0);
    for (int trial = 0; trial < kTrials; ++trial) {
      const SimulatedRange sim = SimulateRange(scenario, 1000 + trial);
      const RangeSession session = MakeSession(sim.job);
      const Track track = session.Triangulate(sim.job.track);
      const SmoothedTrack smoothed = session.Smooth(track, sim.job.smoothing);
      for (std::size_t k = 0; k < track.points.size(); ++k) {
        const TrackPoint& p = track.points[k];
        const SmoothedPoint& s = smoothed.points[k];
        const Eigen::Vector3d truth = TruePosition(scenario, p.time_s);
        const Eigen::Vector3d e = p.position_in_site - truth;
        const Eigen::Vector3d es = s.position_in_site - truth;
        a.raw_error2 += e.squaredNorm();
        a.raw_predicted2 += p.covariance_m2.trace();
        a.smoothed_error2 += es.squaredNorm();
        a.smoothed_predicted2 += s.covariance_m2.trace();
        for (std::size_t c = 0; c < checked.size(); ++c) {
          if (std::abs(p.time_s - checked[c]) < 1e-6) {
            a.raw[c] += NormalisedSquare(e, p.covariance_m2);
            a.smoothed[c] += NormalisedSquare(es, s.covariance_m2);
          }
        }
      }
      const Evaluation radar = session.Evaluate(smoothed, sim.job.instruments.front());
      for (int axis = 0; axis < 3; ++axis) {
        const ComponentBias& b = radar.components[axis];
        const double z = (b.bias - scenario.instrument->bias[axis]) / b.standard_error;
        a.radar_z2[axis] += z * z;
      }
      ++a.trials;
    }
    return a;
  }();
  return result;
}

TEST(TrackMonteCarlo, ScatterMatchesPredictedCovarianceAndRadarBiasItsStandardError) {
  const Accumulated& a = Trials();
  const Interval interval = MeanSquareInterval(3.0 * a.trials);
  for (std::size_t c = 0; c < a.raw.size(); ++c) {
    const double per_epoch = a.raw[c] / (3.0 * a.trials);
    const double smoothed = a.smoothed[c] / (3.0 * a.trials);
    EXPECT_GT(per_epoch, interval.low) << "checked epoch " << c;
    EXPECT_LT(per_epoch, interval.high) << "checked epoch " << c;
    EXPECT_GT(smoothed, interval.low) << "checked epoch " << c;
    EXPECT_LT(smoothed, interval.high) << "checked epoch " << c;
  }
  const double ratio = std::sqrt(a.raw_error2 / a.raw_predicted2);
  const double smoothed_ratio = std::sqrt(a.smoothed_error2 / a.smoothed_predicted2);
  RecordProperty("per_epoch_rms_ratio", std::to_string(ratio));
  RecordProperty("smoothed_rms_ratio", std::to_string(smoothed_ratio));
  std::printf("Monte Carlo (%d trials): empirical/predicted RMS per epoch %.3f, smoothed %.3f\n",
              a.trials, ratio, smoothed_ratio);
  for (std::size_t c = 0; c < a.raw.size(); ++c) {
    std::printf(
        "  checked epoch %zu: mean e'C^-1e/3 per epoch %.3f, smoothed %.3f "
        "(interval %.3f-%.3f)\n",
        c, a.raw[c] / (3.0 * a.trials), a.smoothed[c] / (3.0 * a.trials), interval.low,
        interval.high);
  }

  // The radar's bias against the known one, over the same trials (one run of the chain serves
  // both checks: the suite's time is the trials').
  const Interval bias_interval = MeanSquareInterval(a.trials);
  for (int axis = 0; axis < 3; ++axis) {
    const double mean_z2 = a.radar_z2[axis] / a.trials;
    std::printf(
        "  radar component %d: mean ((bias - true) / standard error)^2 = %.3f "
        "(interval %.3f-%.3f)\n",
        axis, mean_z2, bias_interval.low, bias_interval.high);
    EXPECT_GT(mean_z2, bias_interval.low) << axis;
    EXPECT_LT(mean_z2, bias_interval.high) << axis;
  }
}

}  // namespace
}  // namespace rtcal::range
