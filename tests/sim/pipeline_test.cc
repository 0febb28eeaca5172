// Simulated projects through the lead's pipeline (io::ReadProject → pipeline::RunProject): the
// written project reads back, the network is determined, the adjusted points lie within their
// standard errors of the truth, and the focal length within its standard error of the true
// surface's best fit.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/core/units.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"
#include "rtcal/surface/paraboloid.h"

#include "sim_test_util.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  io::Project project;
  pipeline::ProjectRun run;
  sim::Truth truth;
};

Outcome SimulateAndRun(const fs::path& scenario_file, const std::string& name) {
  const sim::SimulatedProject simulated = sim::SimulateProject(sim::ReadScenario(scenario_file));
  const fs::path directory = fs::temp_directory_path() / ("rtcal_sim_pipeline_" + name);
  fs::remove_all(directory);
  sim::WriteSimulatedProject(simulated, directory);
  io::Project project = io::ReadProject(directory / "project.yaml");
  project.adjustment.num_threads = 1;
  Outcome outcome{project, pipeline::RunProject(project), simulated.truth};
  fs::remove_all(directory);
  return outcome;
}

// Coordinates beyond 3 σ of the truth (held ones skipped), and the RMS 3-D error.
int CountBeyond3Sigma(const Outcome& outcome, double* rms_m) {
  std::map<std::string, Eigen::Vector3d> truth;
  for (const sim::TruePoint& p : outcome.truth.points) truth[p.id] = p.position_m;
  int beyond = 0;
  double sum = 0.0;
  for (const adjust::AdjustedPoint& point : outcome.run.adjustment.points) {
    const Eigen::Vector3d error = point.point_in_world - truth.at(point.id);
    if (std::getenv("RTCAL_SIM_DEBUG")) {
      std::cout << point.id << " adjusted " << point.point_in_world.transpose() << " truth "
                << truth.at(point.id).transpose() << "\n";
    }
    sum += error.squaredNorm();
    const Eigen::Vector3d sigma =
        point.StandardErrors() * std::max(1.0, outcome.run.adjustment.statistics.sigma0);
    for (int axis = 0; axis < 3; ++axis) {
      if (sigma[axis] > 0.0 && std::abs(error[axis]) > 3.0 * sigma[axis]) ++beyond;
    }
  }
  *rms_m = std::sqrt(sum / outcome.run.adjustment.points.size());
  return beyond;
}

TEST(SimulatedPipeline, Ohio40RecoversThePointsAndTheFocalLength) {
  const Outcome outcome =
      SimulateAndRun(fs::path(RTCAL_SOURCE_DIR) / "calib" / "ohio40.yaml", "ohio40");
  const adjust::AdjustmentResult& adjustment = outcome.run.adjustment;
  EXPECT_TRUE(adjustment.solver.converged);
  EXPECT_GT(adjustment.statistics.sigma0, 0.6);
  EXPECT_LT(adjustment.statistics.sigma0, 1.4);
  double rms = 0.0;
  EXPECT_LE(CountBeyond3Sigma(outcome, &rms), 2);
  ASSERT_TRUE(outcome.run.surface.has_value());
  const surface::ParaboloidFit& fit = outcome.run.surface->analysis.best_fit;
  const double f = fit.paraboloid.focal_length_m;
  const double sigma_f = fit.standard_errors[surface::kFocalLength];
  const double true_f = *outcome.truth.best_fit_focal_length_m;
  std::cout << "ohio40 through the pipeline: sigma0 " << adjustment.statistics.sigma0
            << ", rms 3-D point error " << rms * 1e3 << " mm, f " << f / kFoot << " ft ± "
            << sigma_f / kFoot << " ft (truth's best fit " << true_f / kFoot
            << " ft), blunders set aside by the surface fit " << fit.blunders.size() << "\n";
  // The pipeline's surface fit weights the points by their covariances and sets Table IV's
  // largest errors aside as blunders; the truth's fit keeps every target, unweighted. Compare
  // with the fit of the true targets under the same weights, without those same points.
  std::map<std::string, Eigen::Vector3d> truth;
  for (const sim::TruePoint& p : outcome.truth.points) truth[p.id] = p.position_m;
  MeasuredPoints true_surface;
  for (const MeasuredPoint& p : outcome.run.surface->points) {
    if (std::find(fit.blunders.begin(), fit.blunders.end(), p.id) == fit.blunders.end()) {
      true_surface.push_back({p.id, truth.at(p.id), p.covariance_m2});
    }
  }
  // The truth fitted as the project fits (its weights), on the points the fit kept.
  surface::ParaboloidFitOptions options = outcome.project.surface->analysis.best_fit;
  options.snooping_alpha = 0.0;
  const double true_f_same_points =
      surface::FitParaboloid(true_surface, options).paraboloid.focal_length_m;
  std::cout << "  truth's fit without the " << fit.blunders.size()
            << " points the pipeline set aside: " << true_f_same_points / kFoot << " ft\n";
  EXPECT_LT(std::abs(f - true_f_same_points), 3.0 * sigma_f);
}

std::set<std::pair<std::string, std::string>> Removed(const Outcome& outcome) {
  return test::RemovedImagePoints(outcome.run.network, outcome.run.adjustment);
}

TEST(SimulatedPipeline, PlatePairFlagsTheDetectableBlunders) {
  const Outcome outcome = SimulateAndRun(
      fs::path(RTCAL_SOURCE_DIR) / "tests" / "sim" / "data" / "plate_pair.yaml", "plate_pair");
  EXPECT_TRUE(outcome.run.adjustment.solver.converged);
  const auto removed = Removed(outcome);
  ASSERT_FALSE(outcome.truth.blunders.empty());
  std::set<std::string> blundered;
  for (const sim::Blunder& b : outcome.truth.blunders) {
    blundered.insert(b.point_id);
    // Only the y-parallax part is redundant in a stereo pair (see simulate_test.cc).
    if (std::abs(b.offset_m.y()) < 8.0 * 8e-6) continue;
    EXPECT_TRUE(removed.count({b.image_id, b.point_id})) << b.point_id << " in " << b.image_id;
  }
  std::map<std::string, Eigen::Vector3d> truth;
  for (const sim::TruePoint& p : outcome.truth.points) truth[p.id] = p.position_m;
  int beyond = 0;
  for (const adjust::AdjustedPoint& point : outcome.run.adjustment.points) {
    if (blundered.count(point.id)) continue;
    const Eigen::Vector3d error = point.point_in_world - truth.at(point.id);
    for (int axis = 0; axis < 3; ++axis) {
      const double sigma = point.StandardErrors()[axis];
      if (sigma > 0 && std::abs(error[axis]) > 3.0 * sigma) ++beyond;
    }
  }
  EXPECT_LE(beyond, 2);
}

TEST(SimulatedPipeline, ConvergentDigitalNetworkFlagsEveryBlunder) {
  const Outcome outcome = SimulateAndRun(
      fs::path(RTCAL_SOURCE_DIR) / "tests" / "sim" / "data" / "convergent_digital.yaml",
      "convergent_digital");
  EXPECT_TRUE(outcome.run.adjustment.solver.converged);
  double rms = 0.0;
  EXPECT_LE(CountBeyond3Sigma(outcome, &rms), 3);
  const auto removed = Removed(outcome);
  ASSERT_FALSE(outcome.truth.blunders.empty());
  for (const sim::Blunder& b : outcome.truth.blunders) {
    EXPECT_TRUE(removed.count({b.image_id, b.point_id})) << b.point_id << " in " << b.image_id;
  }
}

}  // namespace
}  // namespace rtcal
