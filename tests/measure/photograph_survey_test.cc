// The automatic measurement from photographs: the dot detector's rendered 12 m dish survey
// (tests/targets/dish_survey.h: coded tags, dots, struts) photographed from a ring of stations,
// pipeline::MeasurePhotographs with a target definition that has dots and a scale bar, every
// matched dot compared with the truth; an unreadable file, a blank image and a noise image are
// left out with warnings and the run goes on to the bundle adjustment.

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/pipeline/run_project.h"
#include "rtcal/targets/grey_image.h"
#include "rtcal/targets/target_field.h"

#include "adjust_measured.h"
#include "dish_survey.h"

namespace rtcal::pipeline {
namespace {

namespace fs = std::filesystem;
namespace dish = targets::testing;

constexpr int kImages = 10;  // of the survey's 48 poses, spread round it

struct Rendered {
  dish::DishSurvey survey;
  std::vector<int> poses;
  std::vector<dish::DishImage> views;
};

const Rendered& Survey() {
  static const Rendered rendered = [] {
    Rendered r;
    r.survey = dish::MakeDishSurvey();
    const int count = static_cast<int>(r.survey.cam_from_world.size());
    for (int k = 0; k < kImages; ++k) r.poses.push_back(k * count / kImages);
    for (const int pose : r.poses) r.views.push_back(dish::RenderDishImage(r.survey, pose));
    return r;
  }();
  return rendered;
}

targets::TargetField Field(const dish::DishSurvey& survey) {
  std::string tags;
  for (int t = 0; t < 40; t += 5) {  // eight tags with known centres
    const Eigen::Vector3d& c = survey.tags[t].centre_in_world;
    tags += fmt::format("  - {{id: {}, centre: [{:.17g}, {:.17g}, {:.17g}]}}\n", survey.tags[t].id,
                        c.x(), c.y(), c.z());
  }
  const double bar_m = (survey.tags[1].centre_in_world - survey.tags[22].centre_in_world).norm();
  return targets::ParseTargetField(
      fmt::format("rtcal_targets: 1\nname: dish\ntag_size: {{value: {}, unit: m}}\n"
                  "only_listed: false\ncoordinates: {{unit: m}}\ntags:\n{}"
                  "dots: {{diameter: {{value: {:.17g}, unit: m}}, centre: ellipse-fit}}\n"
                  "scale_bars:\n  - {{from: T1, to: T22, length: {{value: {:.17g}, unit: m}}, "
                  "sigma: {{value: 0.1, unit: mm}}}}\n",
                  survey.tags[0].size_m, tags, survey.dots[0].diameter_m, bar_m),
      "dish.yaml");
}

TEST(MeasurePhotographs, RenderedDishSurveyMatchedWithoutAWrongCorrespondence) {
  const Rendered& r = Survey();
  const fs::path dir = fs::temp_directory_path() / fmt::format("rtcal-photo-survey-{}", ::getpid());
  fs::create_directories(dir);

  io::Project project;
  project.name = "rendered dish survey";
  io::ProjectCamera camera;
  camera.id = "cam";
  camera.calibration.kind = camera::CameraKind::kDigital;
  camera.calibration.model = r.survey.model;
  camera.calibration.sensor = r.survey.sensor;
  project.cameras.push_back(camera);
  project.targets = Field(r.survey);
  auto add_image = [&](const std::string& id, const fs::path& path) {
    io::ProjectImage image;
    image.id = id;
    image.camera_id = "cam";
    image.frame = io::MeasurementFrame::kPixels;
    image.image_path = path;
    project.images.push_back(image);
  };
  for (std::size_t k = 0; k < r.views.size(); ++k) {
    const fs::path path = dir / fmt::format("view{:02d}.png", k);
    targets::WriteGreyImage(path, r.views[k].image);
    add_image(fmt::format("V{:02d}", k), path);
  }
  // Bad input: a missing file, a blank image, an image of noise.
  add_image("missing", dir / "missing.png");
  const int w = r.survey.sensor.width_px();
  const int h = r.survey.sensor.height_px();
  targets::WriteGreyImage(dir / "blank.png", targets::GreyImage(w, h, 0.05f));
  add_image("blank", dir / "blank.png");
  targets::GreyImage noise(w, h, 0.0f);
  std::mt19937 random(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) noise.at(x, y) = u(random);
  targets::WriteGreyImage(dir / "noise.png", noise);
  add_image("noise", dir / "noise.png");

  std::vector<std::string> stages;
  Reporter reporter;
  reporter.OnProgress([&](const Progress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.emplace_back(p.stage);
    return ProgressAction::kContinue;
  });
  const PhotographMeasurement measured = MeasurePhotographs(project, reporter);
  fs::remove_all(dir);
  for (const char* stage : {"target detection", "dot detection", "dot matching"})
    EXPECT_NE(std::find(stages.begin(), stages.end(), stage), stages.end()) << stage;
  for (const char* left_out : {"image missing", "image blank", "image noise"}) {
    EXPECT_TRUE(std::any_of(measured.warnings.begin(), measured.warnings.end(),
                            [&](const std::string& warning) {
                              return warning.rfind(left_out, 0) == 0 &&
                                     warning.find("left out") != std::string::npos;
                            }))
        << left_out;
  }
  ASSERT_EQ(measured.project.images.size(), r.views.size());
  ASSERT_TRUE(measured.dots);
  ASSERT_EQ(measured.project.distances.size(), 1u);

  // Each named dot is one survey dot: the one whose image centre is nearest (dots image some
  // 20 px apart or more, so that is the dot measured). A dot partly hidden by a strut or cut by
  // the frame (not `visible`) is measured off its centre; a visible one is not.
  std::map<std::string, std::set<int>> truth_of;
  int matched = 0;
  int visible = 0;
  int matched_visible = 0;
  int off_centre = 0;  // by more than kOffCentrePx, all of them dots not wholly visible
  constexpr double kOffCentrePx = 0.5;
  for (std::size_t k = 0; k < r.views.size(); ++k) {
    const auto& truth = r.views[k].dots;
    for (const auto& d : truth) visible += d.visible;
    for (const auto& p : measured.project.images[k].points) {
      if (p.point_id[0] != 'D') continue;
      ++matched;
      int nearest = -1;
      double best = 1e300;
      for (std::size_t d = 0; d < truth.size(); ++d) {
        const double distance = (truth[d].centre_px - p.xy).norm();
        if (distance < best) best = distance, nearest = static_cast<int>(d);
      }
      ASSERT_LT(best, 3.0) << p.point_id << " in V" << k;
      if (best > kOffCentrePx) {
        ++off_centre;
        EXPECT_FALSE(truth[nearest].visible) << p.point_id << " in V" << k << ": " << best;
      }
      truth_of[p.point_id].insert(nearest);
      matched_visible += truth[nearest].visible;
    }
  }
  for (const auto& [name, dots] : truth_of) EXPECT_EQ(dots.size(), 1u) << name;
  RecordProperty("visible", visible);
  RecordProperty("matched", matched);
  RecordProperty("off_centre", off_centre);
  RecordProperty("matched_visible", matched_visible);
  RecordProperty("eccentricity_rms_px", fmt::format("{:.4f}", measured.dots->eccentricity_rms_px));
  EXPECT_GT(matched_visible, 0.9 * visible) << matched_visible << " of " << visible;

  // The bundle adjustment runs on what was measured.
  const ProjectRun run = measure::testing::AdjustMeasured(measured.project);
  RecordProperty("sigma0", fmt::format("{:.3f}", run.adjustment.statistics.sigma0));
  RecordProperty("removed", static_cast<int>(run.adjustment.removed.size()));
  EXPECT_LT(run.adjustment.statistics.sigma0, 2.0);
  for (const auto& p : run.adjustment.points) {
    const auto it = truth_of.find(p.id);
    if (it == truth_of.end()) continue;
    EXPECT_LT((p.point_in_world - r.survey.dots[*it->second.begin()].centre_in_world).norm(), 2e-3)
        << p.id;
  }
}

}  // namespace
}  // namespace rtcal::pipeline
