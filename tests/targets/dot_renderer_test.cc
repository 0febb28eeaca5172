// DrawDots against geometry computed apart from it: the centroid of a clean rendering, the
// area a strut hides, the brightness law; the dish survey's scene against its specification.

#include "rtcal/targets/dot_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/targets/dot_detector.h"

#include "dish_survey.h"
#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

// A camera 2 m in front of the plane z = 0 (looking along +z from z = −2), distortion included.
TagRenderCamera ObliqueCamera() {
  return {camera::CollinearityModel::Ideal(8e-3), testing::TestSensor(),
          testing::LookAt({0.5, -0.3, -2.0}, {0.05, 0.02, 0.0}, -Eigen::Vector3d::UnitY(), 0.3)};
}

// Dots of 25 mm on the plane z = 0, their reflecting side towards −z (the camera).
std::vector<SceneDot> PlaneDots() {
  std::vector<SceneDot> dots;
  for (int j = -2; j <= 2; ++j) {
    for (int i = -2; i <= 2; ++i) {
      dots.push_back(
          {{0.05 + 0.11 * i + 0.003 * j, 0.02 + 0.09 * j, 0.0}, -Eigen::Vector3d::UnitZ(), 0.025});
    }
  }
  return dots;
}

TEST(DrawDots, CentroidOfACleanRenderingIsTheEllipseCentre) {
  const TagRenderCamera camera = ObliqueCamera();
  GreyImage image(1280, 960, 0.0f);
  DotRenderOptions options;
  options.supersampling = 32;
  const std::vector<SceneDot> dots = PlaneDots();
  const std::vector<DotTruth> truth = DrawDots(image, dots, {}, camera, options);
  ASSERT_EQ(truth.size(), dots.size());
  double largest_eccentricity = 0, error2 = 0, largest_error = 0;
  for (std::size_t i = 0; i < dots.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(truth[i].visible);
    EXPECT_EQ(truth[i].occluded_fraction, 0.0);
    // The grey-weighted centroid of the dot's pixels: a uniform ellipse's area centroid, its
    // centre. Its box from the truth, generously (the dots are ~20 px, 90 px apart).
    const Eigen::Vector2d c = truth[i].ellipse_centre_px;
    double sum = 0, su = 0, sv = 0;
    for (int v = static_cast<int>(c.y()) - 25; v <= static_cast<int>(c.y()) + 25; ++v) {
      for (int u = static_cast<int>(c.x()) - 25; u <= static_cast<int>(c.x()) + 25; ++u) {
        sum += image.at(u, v);
        su += image.at(u, v) * u;
        sv += image.at(u, v) * v;
      }
    }
    ASSERT_GT(sum, 0);
    const Eigen::Vector2d error = Eigen::Vector2d(su / sum, sv / sum) - c;
    error2 += 0.5 * error.squaredNorm();
    largest_error = std::max(largest_error, error.cwiseAbs().maxCoeff());
    // And centre_px is the projected centre (as EccentricityOffsetPx defines the difference).
    const Eigen::Vector2d offset =
        EccentricityOffsetPx(camera.model, camera.sensor, camera.cam_from_world,
                             dots[i].centre_in_world, dots[i].normal_in_world, dots[i].diameter_m);
    EXPECT_LT((truth[i].ellipse_centre_px - truth[i].centre_px - offset).norm(), 1e-9);
    largest_eccentricity = std::max(largest_eccentricity, offset.norm());
  }
  // The rim's coverage is quantised by the 1,024 samples of the pixels it crosses: the error
  // falls as 1/S (0.003 px at S = 8, 0.0007 px at S = 32 measured), 1e-3 px RMS at S = 32.
  EXPECT_LT(std::sqrt(error2 / dots.size()), 1e-3);
  EXPECT_LT(largest_error, 2.5e-3);
  // The view is oblique enough for the eccentricity to be more than the rendering's error.
  EXPECT_GT(largest_eccentricity, 0.01);
}

