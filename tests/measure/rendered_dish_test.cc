// The whole job on rendered photographs of a 12 m reflector, as `rtcal_ba PROJECT` runs it:
// the 48 images of the dot detector's dish survey (tests/targets/dish_survey.h: about 2,000
// retro-reflective dots, 40 coded targets, four feed legs, flash fall-off, blur, noise, clutter)
// written as PNG files beside a project file and a target definition with coded targets, dots
// and a scale bar; io::ReadProject, pipeline::RunProject (detection, automatic measurement,
// bundle adjustment with data snooping) and the project report. Checked against the renderer's
// truth (the figures):
//   - the measurement finds ≥ 99 % of the dots that three or more images see wholly;
//   - no correspondence that survives data snooping is wrong;
//   - the measured centres (eccentricity corrected) are within 0.03 px RMS of the images of the
//     dots' centres;
//   - the adjusted shape — the dots after a best-fit similarity onto the truth — is within 1.1 ×
//     the RMS of the same network adjusted from the exact images of the centres with noise of
//     the measured size.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/project_report.h"
#include "rtcal/targets/grey_image.h"

#include "dish_survey.h"

namespace rtcal::pipeline {
namespace {

namespace fs = std::filesystem;
namespace dish = targets::testing;

// Tags with known centres (weighted control) and the conditions of the photographs.
constexpr int kKnownTagStep = 5;  // every fifth tag: 8 of the 40
constexpr double kNoise = 0.005;  // of full scale: 0.5 %, 8 bits, blur 0.7 px
constexpr int kClutter = 40;      // glints, streaks and blobs per image

struct Job {
  dish::DishSurvey survey;
  std::vector<dish::DishImage> views;  // truth only (the pictures are in the files)
  fs::path dir;
  io::Project project;
  ProjectRun run;
};

std::string TargetDefinition(const dish::DishSurvey& survey) {
  std::string tags;
  for (std::size_t t = 0; t < survey.tags.size(); t += kKnownTagStep) {
    const Eigen::Vector3d c = 1e3 * survey.tags[t].centre_in_world;
    tags += fmt::format("  - {{id: {}, centre: [{:.6f}, {:.6f}, {:.6f}]}}\n", survey.tags[t].id,
                        c.x(), c.y(), c.z());
  }
  const double bar_mm =
      1e3 * (survey.tags[1].centre_in_world - survey.tags[22].centre_in_world).norm();
  return fmt::format(
      "rtcal_targets: 1\nname: 12 m reflector\ntag_size: {{value: {:.3f}, unit: mm}}\n"
      "coordinates: {{unit: mm, handedness: right, sigma: {{value: 0.5, unit: mm}}}}\n"
      "tags:\n{}"
      "dots: {{diameter: {{value: {:.4f}, unit: mm}}, centre: grey-centroid}}\n"
      "scale_bars:\n  - {{from: T1, to: T22, length: {{value: {:.4f}, unit: mm}}, "
      "sigma: {{value: 0.05, unit: mm}}}}\n",
      1e3 * survey.tags[0].size_m, tags, 1e3 * survey.dots[0].diameter_m, bar_mm);
}

const Job& Measured() {
  static const Job job = [] {
    Job j;
    j.survey = dish::MakeDishSurvey();
    j.dir = fs::temp_directory_path() / fmt::format("rtcal-rendered-dish-{}", ::getpid());
    fs::remove_all(j.dir);
    fs::create_directories(j.dir);
    dish::DishImageOptions conditions;
    conditions.noise_sigma = kNoise;
    conditions.clutter_count = kClutter;
    std::string images;
    for (std::size_t k = 0; k < j.survey.cam_from_world.size(); ++k) {
      dish::DishImage view = dish::RenderDishImage(j.survey, static_cast<int>(k), conditions);
      targets::WriteGreyImage(j.dir / fmt::format("view{:02d}.png", k), view.image);
      view.image = targets::GreyImage();
      j.views.push_back(std::move(view));
      images += fmt::format("  - {{id: V{0:02d}, camera: cam, image: view{0:02d}.png}}\n", k);
    }
    const auto& p = j.survey.model.parameters();
    using Model = camera::CollinearityModel;
    std::ofstream(j.dir / "camera.yaml") << fmt::format(
        "format: rtcal-camera\nversion: 1\nname: survey\nkind: digital\n"
        "units: {{length: mm, pixel_pitch: um}}\nimage_frame: x-right-y-down\n"
        "interior: {{status: calibrated, c: {:.17g}, x0: {:.17g}, y0: {:.17g}}}\n"
        "distortion: {{status: calibrated, k1: {:.17g}, k2: 0, k3: 0, p1: 0, p2: 0, b1: 0, "
        "b2: 0}}\n"
        "sensor: {{width_px: {}, height_px: {}, pixel_pitch: {{x: {:.17g}, y: {:.17g}}}}}\n",
        p[Model::kC] * 1e3, p[Model::kX0] * 1e3, p[Model::kY0] * 1e3, p[Model::kK1] * 1e-6,
        j.survey.sensor.width_px(), j.survey.sensor.height_px(), j.survey.sensor.pitch_x_m() * 1e6,
        j.survey.sensor.pitch_y_m() * 1e6);
    std::ofstream(j.dir / "targets.yaml") << TargetDefinition(j.survey);
    std::ofstream(j.dir / "project.yaml")
        << "rtcal_project: 1\nname: rendered dish survey\n"
           "cameras:\n  - {id: cam, calibration: camera.yaml}\n"
           "targets: targets.yaml\nimages:\n"
        << images
        << "adjustment:\n  datum: control\n"
           "  data_snooping: {alpha: 0.05, level: family, max_per_round: 20}\n";
    j.project = io::ReadProject(j.dir / "project.yaml");
    j.run = RunProject(j.project);
    return j;
  }();
  return job;
}

// The survey dot an observation is the image of: the one whose true image centre is nearest
// (dots image 20 px apart or more), or −1 beyond 2 px.
int TruthOf(const dish::DishImage& view, const Eigen::Vector2d& pixel) {
  int nearest = -1;
  double best = 2.0;
  for (std::size_t d = 0; d < view.dots.size(); ++d) {
    const double distance = (view.dots[d].centre_px - pixel).norm();
    if (distance < best) best = distance, nearest = static_cast<int>(d);
  }
  return nearest;
}

// RMS distance of `points` from `truth` after the best similarity (Eigen::umeyama): the shape.
double ShapeRms(const std::vector<Eigen::Vector3d>& points,
                const std::vector<Eigen::Vector3d>& truth) {
  Eigen::Matrix3Xd a(3, points.size()), b(3, truth.size());
  for (std::size_t i = 0; i < points.size(); ++i) a.col(i) = points[i], b.col(i) = truth[i];
  const Eigen::Matrix4d t = Eigen::umeyama(a, b, true);
  const Eigen::Matrix3Xd moved = (t.topLeftCorner<3, 3>() * a).colwise() + t.topRightCorner<3, 1>();
  return std::sqrt((moved - b).colwise().squaredNorm().mean());
}

TEST(RenderedDish, TheWholeJobFindsMatchesMeasuresAndReportsTheDots) {
  const Job& j = Measured();
  ASSERT_FALSE(j.run.cancelled);
  ASSERT_TRUE(j.run.measured_project);
  ASSERT_TRUE(j.run.dot_measurement);
  const io::Project& measured = *j.run.measured_project;
  ASSERT_EQ(measured.images.size(), j.views.size());  // every photograph measured
  ASSERT_EQ(measured.distances.size(), 1u);           // the scale bar

  // Which observations the adjustment kept: data snooping removes image points by index into
  // the network's image points.
  std::set<int> removed;
  for (const auto& r : j.run.adjustment.removed)
    if (r.kind == adjust::ObservationKind::kImagePoint) removed.insert(r.index);
  std::map<std::string, std::size_t> image_index;
  for (std::size_t k = 0; k < measured.images.size(); ++k) image_index[measured.images[k].id] = k;

  // Every kept dot observation against the truth.
  std::map<std::string, std::map<int, int>> votes;  // point → truth dot → observations
  struct Kept {
    std::string point;
    std::size_t image;
    int truth;
    Eigen::Vector2d pixel;
    double sigma_px;
  };
  std::vector<Kept> kept;
  const camera::DigitalSensor& sensor = j.survey.sensor;
  const auto& observations = j.run.network.image_points;
  for (std::size_t o = 0; o < observations.size(); ++o) {
    const auto& obs = observations[o];
    if (obs.point_id[0] != 'D' || removed.count(static_cast<int>(o))) continue;
    const std::size_t k = image_index.at(obs.image_id);
    const Eigen::Vector2d pixel = sensor.PixelFromImage(obs.point_in_image_m);
    const int truth = TruthOf(j.views[k], pixel);
    kept.push_back({obs.point_id, k, truth, pixel, obs.sigma_m / sensor.pitch_x_m()});
    ++votes[obs.point_id][truth];
  }
  // The truth dot of each point is the one most of its observations see.
  std::map<std::string, int> truth_of;
  for (const auto& [point, count] : votes) {
    truth_of[point] =
        std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        })->first;
  }
  int wrong = 0;
  double sum2 = 0.0, sum2_standardised = 0.0;
  int measured_visible = 0;
  for (const Kept& o : kept) {
    if (o.truth < 0 || o.truth != truth_of.at(o.point)) {
      ++wrong;
      ADD_FAILURE() << o.point << " in " << measured.images[o.image].id << " at "
                    << o.pixel.transpose() << " is not the image of its dot";
      continue;
    }
    const targets::DotTruth& t = j.views[o.image].dots[o.truth];
    if (!t.visible) continue;  // partly hidden: measured off centre, snooping's business
    sum2 += (o.pixel - t.centre_px).squaredNorm();
    sum2_standardised += (o.pixel - t.centre_px).squaredNorm() / (o.sigma_px * o.sigma_px);
    ++measured_visible;
  }
  std::set<int> distinct;
  for (const auto& [point, truth] : truth_of) distinct.insert(truth);
  EXPECT_EQ(distinct.size(), truth_of.size()) << "a dot measured under two names";

