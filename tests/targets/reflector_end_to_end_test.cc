// From photographs to a surface report: a tagged paraboloid reflector (the sim module's
// convergent digital scenario, scaled to a 4 m dish) rendered from eight stations, a project
// that lists the photographs and a target definition instead of measurements, RunProject and
// the report; the adjusted points and the surface checked against the simulation's truth.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/units.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/project_report.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"
#include "rtcal/surface/paraboloid.h"
#include "rtcal/targets/tag_renderer.h"

#include "photo_project.h"
#include "sim_test_util.h"
#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

namespace fs = std::filesystem;

constexpr double kTagSize = 0.2;  // m: about 35 px from 8 m

// The sim tests' convergent digital network (rim levelling, centre, azimuth, two foreground
// points with a taped distance between them) scaled to a 4 m dish and the tests' camera.
sim::Scenario ReflectorScenario(const fs::path& camera_file) {
  sim::Scenario s = rtcal::test::ConvergentDigitalScenario();
  s.name = "tagged 4 m reflector";
  s.seed = 7;
  s.reflector.focal_length_m = 1.6;
  s.reflector.diameter_m = 4.0;
  s.reflector.deviations = sim::DeviationKind::kRandom;
  s.reflector.random_rms_m = 1e-3;
  s.targets.grid_spacing_m = 0.5;
  sim::ScenarioCamera& camera = s.cameras.at(0);
  camera.id = "cam";
  camera.calibration_path = camera_file;
  camera.calibration = camera::LoadCameraCalibration(camera_file.string());
  s.stations.camera_id = "cam";
  s.stations.distance_m = 8.0;
  s.noise.image_sigma = 0.03;  // of the sim's own measurements, which the photographs replace
  s.control.foreground = {{"F1", {0.0, -2.4, -0.2}}, {"F2", {2.4, 0.0, -0.2}}};
  return s;
}

struct Outcome {
  sim::Truth truth;
  pipeline::ProjectRun run;
  std::vector<fs::path> report;
};

const Outcome& RunReflector() {
  static const Outcome outcome = [] {
    Outcome out;
    const fs::path dir = fs::temp_directory_path() / "rtcal_targets_reflector";
    fs::remove_all(dir);
    fs::create_directories(dir);
    testing::WriteCameraFile(dir / "camera.yaml", "test camera", testing::TestModel(),
                             testing::TestSensor());
    const sim::SimulatedProject simulated =
        sim::SimulateProject(ReflectorScenario(dir / "camera.yaml"));
    out.truth = simulated.truth;
    sim::WriteSimulatedProject(simulated, dir);

    // One tag per object point, tag id = its index; dish targets tangent to the true surface,
    // foreground targets flat, face up.
    std::vector<SceneTag> scene;
    std::string tags;
    for (std::size_t i = 0; i < out.truth.points.size(); ++i) {
      const sim::TruePoint& p = out.truth.points[i];
      const int id = static_cast<int>(i);
      tags += fmt::format("  - {{id: {}, point: {}}}\n", id, p.id);
      if (p.role == sim::PointRole::kTarget) {
        scene.push_back(TagsOnParaboloid(out.truth.design_focal_length_m, {p.position_m.head<2>()},
                                         {id}, kTagSize, {p.dz_m})[0]);
      } else {
        SceneTag tag;
        tag.id = id;
        tag.size_m = kTagSize;
        tag.centre_in_world = p.position_m;
        tag.axes_in_world << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // z down into the ground
        scene.push_back(tag);
      }
    }
    std::ofstream(dir / "targets.yaml")
        << "rtcal_targets: 1\nname: reflector targets\nfamily: tag36h11\n"
           "tag_size: {value: 200, unit: mm}\nmeasure: centre\nonly_listed: true\ntags:\n"
        << tags;

    TagRenderOptions options;
    options.blur_sigma_px = 0.7;
    options.noise_sigma = 0.01;
    options.illumination_gradient = 0.2;
    options.supersampling = 4;
    const camera::CollinearityModel& model = out.truth.cameras.at(0).model;
    io::Project project = io::ReadProject(dir / "project.yaml");
    for (std::size_t i = 0; i < out.truth.images.size(); ++i) {
      const sim::TrueImage& image = out.truth.images[i];
      options.seed = i + 1;
      const RenderedTags rendered =
          RenderTags(scene, {model, testing::TestSensor(), image.cam_from_world}, options);
      WriteGreyImage(dir / (image.id + ".png"), rendered.image);
      // The photograph replaces the measurements, which go away so that nothing can use them.
      io::ProjectImage& entry = project.images.at(i);
      fs::remove(entry.measurements_path);
      entry.measurements_path.clear();
      entry.points.clear();
      entry.sigma = 0.0;  // each point's own estimate
      entry.image_path = dir / (image.id + ".png");
    }
    // Two photographs that give nothing: a missing file and a picture without tags. The run
    // must leave them out with a warning each and go on.
    WriteGreyImage(dir / "blank.png", GreyImage(320, 240, 0.5f));
    for (const char* name : {"missing", "blank"}) {
      io::ProjectImage extra = project.images.front();
      extra.id = name;
      extra.image_path = dir / (std::string(name) + ".png");
      project.images.push_back(extra);
    }
    project.targets_path = dir / "targets.yaml";
    io::WriteProject(project, dir / "photos.yaml");
    const io::Project photos = io::ReadProject(dir / "photos.yaml");
    out.run = pipeline::RunProject(photos);
    report::ReportOptions report_options;
    report_options.force = true;
    out.report = report::WriteProjectReport(photos, out.run, dir / "results", report_options);
    return out;
  }();
  return outcome;
}