TEST(DrawDots, BrightnessFallsWithDistanceIncidenceAndOffAxis) {
  // An ideal camera at the origin looking along +z; dots big enough to have a flat interior.
  const camera::DigitalSensor sensor(400, 300, 10e-6, 10e-6);
  const TagRenderCamera camera{camera::CollinearityModel::Ideal(10e-3), sensor, {}};
  const double tilt = 0.6;  // rad, of the third dot's normal from the line of sight
  const Eigen::Vector3d towards(0, 0, -1);
  const std::vector<SceneDot> dots = {
      {{0.0, 0.0, 10.0}, towards, 0.4},
      {{-1.0, 0.0, 20.0}, towards, 0.8},
      {{0.0, 2.0, 20.0}, Eigen::Vector3d(std::sin(tilt), 0.0, -std::cos(tilt)), 0.8}};
  DotRenderOptions options;
  options.reference_distance_m = 10.0;
  options.dot_brightness = 0.8;
  options.incidence_exponent = 2.0;
  options.beam_exponent = 4.0;
  GreyImage image(400, 300, 0.0f);
  const std::vector<DotTruth> truth = DrawDots(image, dots, {}, camera, options);
  const auto value_at = [&](const DotTruth& t) {
    return image.at(static_cast<int>(std::lround(t.ellipse_centre_px.x())),
                    static_cast<int>(std::lround(t.ellipse_centre_px.y())));
  };
  const auto expected = [&](const SceneDot& d) {
    const double distance = d.centre_in_world.norm();
    const double incidence = -d.normal_in_world.dot(d.centre_in_world) / distance;
    const double off_axis = d.centre_in_world.z() / distance;
    return 0.8 * std::pow(10.0 / distance, 2) * std::pow(incidence, 2) * std::pow(off_axis, 4);
  };
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(value_at(truth[i]), expected(dots[i]), 1e-6) << i;
}

TEST(DrawDots, AStrutHidesTheFractionOfTheDotItsShadowCovers) {
  // Ideal camera at the origin looking along +z; a dot of radius R at 10 m seen square on; a
  // strut of radius ρ along x at 5 m, offset by y0: in the dot's plane (twice as far) it hides
  // the band |y − 2·y0| < 2ρ of the disc.
  const camera::DigitalSensor sensor(400, 300, 10e-6, 10e-6);
  const TagRenderCamera camera{camera::CollinearityModel::Ideal(10e-3), sensor, {}};
  const double R = 0.2, rho = 0.02;
  const std::vector<SceneDot> dots = {{{0.0, 0.0, 10.0}, -Eigen::Vector3d::UnitZ(), 2 * R}};
  for (const double y0 : {0.0, 0.04}) {
    SCOPED_TRACE(y0);
    const std::vector<SceneStrut> struts = {{{-3.0, y0, 5.0}, {3.0, y0, 5.0}, rho}};
    GreyImage image(400, 300, 0.0f);
    const std::vector<DotTruth> truth = DrawDots(image, dots, struts, camera);
    // The area of the disc between y = lo and y = hi: ∫ 2√(R² − y²) dy.
    const auto below = [&](double y) {
      y = std::clamp(y, -R, R);
      return y * std::sqrt(R * R - y * y) + R * R * std::asin(y / R);
    };
    const double lo = 2 * y0 - 2 * rho, hi = 2 * y0 + 2 * rho;
    const double fraction = (below(hi) - below(lo)) / (M_PI * R * R);
    EXPECT_NEAR(truth[0].occluded_fraction, fraction, 2e-3);
    EXPECT_FALSE(truth[0].visible);
    // The strut is drawn dark across the image at the dot's centre row when it passes there.
    if (y0 == 0.0) {
      EXPECT_NEAR(image.at(200, 150), DotRenderOptions{}.strut_value, 1e-6);
      EXPECT_NEAR(image.at(20, 150), DotRenderOptions{}.strut_value, 1e-6);
    }
  }
}