  // Found: the dots wholly visible in three or more images, and their observations.
  int findable = 0, found = 0, visible_observations = 0;
  for (std::size_t d = 0; d < j.survey.dots.size(); ++d) {
    int seen = 0;
    for (const auto& view : j.views) seen += view.dots[d].visible;
    visible_observations += seen;
    if (seen < 3) continue;
    ++findable;
    found += distinct.count(static_cast<int>(d)) > 0;
  }
  // The distance's RMS (both coordinates together), and the per-coordinate figure the noise of
  // the comparison network takes.
  const double centre_rms = std::sqrt(sum2 / measured_visible);
  const double per_coordinate_rms = centre_rms / std::sqrt(2.0);
  // The errors in units of each observation's own sigma (the detector's estimate), per
  // coordinate: how much larger or smaller the errors are than the sigmas say.
  const double error_to_sigma = std::sqrt(sum2_standardised / (2 * measured_visible));
  std::printf(
      "dots findable %d, found %d (%.2f %%); visible observations %d, kept %d (%.2f %%), wrong "
      "%d; removed by snooping %zu; centre RMS %.4f px (%.4f px per coordinate, %.3f of their "
      "sigmas); eccentricity correction RMS %.4f px, largest %.4f px; sigma0 %.3f\n",
      findable, found, 100.0 * found / findable, visible_observations, measured_visible,
      100.0 * measured_visible / visible_observations, wrong, j.run.adjustment.removed.size(),
      centre_rms, per_coordinate_rms, error_to_sigma, j.run.dot_measurement->eccentricity_rms_px,
      j.run.dot_measurement->eccentricity_largest_px, j.run.adjustment.statistics.sigma0);
  RecordProperty("found_percent", fmt::format("{:.2f}", 100.0 * found / findable));
  RecordProperty("centre_rms_px", fmt::format("{:.4f}", centre_rms));
  EXPECT_GE(found, 0.99 * findable);
  EXPECT_EQ(wrong, 0);
  EXPECT_LE(centre_rms, 0.03);

