#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/range/range_file.h"

#include "range/time_checks.h"

namespace rtcal::range {
namespace {

// The truth at `time_s` by the cubic through its four nearest samples; empty outside them.
std::optional<Eigen::Vector3d> TruthAt(const std::vector<TruthSample>& truth, double time_s) {
  const auto after = std::lower_bound(truth.begin(), truth.end(), time_s,
                                      [](const TruthSample& s, double t) { return s.time_s < t; });
  if (after == truth.end() || (after == truth.begin() && after->time_s != time_s)) {
    return std::nullopt;
  }
  return CubicPositionAt(truth, std::max<std::ptrdiff_t>(after - truth.begin(), 1), time_s);
}

}  // namespace

RangeSession MakeSession(const RangeJob& job, std::vector<orient::ResectionResult>* resections) {
  RangeSession session(job.site_origin);
  for (const TheodoliteStation& t : job.theodolites) session.AddTheodolite(t);
  for (const CameraStationInput& c : job.cameras) {
    orient::ResectionResult r = session.AddCameraByResection(c.station, c.control);
    if (resections) resections->push_back(std::move(r));
  }
  return session;
}

TruthComparison CompareWithTruth(const Track& track, const std::vector<TruthSample>& truth) {
  if (truth.size() < 4) {
    throw InvalidArgumentError("truth", "at least 4 samples", fmt::format("{}", truth.size()));
  }
  TruthComparison c;
  double error_square = 0.0, predicted_square = 0.0, normalised = 0.0;
  for (const TrackPoint& p : track.points) {
    const std::optional<Eigen::Vector3d> t = TruthAt(truth, p.time_s);
    if (!t) continue;
    const Eigen::Vector3d e = p.position_in_site - *t;
    error_square += e.squaredNorm();
    predicted_square += p.covariance_m2.trace();
    normalised += e.dot(p.covariance_m2.ldlt().solve(e)) / 3.0;
    ++c.epochs;
  }
  if (c.epochs == 0) {
    throw InvalidArgumentError("track", "epochs inside the truth's time span", "none");
  }
  c.rms_error_m = std::sqrt(error_square / (3.0 * c.epochs));
  c.rms_predicted_m = std::sqrt(predicted_square / (3.0 * c.epochs));
  c.ratio = c.rms_error_m / c.rms_predicted_m;
  c.mean_normalised_square = normalised / c.epochs;
  return c;
}

RangeRun RunRangeJob(const RangeJob& job, const Reporter& reporter) {
  RangeRun run;
  const int phases = 3;
  auto step = [&](int done, std::string_view message) {
    reporter.Report({"range", done, phases, message});
  };
  const RangeSession session = MakeSession(job, &run.resections);
  run.stations = session.Stations();
  step(1, "stations oriented");
  run.track = session.Triangulate(job.track);
  run.precision = TrackRelativePrecision(run.track);
  if (!job.truth.empty()) run.truth = CompareWithTruth(run.track, job.truth);
  step(2, "triangulated");
  if (job.smooth) {
    run.smoothed = session.Smooth(run.track, job.smoothing);
    const Track smoothed = TrackOfSmoothed(*run.smoothed);
    run.smoothed_precision = TrackRelativePrecision(smoothed);
    if (!job.truth.empty()) run.smoothed_truth = CompareWithTruth(smoothed, job.truth);
  }
  // Without smoothing the evaluation's reference is the per-epoch track itself.
  const SmoothedTrack reference = run.smoothed ? *run.smoothed : ReferenceOfTrack(run.track);
  for (const InstrumentTrack& instrument : job.instruments) {
    run.evaluations.push_back(session.Evaluate(reference, instrument, job.evaluation));
  }
  step(3, "evaluated");
  return run;
}

}  // namespace rtcal::range