TEST(StrutsHide, APointBehindAStrutIsHiddenOneBesideOrBeforeItIsNot) {
  // A strut along x at z = 5 m, radius 2 cm; the camera at the origin.
  const std::vector<SceneStrut> struts = {{{-1.0, 0.0, 5.0}, {1.0, 0.0, 5.0}, 0.02}};
  const Eigen::Vector3d camera(0, 0, 0);
  EXPECT_TRUE(StrutsHide(camera, {0.0, 0.0, 10.0}, struts));
  EXPECT_TRUE(StrutsHide(camera, {0.3, 0.03, 10.0}, struts));   // its shadow is 4 cm wide at 10 m
  EXPECT_FALSE(StrutsHide(camera, {0.3, 0.05, 10.0}, struts));  // beside the shadow
  EXPECT_FALSE(StrutsHide(camera, {0.0, 0.0, 4.0}, struts));    // in front of the strut
  EXPECT_FALSE(StrutsHide(camera, {3.0, 0.0, 10.0}, struts));   // past its end
  EXPECT_THROW(StrutsHide(camera, {0, 0, 10}, {{{0, 0, 5}, {0, 0, 5}, 0.02}}),
               InvalidArgumentError);
}

TEST(DrawDots, DotsBehindTurnedAwayOrOutsideAreNotVisible) {
  const camera::DigitalSensor sensor(200, 150, 10e-6, 10e-6);
  const TagRenderCamera camera{camera::CollinearityModel::Ideal(10e-3), sensor, {}};
  const std::vector<SceneDot> dots = {
      {{0.0, 0.0, -5.0}, Eigen::Vector3d::UnitZ(), 0.1},   // behind the camera
      {{0.0, 0.0, 5.0}, Eigen::Vector3d::UnitZ(), 0.1},    // its back to the camera
      {{0.75, 0.0, 5.0}, -Eigen::Vector3d::UnitZ(), 0.1},  // half outside the image
      {{0.0, 0.0, 5.0}, -Eigen::Vector3d::UnitZ(), 0.1}};  // seen
  GreyImage image(200, 150, 0.0f);
  const std::vector<DotTruth> truth = DrawDots(image, dots, {}, camera);
  EXPECT_FALSE(truth[0].visible);
  EXPECT_FALSE(truth[1].visible);
  EXPECT_FALSE(truth[2].visible);
  EXPECT_TRUE(truth[3].visible);
  EXPECT_NEAR(truth[3].centre_px.x(), 99.5, 1e-9);
}

TEST(DrawDots, RejectsBadInput) {
  const TagRenderCamera camera = ObliqueCamera();
  GreyImage image(1280, 960, 0.0f);
  GreyImage wrong(640, 480, 0.0f);
  const std::vector<SceneDot> dots = PlaneDots();
  EXPECT_THROW(DrawDots(wrong, dots, {}, camera), InvalidArgumentError);
  for (const int s : {0, 33}) {
    DotRenderOptions o;
    o.supersampling = s;
    EXPECT_THROW(DrawDots(image, dots, {}, camera, o), InvalidArgumentError);
  }
  DotRenderOptions negative;
  negative.reference_distance_m = -1;
  EXPECT_THROW(DrawDots(image, dots, {}, camera, negative), InvalidArgumentError);
  std::vector<SceneDot> bad = dots;
  bad[3].diameter_m = 0;
  EXPECT_THROW(DrawDots(image, bad, {}, camera), InvalidArgumentError);
  bad = dots;
  bad[1].normal_in_world = {0, 0, -2};
  EXPECT_THROW(DrawDots(image, bad, {}, camera), InvalidArgumentError);
  EXPECT_THROW(DrawDots(image, dots, {{{0, 0, 1}, {0, 0, 1}, 0.1}}, camera), InvalidArgumentError);
  EXPECT_THROW(DrawDots(image, dots, {{{0, 0, 1}, {1, 0, 1}, 0.0}}, camera), InvalidArgumentError);
}