  // The same network from the exact images of the centres with noise of the measured size,
  // spread over the observations as their sigmas are (each its sigma × the errors' measured ratio
  // to the sigmas; the coded points as measured), adjusted alike: the shape the measurement would
  // give if its only error were that noise.
  adjust::Network exact = j.run.network;
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, error_to_sigma);
  std::vector<adjust::ImagePointObservation> exact_points;
  for (std::size_t o = 0; o < exact.image_points.size(); ++o) {
    adjust::ImagePointObservation obs = exact.image_points[o];
    if (removed.count(static_cast<int>(o))) continue;
    if (obs.point_id[0] == 'D') {
      const std::size_t k = image_index.at(obs.image_id);
      const auto truth = truth_of.find(obs.point_id);
      const targets::DotTruth& t = j.views[k].dots[truth->second];
      const double sigma_px = obs.sigma_m / sensor.pitch_x_m();
      const double du = sigma_px * noise(random);
      const double dv = sigma_px * noise(random);
      obs.point_in_image_m = sensor.ImageFromPixel(t.centre_px + Eigen::Vector2d(du, dv));
    }
    exact_points.push_back(obs);
  }
  exact.image_points = std::move(exact_points);
  adjust::AdjustmentOptions options = measured.adjustment;
  options.data_snooping.enabled = false;
  options.compute_covariance = false;
  const adjust::AdjustmentResult from_exact = adjust::AdjustBundle(exact, options);

  const auto shape = [&](const adjust::AdjustmentResult& result) {
    std::vector<Eigen::Vector3d> points, truth;
    for (const auto& p : result.points) {
      const auto t = truth_of.find(p.id);
      if (t == truth_of.end()) continue;
      points.push_back(p.point_in_world);
      truth.push_back(j.survey.dots[t->second].centre_in_world);
    }
    return ShapeRms(points, truth);
  };
  const double measured_shape = shape(j.run.adjustment);
  const double exact_shape = shape(from_exact);
  std::printf("shape RMS: measured %.3f mm, exact with the same noise %.3f mm (ratio %.3f)\n",
              1e3 * measured_shape, 1e3 * exact_shape, measured_shape / exact_shape);
  RecordProperty("shape_ratio", fmt::format("{:.3f}", measured_shape / exact_shape));
  EXPECT_LE(measured_shape, 1.1 * exact_shape);

  // The report says how the measurement went, and its size does not grow with the image points
  // (about 80,000 here). In this test, not one of its own: ctest runs each test in a process of
  // its own, which would render and measure the survey again.
  const fs::path out = j.dir / "out";
  report::WriteProjectReport(j.project, j.run, out);
  std::ifstream in(out / "report.md");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Automatic measurement"), std::string::npos);
  EXPECT_LT(fs::file_size(out / "report.html"), 4u << 20);
  fs::remove_all(j.dir);
}

}  // namespace
}  // namespace rtcal::pipeline