TEST(ReflectorFromPhotographs, PointsSurfaceAndReportMatchTheTruth) {
  const Outcome& o = RunReflector();
  for (const auto& w : o.run.warnings) std::printf("warning: %s\n", w.c_str());
  const adjust::AdjustmentResult& adjustment = o.run.adjustment;
  ASSERT_TRUE(adjustment.solver.converged);
  auto warned = [&o](const std::string& fragment) {
    return std::any_of(o.run.warnings.begin(), o.run.warnings.end(),
                       [&](const std::string& w) { return w.find(fragment) != std::string::npos; });
  };
  EXPECT_TRUE(warned("image missing")) << "missing.png";
  EXPECT_TRUE(warned("cannot open the image: no such file; left out"));
  EXPECT_TRUE(warned("image blank")) << "blank.png";
  EXPECT_TRUE(warned("no tag36h11 tags found"));
  ASSERT_TRUE(o.run.measured_project);  // the photographs' project, measured
  EXPECT_EQ(o.run.measured_project->images.size(), o.truth.images.size());
  std::map<std::string, Eigen::Vector3d> truth;
  for (const sim::TruePoint& p : o.truth.points) truth[p.id] = p.position_m;
  // Every target the simulation saw in two images is found in the photographs.
  EXPECT_EQ(adjustment.points.size(), truth.size());
  double sum = 0;
  int beyond = 0;
  for (const adjust::AdjustedPoint& p : adjustment.points) {
    const Eigen::Vector3d error = p.point_in_world - truth.at(p.id);
    sum += error.squaredNorm();
    const Eigen::Vector3d sigma = p.StandardErrors() * std::max(1.0, adjustment.statistics.sigma0);
    for (int axis = 0; axis < 3; ++axis)
      beyond += sigma[axis] > 0 && std::abs(error[axis]) > 3 * sigma[axis];
  }
  const double rms = std::sqrt(sum / adjustment.points.size());
  std::printf(
      "points %zu, image points %zu, sigma0 %.3f, removed by snooping %zu, rms 3-D error "
      "%.3f mm, coordinates beyond 3 sigma %d\n",
      adjustment.points.size(), o.run.network.image_points.size(), adjustment.statistics.sigma0,
      adjustment.removed.size(), rms * 1e3, beyond);
  EXPECT_LT(rms, 1.5e-3);  // the points' own standard errors are about 0.5 mm
  // 3 of about 150 coordinates: what 3 σ allows with a margin for the detector's systematics.
  EXPECT_LE(beyond, 3);

  // The surface stage and the report (one test: the rendering is the expensive part).
  ASSERT_TRUE(o.run.surface.has_value());
  const surface::ParaboloidFit& fit = o.run.surface->analysis.best_fit;
  const double f = fit.paraboloid.focal_length_m;
  const double sigma_f = fit.standard_errors[surface::kFocalLength];
  const double true_f = *o.truth.best_fit_focal_length_m;
  std::printf("focal length %.5f m ± %.5f (truth's best fit %.5f, design %.3f)\n", f, sigma_f,
              true_f, o.truth.design_focal_length_m);
  EXPECT_LT(std::abs(f - true_f), 3 * sigma_f + 1e-4);
  EXPECT_LT(sigma_f, 2e-3);
  bool report_md = false;
  for (const fs::path& p : o.report) report_md |= p.filename() == "report.md";
  EXPECT_TRUE(report_md);
  std::ifstream md(fs::temp_directory_path() / "rtcal_targets_reflector" / "results" / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("tagged 4 m reflector"), std::string::npos);

  // A cancel during the detection stops before the stages (the same photographs: rendering them
  // again, or in a test process of its own, would double this test's cost).
  Reporter reporter;
  int detected = 0;
  reporter.OnProgress([&](const Progress& p) {
    if (p.stage != "target detection") return ProgressAction::kContinue;
    return ++detected > 2 ? ProgressAction::kCancel : ProgressAction::kContinue;
  });
  const pipeline::ProjectRun cancelled = pipeline::RunProject(
      io::ReadProject(fs::temp_directory_path() / "rtcal_targets_reflector" / "photos.yaml"),
      reporter);
  EXPECT_TRUE(cancelled.cancelled);
  EXPECT_EQ(detected, 3);
  EXPECT_TRUE(cancelled.interior.empty());
  EXPECT_TRUE(cancelled.adjustment.points.empty());
  EXPECT_FALSE(cancelled.surface.has_value());
}

}  // namespace
}  // namespace rtcal::targets