TEST(DishSurvey, HasTheSpecifiedSceneAndImagesDotsAtSixToTwelvePixels) {
  const testing::DishSurvey survey = testing::MakeDishSurvey();
  EXPECT_GT(survey.dots.size(), 1800u);
  EXPECT_LT(survey.dots.size(), 2300u);
  EXPECT_EQ(survey.tags.size(), 40u);
  EXPECT_GE(survey.cam_from_world.size(), 40u);
  EXPECT_EQ(survey.struts.size(), 4u);
  for (const SceneDot& d : survey.dots) {
    // On the paraboloid, its normal the surface's.
    EXPECT_NEAR(d.centre_in_world.z(),
                d.centre_in_world.head<2>().squaredNorm() / (4 * survey.focal_length_m), 1e-12);
    EXPECT_LE(d.centre_in_world.head<2>().norm(), 0.5 * survey.diameter_m);
  }
  // Three of the views: most dots in each, imaged 6 … 12 px across (the rim's projection).
  for (const int k : {0, 21, 40}) {
    SCOPED_TRACE(k);
    const TagRenderCamera camera{survey.model, survey.sensor, survey.cam_from_world[k]};
    GreyImage image(survey.sensor.width_px(), survey.sensor.height_px(), 0.0f);
    const std::vector<DotTruth> truth = DrawDots(image, survey.dots, survey.struts, camera);
    std::vector<double> diameters;
    int visible = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!truth[i].visible) continue;
      ++visible;
      const SceneDot& d = survey.dots[i];
      const Eigen::Vector3d e1 = d.normal_in_world.unitOrthogonal();
      const Eigen::Vector3d e2 = d.normal_in_world.cross(e1);
      double largest = 0;
      for (int j = 0; j < 16; ++j) {
        const double a = M_PI * j / 16;
        const Eigen::Vector3d offset = 0.5 * d.diameter_m * (std::cos(a) * e1 + std::sin(a) * e2);
        const auto p =
            survey.model.ImageFromCam(camera.cam_from_world * (d.centre_in_world + offset));
        const auto q =
            survey.model.ImageFromCam(camera.cam_from_world * (d.centre_in_world - offset));
        largest = std::max(
            largest, (survey.sensor.PixelFromImage(*p) - survey.sensor.PixelFromImage(*q)).norm());
      }
      diameters.push_back(largest);
    }
    EXPECT_GT(visible, 0.6 * survey.dots.size());
    std::sort(diameters.begin(), diameters.end());
    EXPECT_GE(diameters.front(), 5.0);
    EXPECT_LE(diameters.back(), 13.0);
  }
}

TEST(DishSurvey, ImagesHoldTagsDotsStrutsAndNoise) {
  const testing::DishSurvey survey = testing::MakeDishSurvey();
  const testing::DishImage view = testing::RenderDishImage(survey, 5);
  ASSERT_EQ(view.image.width_px, survey.sensor.width_px());
  ASSERT_EQ(view.dots.size(), survey.dots.size());
  ASSERT_EQ(view.tags.size(), survey.tags.size());
  int tags = 0, hidden = 0;
  for (const TagTruth& t : view.tags) tags += t.visible;
  for (const DotTruth& d : view.dots) hidden += d.occluded_fraction > 0;
  EXPECT_GT(tags, 20);
  EXPECT_GT(hidden, 0);  // the feed legs cross the dish in this view
  // 8-bit values.
  for (std::size_t i = 0; i < view.image.values.size(); i += 9973) {
    const float level = view.image.values[i] * 255.0f;
    EXPECT_NEAR(level, std::round(level), 1e-3);
  }
}

}  // namespace
}  // namespace rtcal::targets
