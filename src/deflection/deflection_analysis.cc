#include "rtcal/deflection/deflection_analysis.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/statistics.h"
#include "rtcal/pipeline/run_project.h"

#include "deflection/free_network.h"

namespace rtcal::deflection {
namespace {

struct EpochWork {
  const Epoch* epoch = nullptr;
  pipeline::ProjectRun run;
  adjust::AdjustmentOptions adjustment;  // the epoch's, on the analysis' threads
  adjust::Network free;  // image measurements only, start values from the control-datum run
  std::vector<std::string> control_ids;
};

// The epoch's network with the control-datum adjustment's values as start values.
adjust::Network StartFromAdjusted(const pipeline::ProjectRun& run) {
  adjust::Network network = run.network;
  std::map<std::string, Eigen::Vector3d> points;
  for (const adjust::AdjustedPoint& p : run.adjustment.points) points[p.id] = p.point_in_world;
  for (adjust::ObjectPoint& p : network.points) {
    const auto it = points.find(p.id);
    if (it != points.end()) p.point_in_world = it->second;
  }
  for (std::size_t k = 0; k < network.images.size() && k < run.adjustment.images.size(); ++k) {
    network.images[k].cam_from_world = run.adjustment.images[k].cam_from_world;
  }
  return network;
}

// The critical |w| of `run`'s residuals at the family-wise level `alpha` over its observations
// (Šidák), and that level per test.
std::pair<double, double> FamilyWiseCritical(const pipeline::ProjectRun& run, double alpha) {
  const double level = SidakLevel(alpha, std::max(1, run.adjustment.statistics.observations));
  return {NormalCriticalValue(level), level};
}

// The residual of largest |w|; null when there is none.
const adjust::Residual* WorstResidual(const pipeline::ProjectRun& run) {
  const auto& residuals = run.adjustment.residuals;
  const auto worst = std::max_element(residuals.begin(), residuals.end(),
                                      [](const adjust::Residual& a, const adjust::Residual& b) {
                                        return std::abs(a.standardised) < std::abs(b.standardised);
                                      });
  return worst == residuals.end() ? nullptr : &*worst;
}

// Data snooping at the family-wise level `alpha` over the epoch's observations (Šidák), when a
// standardised residual of `run` exceeds it: `run` becomes the snooped adjustment. The w-test's
// usual α0 = 0.001 would take a good observation out of about a third of blunder-free stereo
// pairs of some 340 observations, and its point out of the comparison; the global χ² test alone
// misses a blunder that is mostly x-parallax (a 24 mm one raised σ0 to 1.13 only, |w| 6.6).
void ScreenForBlunders(io::Project& project, double alpha, pipeline::ProjectRun& run) {
  const auto [critical, level] = FamilyWiseCritical(run, alpha);
  const adjust::Residual* worst = WorstResidual(run);
  if (!worst || std::abs(worst->standardised) <= critical) return;
  project.adjustment.data_snooping.enabled = true;
  project.adjustment.data_snooping.alpha = level;
  run = pipeline::RunProject(project);
}

// What a reader of the epoch must not miss: its run's warnings; a σ0 the χ² test rejects or a
// standardised residual beyond the family-wise critical value, with the largest; the points its
// blunders left without a displacement.
void WarnAbout(const EpochSummary& summary, const pipeline::ProjectRun& run, double alpha,
               const adjust::DataSnoopingOptions& snooping, std::vector<std::string>& warnings) {
  for (const std::string& warning : run.warnings) {
    warnings.push_back(fmt::format("epoch {}: {}", summary.id, warning));
  }
  const adjust::Residual* worst = WorstResidual(run);
  const std::string largest =
      worst ? fmt::format("largest |w| {:.1f}: {}", std::abs(worst->standardised),
                          adjust::DescribeResidual(run.network, *worst))
            : "";
  const double critical = FamilyWiseCritical(run, alpha).first;
  if (!summary.chi_square_passed) {
    // The run's own warning names σ0; this one says what it means for the displacements.
    warnings.push_back(fmt::format(
        "epoch {}: its displacements rest on measurements the model does not fit ({}{})",
        summary.id, largest,
        summary.removed.empty() ? "" : fmt::format(", after {} removals", summary.removed.size())));
  } else if (worst && std::abs(worst->standardised) > critical) {
    warnings.push_back(fmt::format(
        "epoch {}: {} beyond the family-wise critical value {:.2f} at α = {}: a blunder left in "
        "the adjustment ({})",
        summary.id, largest, critical, alpha,
        snooping.enabled
            ? fmt::format("the project's own data snooping at α0 = {:g} kept it", snooping.alpha)
            : std::string("data snooping is off")));
  }
  if (!summary.dropped_points.empty()) {
    warnings.push_back(fmt::format("epoch {}: no displacement of {} (blunders removed)", summary.id,
                                   fmt::join(summary.dropped_points, ", ")));
  }
}

EpochSummary Summarise(const Epoch& epoch, const pipeline::ProjectRun& run) {
  EpochSummary summary;
  summary.id = epoch.id;
  summary.load = epoch.load;
  summary.points = static_cast<int>(run.adjustment.points.size());
  summary.images = static_cast<int>(run.adjustment.images.size());
  const adjust::Statistics& statistics = run.adjustment.statistics;
  summary.sigma0 = statistics.sigma0;
  summary.redundancy = statistics.redundancy;
  summary.chi_square_passed = statistics.chi_square_passed;
  summary.rms_point_sigma_m = statistics.rms_point_sigma_m;
  summary.datum = run.adjustment.datum;
  summary.removed = run.adjustment.removed;
  return summary;
}

void CheckPlugs(const Epoch& epoch, const pipeline::ProjectRun& run, double alpha,
                std::vector<PlugCheck>& plugs) {
  const double critical = NormalCriticalValue(alpha);
  for (const adjust::CheckPointResult& check : run.adjustment.check_points) {
    const auto known = std::find_if(
        epoch.project.control.begin(), epoch.project.control.end(),
        [&](const io::ProjectControlPoint& c) { return c.control.point_id == check.point_id; });
    if (known == epoch.project.control.end()) continue;
    PlugCheck plug;
    plug.epoch_id = epoch.id;
    plug.point_id = check.point_id;
    plug.known_height_m = known->control.point_in_world.z();
    plug.difference_m = check.difference_m.z();
    plug.measured_height_m = plug.known_height_m + plug.difference_m;
    plug.sigma_m = check.sigma_m.z();
    if (!(plug.sigma_m > 0.0)) {
      throw GeometryError(fmt::format("epoch {}: plug {} has no predicted height precision",
                                      epoch.id, check.point_id));
    }
    plug.w = plug.difference_m / plug.sigma_m;
    plug.within = std::abs(plug.w) <= critical;
    plugs.push_back(plug);
  }
}

// The exposure records of a dynamic epoch in the order of its project's images.
void TimeEpoch(const Epoch& epoch, const EpochSet& set, EpochSummary& summary) {
  if (!epoch.exposure) return;
  std::vector<double> instants;
  for (const io::ProjectImage& image : epoch.project.images) {
    for (const capture::ExposureRecord& record : set.exposures) {
      if (record.counter == *epoch.exposure && record.image_id == image.id) {
        instants.push_back(1e-9 * static_cast<double>(record.instant.mid_ns));
      }
    }
  }
  if (instants.size() < 2) {
    throw InvalidArgumentError(fmt::format(
        "epoch {}: exposure {} has {} logged image(s) of the project, a stereo pair needs 2",
        epoch.id, *epoch.exposure, instants.size()));
  }
  summary.time_s = 0.5 * (instants.front() + instants.back());
  summary.simultaneity_s = instants.back() - instants.front();
}

PointDisplacement Displace(const adjust::AdjustedPoint& reference,
                           const adjust::AdjustedPoint& epoch, double chi_critical,
                           double normal_critical) {
  PointDisplacement d;
  d.point_id = epoch.id;
  d.reference_m = reference.point_in_world;
  d.epoch_m = epoch.point_in_world;
  d.displacement_m = epoch.point_in_world - reference.point_in_world;
  d.covariance = reference.covariance + epoch.covariance;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(d.covariance);
  if (ldlt.info() != Eigen::Success || !(d.covariance.determinant() > 0.0)) {
    throw GeometryError(
        fmt::format("point {}: its displacement covariance is singular", d.point_id));
  }
  d.test_statistic = d.displacement_m.dot(ldlt.solve(d.displacement_m));
  d.significant = d.test_statistic > chi_critical;
  d.w_vertical = d.displacement_m.z() / std::sqrt(d.covariance(2, 2));
  d.vertical_significant = std::abs(d.w_vertical) > normal_critical;
  return d;
}

EpochComparison Compare(const EpochWork& reference, const EpochWork& epoch,
                        const adjust::AdjustmentOptions& options, double alpha) {
  std::vector<std::string> common;
  for (const std::string& id : reference.control_ids) {
    if (std::count(epoch.control_ids.begin(), epoch.control_ids.end(), id)) common.push_back(id);
  }
  EpochComparison comparison;
  comparison.epoch_id = epoch.epoch->id;
  comparison.congruence = TestCongruence(reference.free, epoch.free, common, options, alpha);
  const std::vector<std::string>& stable = comparison.congruence.stable;
  comparison.datum = fmt::format(
      "free networks of the image measurements, inner constraints over the {} congruent control "
      "points (start values: their known grid coordinates){}",
      stable.size(),
      comparison.congruence.moved.empty()
          ? ""
          : fmt::format("; left out as moved: {}", fmt::join(comparison.congruence.moved, ", ")));
  const adjust::AdjustmentResult ref = AdjustFreeNetwork(reference.free, stable, options, true);
  const adjust::AdjustmentResult now = AdjustFreeNetwork(epoch.free, stable, options, true);
  const std::set<std::string> control(common.begin(), common.end());
  const double chi_critical = ChiSquareQuantile(1.0 - alpha, 3.0);
  const double normal_critical = NormalCriticalValue(alpha);
  for (const adjust::AdjustedPoint& point : now.points) {
    if (control.count(point.id)) continue;
    const adjust::AdjustedPoint* match = FindBy(ref.points, &adjust::AdjustedPoint::id, point.id);
    if (!match || !match->has_covariance || !point.has_covariance) continue;
    comparison.points.push_back(Displace(*match, point, chi_critical, normal_critical));
    if (comparison.points.back().significant) ++comparison.significant;
  }
  return comparison;
}

std::vector<std::string> DefaultSeriesPoints(const EpochWork& reference, const ModelGeometry& model,
                                             const std::set<std::string>& excluded) {
  // The row farthest from the root: within 1 mm of the largest span distance.
  double farthest = 0.0;
  for (const adjust::AdjustedPoint& p : reference.run.adjustment.points) {
    if (excluded.count(p.id)) continue;
    farthest = std::max(farthest, std::abs(p.point_in_world[model.span_axis] - model.root_m));
  }
  std::vector<std::string> ids;
  for (const adjust::AdjustedPoint& p : reference.run.adjustment.points) {
    if (excluded.count(p.id)) continue;
    if (std::abs(p.point_in_world[model.span_axis] - model.root_m) >= farthest - 1e-3) {
      ids.push_back(p.id);
    }
  }
  return ids;
}

void BuildSeries(const EpochSet& set, DeflectionAnalysis& analysis,
                 const std::set<std::string>& excluded, const EpochWork& reference) {
  std::vector<std::size_t> dynamic;
  for (std::size_t k = 0; k < analysis.epochs.size(); ++k) {
    if (analysis.epochs[k].time_s) dynamic.push_back(k);
  }
  if (dynamic.empty()) return;
  analysis.series_points = set.model.series_points.empty()
                               ? DefaultSeriesPoints(reference, set.model, excluded)
                               : set.model.series_points;
  for (std::size_t k : dynamic) {
    const EpochSummary& summary = analysis.epochs[k];
    const EpochComparison* comparison =
        FindBy(analysis.comparisons, &EpochComparison::epoch_id, summary.id);
    if (!comparison) continue;  // the reference itself
    SeriesSample sample;
    sample.epoch_id = summary.id;
    sample.time_s = *summary.time_s;
    sample.simultaneity_s = *summary.simultaneity_s;
    for (const std::string& id : analysis.series_points) {
      const PointDisplacement* point = FindBy(comparison->points, &PointDisplacement::point_id, id);
      if (!point) {
        throw InvalidArgumentError(
            fmt::format("series point '{}' is not a point of epoch {}", id, summary.id));
      }
      sample.dz_m.push_back(point->displacement_m.z());
      sample.sigma_m.push_back(point->StandardErrors().z());
    }
    analysis.series.push_back(sample);
  }
  std::sort(analysis.series.begin(), analysis.series.end(),
            [](const SeriesSample& a, const SeriesSample& b) { return a.time_s < b.time_s; });
  if (analysis.series.size() < 2) return;
  SimultaneityEffect effect;
  std::vector<double> sigmas;
  for (std::size_t k = 0; k < analysis.series.size(); ++k) {
    const SeriesSample& s = analysis.series[k];
    effect.max_offset_s = std::max(effect.max_offset_s, std::abs(s.simultaneity_s));
    sigmas.insert(sigmas.end(), s.sigma_m.begin(), s.sigma_m.end());
    if (k == 0) continue;
    const SeriesSample& previous = analysis.series[k - 1];
    const double dt = s.time_s - previous.time_s;
    if (!(dt > 0.0)) continue;
    for (std::size_t p = 0; p < s.dz_m.size(); ++p) {
      effect.max_speed_m_per_s =
          std::max(effect.max_speed_m_per_s, std::abs(s.dz_m[p] - previous.dz_m[p]) / dt);
    }
  }
  std::sort(sigmas.begin(), sigmas.end());
  effect.median_sigma_m = sigmas.empty() ? 0.0 : sigmas[sigmas.size() / 2];
  effect.error_bound_m = effect.max_speed_m_per_s * effect.max_offset_s;
  analysis.simultaneity = effect;
}

}  // namespace

DeflectionAnalysis AnalyseDeflection(const EpochSet& set, const DeflectionOptions& options,
                                     const Reporter& reporter) {
  DeflectionAnalysis analysis;
  analysis.name = set.name;
  analysis.reference_id = set.reference_id;
  analysis.alpha = set.analysis.alpha;
  analysis.model = set.model;
  const int total = 2 * static_cast<int>(set.epochs.size()) - 1;
  int done = 0;
  auto step = [&](const std::string& message) {
    return reporter.Report({"deflection", ++done, total, message}) == ProgressAction::kContinue;
  };

  set.Find(set.reference_id);  // throws for a reference that is no epoch of the set
  std::vector<EpochWork> work(set.epochs.size());
  std::size_t reference = 0;
  std::set<std::string> excluded;  // control and check points: not series points
  for (std::size_t k = 0; k < set.epochs.size(); ++k) {
    const Epoch& epoch = set.epochs[k];
    if (epoch.id == set.reference_id) reference = k;
    work[k].epoch = &epoch;
    io::Project project = epoch.project;
    project.adjustment.num_threads = options.num_threads;
    work[k].run = pipeline::RunProject(project);
    if (set.analysis.data_snooping && !project.adjustment.data_snooping.enabled) {
      ScreenForBlunders(project, set.analysis.alpha, work[k].run);
    }
    work[k].adjustment = project.adjustment;
    EpochSummary summary = Summarise(epoch, work[k].run);
    work[k].free = FreeNetworkOf(StartFromAdjusted(work[k].run), epoch.project.control,
                                 work[k].run.adjustment.removed, summary.dropped_points);
    for (const io::ProjectControlPoint& c : epoch.project.control) {
      const std::string& id = c.control.point_id;
      excluded.insert(id);
      const bool dropped =
          std::count(summary.dropped_points.begin(), summary.dropped_points.end(), id) > 0;
      if (!c.control.check_only && !dropped) work[k].control_ids.push_back(id);
    }
    TimeEpoch(epoch, set, summary);
    WarnAbout(summary, work[k].run, set.analysis.alpha, work[k].adjustment.data_snooping,
              analysis.warnings);
    analysis.epochs.push_back(std::move(summary));
    CheckPlugs(epoch, work[k].run, set.analysis.alpha, analysis.plugs);
    if (!step("adjusted epoch " + epoch.id)) return analysis;
  }
  // Times from the series' first exposure pair (the log's clock has an arbitrary origin).
  std::optional<double> t0;
  for (const EpochSummary& e : analysis.epochs) {
    if (e.time_s) t0 = t0 ? std::min(*t0, *e.time_s) : *e.time_s;
  }
  for (EpochSummary& e : analysis.epochs) {
    if (e.time_s) *e.time_s -= *t0;
  }
  for (std::size_t k = 0; k < set.epochs.size(); ++k) {
    if (k == reference) continue;
    analysis.comparisons.push_back(
        Compare(work[reference], work[k], work[k].adjustment, set.analysis.alpha));
    if (!step("compared epoch " + set.epochs[k].id)) return analysis;
  }
  BuildSeries(set, analysis, excluded, work[reference]);
  return analysis;
}

}  // namespace rtcal::deflection
