// DetectDots: constructed images (ellipses drawn in pixel space here) for each rejection reason,
// bit depths and bad input; rendered scenes (dot_renderer.h) for accuracy against the truth.

#include "rtcal/targets/dot_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/targets/dot_renderer.h"
#include "rtcal/targets/tag_renderer.h"

#include "dish_survey.h"

namespace rtcal::targets {
namespace {

namespace dish = rtcal::targets::testing;

// An ellipse in pixel space: centre, semi-axes, angle of the first from +u towards +v.
struct PixelEllipse {
  Eigen::Vector2d centre;
  double a = 5.0, b = 5.0, angle = 0.0;
  double value = 0.8;  // grey value inside
};

// Draws `e` over `image` with 16 × 16 samples in each pixel (an area coverage good to 1/256).
void DrawEllipse(GreyImage& image, const PixelEllipse& e) {
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  const int r = static_cast<int>(std::ceil(std::max(e.a, e.b))) + 1;
  constexpr int kSamples = 16;
  for (int v = static_cast<int>(e.centre.y()) - r; v <= static_cast<int>(e.centre.y()) + r + 1;
       ++v) {
    for (int u = static_cast<int>(e.centre.x()) - r; u <= static_cast<int>(e.centre.x()) + r + 1;
         ++u) {
      if (u < 0 || v < 0 || u >= image.width_px || v >= image.height_px) continue;
      int inside = 0;
      for (int j = 0; j < kSamples; ++j) {
        for (int i = 0; i < kSamples; ++i) {
          const double du = u - 0.5 + (i + 0.5) / kSamples - e.centre.x();
          const double dv = v - 0.5 + (j + 0.5) / kSamples - e.centre.y();
          const double x = c * du + s * dv, y = -s * du + c * dv;
          inside += x * x / (e.a * e.a) + y * y / (e.b * e.b) <= 1.0;
        }
      }
      const double coverage = inside / double(kSamples * kSamples);
      image.at(u, v) = static_cast<float>((1 - coverage) * image.at(u, v) + coverage * e.value);
    }
  }
}

TagRenderOptions Degrade(double blur, double noise, std::uint64_t seed, int bits = 8) {
  TagRenderOptions o;
  o.blur_sigma_px = blur;
  o.noise_sigma = noise;
  o.seed = seed;
  o.bit_depth = bits;
  return o;
}

// A grid of dots at random sub-pixel positions, sizes and orientations, with their centres.
std::vector<PixelEllipse> DotGrid(int columns, int rows, double pitch, std::uint64_t seed) {
  SeededRandom random(seed);
  std::vector<PixelEllipse> dots;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      PixelEllipse e;
      e.centre = {pitch * (c + 1) + random.Uniform(), pitch * (r + 1) + random.Uniform()};
      e.a = 3.0 + 3.0 * random.Uniform();
      e.b = e.a * (0.6 + 0.4 * random.Uniform());
      e.angle = M_PI * random.Uniform();
      e.value = 0.5 + 0.3 * random.Uniform();
      dots.push_back(e);
    }
  }
  return dots;
}

// The detected dot nearest `centre`, if within `radius`.
const DotObservation* Nearest(const DotDetection& found, const Eigen::Vector2d& centre,
                              double radius = 2.0) {
  const DotObservation* best = nullptr;
  for (const DotObservation& d : found.dots) {
    if ((d.centre_px - centre).norm() < radius &&
        (best == nullptr || (d.centre_px - centre).norm() < (best->centre_px - centre).norm())) {
      best = &d;
    }
  }
  return best;
}

std::vector<DotRejection> Reasons(const DotDetection& found) {
  std::vector<DotRejection> reasons;
  for (const RejectedBlob& r : found.rejected) reasons.push_back(r.reason);
  return reasons;
}

// With either method: no dot, and one blob left out as not elliptical.
void ExpectOnlyNotElliptical(const GreyImage& image) {
  for (const DotCentreMethod method :
       {DotCentreMethod::kGreyCentroid, DotCentreMethod::kEllipseFit}) {
    SCOPED_TRACE(DotCentreMethodName(method));
    DotDetectorOptions options;
    options.method = method;
    const DotDetection found = DetectDots(image, options);
    EXPECT_TRUE(found.dots.empty());
    EXPECT_EQ(Reasons(found), std::vector<DotRejection>{DotRejection::kNotElliptical});
  }
}

TEST(DetectDots, FindsEveryDotOfAGridToASmallFractionOfAPixel) {
  for (const DotCentreMethod method :
       {DotCentreMethod::kGreyCentroid, DotCentreMethod::kEllipseFit}) {
    SCOPED_TRACE(DotCentreMethodName(method));
    GreyImage image(400, 300, 0.04f);
    const std::vector<PixelEllipse> dots = DotGrid(12, 9, 30.0, 7);
    for (const PixelEllipse& e : dots) DrawEllipse(image, e);
    DegradeImage(image, Degrade(0.7, 0.01, 3));
    DotDetectorOptions options;
    options.method = method;
    const DotDetection found = DetectDots(image, options);
    EXPECT_EQ(found.dots.size(), dots.size());
    double sum2 = 0;
    int n = 0;
    for (const PixelEllipse& e : dots) {
      const DotObservation* d = Nearest(found, e.centre);
      ASSERT_NE(d, nullptr) << e.centre.transpose();
      sum2 += (d->centre_px - e.centre).squaredNorm() / 2;
      ++n;
      EXPECT_NEAR(d->semi_major_px, e.a, 0.35);
      EXPECT_NEAR(d->semi_minor_px, e.b, 0.35);
      EXPECT_GT(d->sigma_px, 0);
    }
    // The requirement for each coordinate, with blur and 1 % noise.
    EXPECT_LT(std::sqrt(sum2 / n), 0.03);
    // 1 % noise, estimated from the picture (8-bit levels and blur do not fool it by much).
    EXPECT_NEAR(found.noise_sigma, 0.01, 0.0015);
    // Threads change nothing but the time.
    options.threads = 2;
    const DotDetection threaded = DetectDots(image, options);
    ASSERT_EQ(threaded.dots.size(), found.dots.size());
    ASSERT_EQ(threaded.rejected.size(), found.rejected.size());
    for (std::size_t i = 0; i < found.dots.size(); ++i) {
      EXPECT_EQ(threaded.dots[i].centre_px, found.dots[i].centre_px);
    }
  }
}

TEST(DetectDots, RejectsBlobsTouchingTheBorder) {
  GreyImage image(120, 80, 0.04f);
  DrawEllipse(image, {{2.0, 40.0}, 5, 5, 0, 0.8});    // cut by the left edge
  DrawEllipse(image, {{60.0, 40.0}, 5, 5, 0, 0.8});   // whole
  DrawEllipse(image, {{117.5, 77.0}, 4, 4, 0, 0.8});  // in the corner
  const DotDetection found = DetectDots(image);
  ASSERT_EQ(found.dots.size(), 1u);
  EXPECT_NEAR(found.dots[0].centre_px.x(), 60.0, 0.02);
  EXPECT_EQ(Reasons(found), std::vector<DotRejection>(2, DotRejection::kTouchesBorder));
}

TEST(DetectDots, RejectsAMergedPairAsNotElliptical) {
  GreyImage image(120, 80, 0.04f);
  DrawEllipse(image, {{50.0, 40.0}, 5, 5, 0, 0.8});
  DrawEllipse(image, {{59.0, 41.0}, 5, 5, 0, 0.8});  // overlapping the first
  DegradeImage(image, Degrade(0.7, 0.005, 1));
  ExpectOnlyNotElliptical(image);
}

TEST(DetectDots, RejectsSaturatedTooSmallTooLargeAndLowContrastBlobs) {
  GreyImage image(400, 200, 0.04f);
  DrawEllipse(image, {{40.0, 50.0}, 6, 6, 0, 1.5});       // clipped at full scale by quantisation
  DrawEllipse(image, {{100.0, 50.0}, 0.8, 0.8, 0, 0.9});  // a glint
  DrawEllipse(image, {{250.0, 100.0}, 60, 55, 0, 0.6});   // beyond max_diameter_px = 80
  DrawEllipse(image, {{40.0, 150.0}, 6, 6, 0, 0.075});    // 0.035 above the background
  DrawEllipse(image, {{100.0, 150.0}, 6, 6, 0, 0.6});     // a good dot
  DegradeImage(image, Degrade(0.7, 0.002, 2));
  const DotDetection found = DetectDots(image);
  ASSERT_EQ(found.dots.size(), 1u);
  EXPECT_NEAR(found.dots[0].centre_px.x(), 100.0, 0.03);
  EXPECT_NEAR(found.dots[0].centre_px.y(), 150.0, 0.03);
  std::vector<DotRejection> reasons = Reasons(found);
  std::sort(reasons.begin(), reasons.end());
  EXPECT_EQ(reasons,
            (std::vector<DotRejection>{DotRejection::kSaturated, DotRejection::kTooSmall,
                                       DotRejection::kTooLarge, DotRejection::kLowContrast}));
  // Lowering the contrast limit accepts the faint dot.
  DotDetectorOptions faint;
  faint.min_contrast = 0.02;
  EXPECT_EQ(DetectDots(image, faint).dots.size(), 2u);
}

TEST(DetectDots, RejectsElongatedAndIrregularBlobsAsNotElliptical) {
  GreyImage image(200, 100, 0.04f);
  DrawEllipse(image, {{50.0, 50.0}, 20, 2.5, 0.3, 0.7});  // a streak: axis ratio 0.125
  // A square of 12 px: its edge is 0.5 … 0.7 px off the best ellipse.
  for (int v = 44; v < 56; ++v)
    for (int u = 144; u < 156; ++u) image.at(u, v) = 0.7f;
  DegradeImage(image, Degrade(0.7, 0.003, 4));
  const DotDetection found = DetectDots(image);
  EXPECT_TRUE(found.dots.empty());
  EXPECT_EQ(Reasons(found), std::vector<DotRejection>(2, DotRejection::kNotElliptical));
}

TEST(DetectDots, SixteenBitAndFloatImagesGiveTheSameCentres) {
  GreyImage drawing(200, 150, 0.04f);
  const std::vector<PixelEllipse> dots = DotGrid(5, 4, 30.0, 11);
  for (const PixelEllipse& e : dots) DrawEllipse(drawing, e);
  for (const int bits : {16, 0}) {
    SCOPED_TRACE(bits);
    GreyImage image = drawing;
    DegradeImage(image, Degrade(0.7, 0.004, 5, bits));
    const DotDetection found = DetectDots(image);
    ASSERT_EQ(found.dots.size(), dots.size());
    for (const PixelEllipse& e : dots) {
      const DotObservation* d = Nearest(found, e.centre);
      ASSERT_NE(d, nullptr);
      EXPECT_LT((d->centre_px - e.centre).norm(), 0.03);
    }
  }
}

TEST(DetectDots, FindsDimDotsWhereTheFlashFallsOff) {
  // Background and dots both fall off towards the right as a ring flash's light does: dots of
  // contrast 0.6 on the left, 0.09 on the right, on a background from 0.1 down to 0.03.
  GreyImage image(600, 120, 0.0f);
  const auto falloff = [](double u) { return std::exp(-2.0 * u / 600.0); };
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 600; ++u) image.at(u, v) = static_cast<float>(0.02 + 0.08 * falloff(u));
  std::vector<PixelEllipse> dots;
  for (int k = 0; k < 18; ++k) {
    const double u = 25.0 + 31.0 * k + 0.3 * k / 7.0;
    const double value = 0.02 + 0.68 * falloff(u);
    dots.push_back({{u, 40.0 + 0.37 * k}, 4.5, 4.0, 0.2 * k, value});
    dots.push_back({{u + 10.0, 85.0 - 0.21 * k}, 4.0, 3.5, -0.1 * k, value});
  }
  for (const PixelEllipse& e : dots) DrawEllipse(image, e);
  DegradeImage(image, Degrade(0.7, 0.005, 6));
  const DotDetection found = DetectDots(image);
  for (const PixelEllipse& e : dots) {
    SCOPED_TRACE(e.centre.x());
    const DotObservation* d = Nearest(found, e.centre);
    ASSERT_NE(d, nullptr);
    // The dimmest have a fifth of the brightest one's signal to noise: within 4 of their own σ.
    EXPECT_LT((d->centre_px - e.centre).norm(), std::max(0.03, 4 * d->sigma_px));
  }
}

TEST(DetectDots, BadInputGivesSaneResults) {
  // Random noise: whatever passes must be an ellipse of an accepted size; nothing crashes.
  GreyImage noise(256, 256);
  SeededRandom random(9);
  for (float& v : noise.values) v = static_cast<float>(random.Uniform());
  const DotDetection from_noise = DetectDots(noise);
  for (const DotObservation& d : from_noise.dots) {
    EXPECT_GE(2 * d.semi_major_px, 3.0);
    EXPECT_TRUE(d.centre_px.allFinite());
  }
  for (const float fill : {0.0f, 1.0f}) {
    const DotDetection flat = DetectDots(GreyImage(64, 48, fill));
    EXPECT_TRUE(flat.dots.empty());
    EXPECT_TRUE(flat.rejected.empty());
  }
  EXPECT_TRUE(DetectDots(GreyImage(1, 1, 0.5f)).dots.empty());
  EXPECT_TRUE(DetectDots(GreyImage()).dots.empty());
  GreyImage nan_image(32, 32, std::nanf(""));
  EXPECT_TRUE(DetectDots(nan_image).dots.empty());
}

TEST(DetectDots, RejectsBadOptionsAndImages) {
  const GreyImage image(16, 16, 0.0f);
  const auto expect_invalid = [&](auto change) {
    DotDetectorOptions options;
    change(options);
    EXPECT_THROW(DetectDots(image, options), InvalidArgumentError);
  };
  expect_invalid([](DotDetectorOptions& o) { o.min_diameter_px = 0; });
  expect_invalid([](DotDetectorOptions& o) { o.max_diameter_px = 2; });
  expect_invalid([](DotDetectorOptions& o) { o.min_contrast = 0; });
  expect_invalid([](DotDetectorOptions& o) { o.min_axis_ratio = 1.5; });
  expect_invalid([](DotDetectorOptions& o) { o.max_ellipse_rms_px = -1; });
  expect_invalid([](DotDetectorOptions& o) { o.max_saturated_px = 0; });
  expect_invalid([](DotDetectorOptions& o) { o.border_margin_px = -1; });
  expect_invalid([](DotDetectorOptions& o) { o.threshold_contrast_fraction = 0; });
  expect_invalid([](DotDetectorOptions& o) { o.dark_rim_sigmas = -1; });
  expect_invalid([](DotDetectorOptions& o) { o.background_window_px = -5; });
  expect_invalid([](DotDetectorOptions& o) { o.method = static_cast<DotCentreMethod>(7); });
  GreyImage wrong(16, 16);
  wrong.values.pop_back();
  EXPECT_THROW(DetectDots(wrong), InvalidArgumentError);
}

// The precision estimate is honest: over many noise realisations, the RMS of the actual
// errors over the RMS of the predicted σ lies near 1, for both methods, sizes and noise levels.
TEST(DetectDots, SigmaAgreesWithTheScatterOverManyNoisyImages) {
  struct Case {
    double a, b, noise;
  };
  for (const Case c : {Case{5.0, 4.0, 0.01}, Case{3.5, 3.0, 0.02}, Case{8.0, 5.0, 0.005}}) {
    for (const DotCentreMethod method :
         {DotCentreMethod::kGreyCentroid, DotCentreMethod::kEllipseFit}) {
      SCOPED_TRACE(::testing::Message()
                   << DotCentreMethodName(method) << " a " << c.a << " noise " << c.noise);
      double error2 = 0, sigma2 = 0;
      int n = 0;
      constexpr int kTrials = 300;
      for (int k = 0; k < kTrials; ++k) {
        SeededRandom random(1000 + k);
        GreyImage image(40, 40, 0.04f);
        const PixelEllipse e{
            {20 + random.Uniform(), 20 + random.Uniform()}, c.a, c.b, M_PI * random.Uniform(), 0.6};
        DrawEllipse(image, e);
        DegradeImage(image, Degrade(0.7, c.noise, 5000 + k, 0));
        DotDetectorOptions options;
        options.method = method;
        const DotDetection found = DetectDots(image, options);
        if (found.dots.size() != 1) continue;
        error2 += (found.dots[0].centre_px - e.centre).squaredNorm() / 2;
        sigma2 += found.dots[0].sigma_px * found.dots[0].sigma_px;
        ++n;
      }
      ASSERT_GE(n, kTrials * 0.98);
      const double ratio = std::sqrt(error2 / sigma2);
      std::printf("%s a %.1f b %.1f noise %.3f: RMS error %.4f px, RMS sigma %.4f px, ratio %.2f\n",
                  DotCentreMethodName(method), c.a, c.b, c.noise, std::sqrt(error2 / n),
                  std::sqrt(sigma2 / n), ratio);
      // 300 trials give the ratio to about ±4 % (1/√(2·300) relative); the band.
      EXPECT_GT(ratio, 0.7);
      EXPECT_LT(ratio, 1.5);
    }
  }
}

// Detections matched to a dish image's truth: each detection to the nearest dot's ellipse
// centre within 3.5 px (or, for a dot a strut hides a part of, within its outline), counted as
// found when that dot is visible.
struct DishScore {
  int visible = 0, found = 0, false_dots = 0, in_tags = 0;
  // Visible dots with a strut within 4 px of their rim (which the dark rim test leaves out), and
  // how many of them were found.
  int beside_strut = 0, beside_strut_found = 0;
  int hidden_third = 0, hidden_third_found = 0;  // dots a strut hides a third or more of
  double ellipse_error2 = 0, centre_error2 = 0;  // per coordinate, summed over found dots
  double sigma2 = 0;                             // the predicted σ², summed likewise
  double largest_eccentricity_px = 0;
};

// Dot k's image radius, px (its diameter over its depth, through the principal distance).
double ImageRadiusPx(const dish::DishSurvey& survey, const dish::DishImage& view, int k) {
  const SceneDot& dot = survey.dots[k];
  const double depth = (view.cam_from_world * dot.centre_in_world).z();
  return 0.5 * dot.diameter_m * survey.model.c_m() / (survey.sensor.mean_pitch_m() * depth);
}

// Whether a strut hides a point of the circle 4 px outside dot k's rim (in its plane).
bool BesideStrut(const dish::DishSurvey& survey, const dish::DishImage& view, int k) {
  const SceneDot& dot = survey.dots[k];
  const double radius_px = ImageRadiusPx(survey, view, k);
  const double radius_m = 0.5 * dot.diameter_m * (radius_px + 4.0) / radius_px;
  const Eigen::Vector3d e1 = dot.normal_in_world.unitOrthogonal();
  const Eigen::Vector3d e2 = dot.normal_in_world.cross(e1);
  const Eigen::Vector3d camera = view.cam_from_world.OriginOfBInA();
  for (int j = 0; j < 24; ++j) {
    const double a = 2 * M_PI * j / 24;
    if (StrutsHide(camera, dot.centre_in_world + radius_m * (std::cos(a) * e1 + std::sin(a) * e2),
                   survey.struts)) {
      return true;
    }
  }
  return false;
}

DishScore ScoreDish(const dish::DishSurvey& survey, const dish::DishImage& view,
                    const DotDetection& found) {
  DishScore score;
  // A coarse grid of the truths' ellipse centres for the look-up.
  constexpr int kCell = 16;
  const int gu = survey.sensor.width_px() / kCell + 1, gv = survey.sensor.height_px() / kCell + 1;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(gu * gv));
  for (std::size_t i = 0; i < view.dots.size(); ++i) {
    const DotTruth& t = view.dots[i];
    const Eigen::Vector2d& c = t.ellipse_centre_px;
    score.visible += t.visible;
    score.beside_strut += t.visible && BesideStrut(survey, view, static_cast<int>(i));
    score.hidden_third += t.occluded_fraction >= 1.0 / 3 && t.occluded_fraction < 0.9;
    if (c.x() < 0 || c.y() < 0 || c.x() >= gu * kCell || c.y() >= gv * kCell) continue;
    grid[static_cast<int>(c.y()) / kCell * gu + static_cast<int>(c.x()) / kCell].push_back(
        static_cast<int>(i));
  }
  std::vector<char> matched(view.dots.size(), 0);
  for (const DotObservation& d : found.dots) {
    int best = -1;
    double best_distance = 3.5;
    const int cu = static_cast<int>(d.centre_px.x()) / kCell;
    const int cv = static_cast<int>(d.centre_px.y()) / kCell;
    for (int j = std::max(0, cv - 1); j <= std::min(gv - 1, cv + 1); ++j) {
      for (int i = std::max(0, cu - 1); i <= std::min(gu - 1, cu + 1); ++i) {
        for (const int k : grid[j * gu + i]) {
          const double distance = (view.dots[k].ellipse_centre_px - d.centre_px).norm();
          // What is left of a dot a strut hides most of lies inside its outline.
          const double reach =
              view.dots[k].occluded_fraction > 0 ? ImageRadiusPx(survey, view, k) : 0;
          if (distance < std::max(best_distance, reach) && (best < 0 || distance < best_distance)) {
            best_distance = distance;
            best = k;
          }
        }
      }
    }
    if (best < 0) {
      // Inside a tag: a small square of its white cells can look like a dot; what finds the
      // tags knows where they are (the measurement leaves such dots out).
      const bool in_tag = std::any_of(view.tags.begin(), view.tags.end(), [&](const TagTruth& t) {
        return (t.centre_px - d.centre_px).norm() <=
               0.625 * (t.corners_px[0] - t.corners_px[2]).norm();
      });
      ++(in_tag ? score.in_tags : score.false_dots);
      continue;
    }
    const DotTruth& truth = view.dots[best];
    if (!truth.visible) {
      score.hidden_third_found +=
          truth.occluded_fraction >= 1.0 / 3 && truth.occluded_fraction < 0.9;
      continue;
    }
    if (matched[best]++) continue;
    ++score.found;
    score.beside_strut_found += BesideStrut(survey, view, best);
    score.ellipse_error2 += 0.5 * (d.centre_px - truth.ellipse_centre_px).squaredNorm();
    score.sigma2 += d.sigma_px * d.sigma_px;
    const SceneDot& dot = survey.dots[best];
    const Eigen::Vector2d offset =
        EccentricityOffsetPx(survey.model, survey.sensor, view.cam_from_world, dot.centre_in_world,
                             dot.normal_in_world, dot.diameter_m);
    score.largest_eccentricity_px = std::max(score.largest_eccentricity_px, offset.norm());
    score.centre_error2 += 0.5 * (d.centre_px - offset - truth.centre_px).squaredNorm();
  }
  return score;
}

DishScore DetectAndScore(const dish::DishSurvey& survey, const dish::DishImage& view,
                         DotCentreMethod method, const char* condition) {
  DotDetectorOptions options;
  options.method = method;
  const DishScore score = ScoreDish(survey, view, DetectDots(view.image, options));
  std::printf(
      "%s, %s: %d of %d visible dots found (%d of %d beside a strut), %d false, %d in tags, %d "
      "of %d dots a third hidden found; RMS %.4f px (ellipse centre), %.4f px (after the "
      "eccentricity correction, up to %.4f px, against the circle's centre), RMS/sigma %.2f\n",
      condition, DotCentreMethodName(method), score.found, score.visible, score.beside_strut_found,
      score.beside_strut, score.false_dots, score.in_tags, score.hidden_third_found,
      score.hidden_third, std::sqrt(score.ellipse_error2 / score.found),
      std::sqrt(score.centre_error2 / score.found), score.largest_eccentricity_px,
      std::sqrt(score.ellipse_error2 / score.sigma2));
  return score;
}

// The dish survey as the issue describes it (about 6 MP, dots of 6 … 12 px, blur 0.7 px, 1 %
// noise, 8 bits, the flash falling off to the corners, tags, struts): at least 99 % of the
// visible dots clear of the struts found (a dot with a strut's dark edge within 3 px of its rim
// is left out by the dark rim test, as a cut one must be), nothing found where no dot is, the scatter as predicted by sigma_px (the
// dimmest views' dots have a signal-to-noise ratio of about 20 at 1 % noise, which limits them to
// about 0.045 px); with the noise of a well-exposed photograph (0.4 %), within 0.03 px RMS of
// the truth for both methods.
TEST(DetectDots, FindsTheDishSurveysDotsToThreeHundredthsOfAPixel) {
  const dish::DishSurvey survey = dish::MakeDishSurvey();
  for (const double noise : {0.01, 0.004}) {
    for (const int k : {3, 26, 44}) {
      dish::DishImageOptions options;
      options.noise_sigma = noise;
      const dish::DishImage view = dish::RenderDishImage(survey, k, options);
      for (const DotCentreMethod method :
           {DotCentreMethod::kGreyCentroid, DotCentreMethod::kEllipseFit}) {
        const std::string condition =
            "image " + std::to_string(k) + ", noise " + std::to_string(noise);
        SCOPED_TRACE(condition + ", " + DotCentreMethodName(method));
        const DishScore score = DetectAndScore(survey, view, method, condition.c_str());
        // Of the dots clear of the struts, 99 %; of all, 98 %.
        EXPECT_GE(score.found - score.beside_strut_found,
                  0.99 * (score.visible - score.beside_strut));
        EXPECT_GE(score.found, 0.98 * score.visible);
        EXPECT_EQ(score.false_dots, 0);
        const double ratio = std::sqrt(score.ellipse_error2 / score.sigma2);
        EXPECT_GT(ratio, 0.7);
        EXPECT_LT(ratio, 1.5);
        if (noise < 0.005) {
          EXPECT_LT(std::sqrt(score.ellipse_error2 / score.found), 0.03);
          EXPECT_LT(std::sqrt(score.centre_error2 / score.found), 0.03);
        }
      }
    }
  }
}

TEST(DetectDots, RejectsClutterAndMostDotsAStrutCuts) {
  const dish::DishSurvey survey = dish::MakeDishSurvey();
  dish::DishImageOptions options;
  options.clutter_count = 90;
  const dish::DishImage view = dish::RenderDishImage(survey, 12, options);
  const DotDetection found = DetectDots(view.image);
  const DishScore score = ScoreDish(survey, view, found);
  EXPECT_EQ(score.false_dots, 0);
  EXPECT_GE(score.found - score.beside_strut_found, 0.99 * (score.visible - score.beside_strut));
  ASSERT_GT(score.hidden_third, 10);  // the view has dots the struts cut
  EXPECT_LE(score.hidden_third_found, 0.1 * score.hidden_third);
  // The clutter is there and rejected: streaks not elliptical, glints too small, blobs too large.
  std::vector<int> reasons(6, 0);
  for (const RejectedBlob& r : found.rejected) ++reasons[static_cast<int>(r.reason)];
  EXPECT_GE(reasons[static_cast<int>(DotRejection::kNotElliptical)], 20);
  EXPECT_GE(reasons[static_cast<int>(DotRejection::kTooSmall)], 20);
  EXPECT_GE(reasons[static_cast<int>(DotRejection::kTooLarge)], 20);
}

TEST(DetectDots, RejectsADotAStrutCutsAcross) {
  // Ideal camera at the origin looking along +z; a dot of 10 px seen square on, a strut at half
  // the distance hiding a band across it, off its centre.
  const camera::DigitalSensor sensor(120, 100, 10e-6, 10e-6);
  const TagRenderCamera camera{camera::CollinearityModel::Ideal(10e-3), sensor, {}};
  const std::vector<SceneDot> dots = {{{0.0, 0.0, 10.0}, -Eigen::Vector3d::UnitZ(), 0.1}};
  const std::vector<SceneStrut> struts = {{{-3.0, 0.012, 5.0}, {3.0, 0.018, 5.0}, 0.01}};
  GreyImage image(120, 100, 0.04f);
  const std::vector<DotTruth> truth = DrawDots(image, dots, struts, camera);
  ASSERT_GT(truth[0].occluded_fraction, 0.1);
  ASSERT_LT(truth[0].occluded_fraction, 0.6);
  DegradeImage(image, Degrade(0.7, 0.005, 8));
  ExpectOnlyNotElliptical(image);
}

TEST(DetectDots, NamesItsMethodsAndReasons) {
  EXPECT_STREQ(DotCentreMethodName(DotCentreMethod::kEllipseFit), "ellipse-fit");
  EXPECT_STREQ(DotCentreMethodName(DotCentreMethod::kGreyCentroid), "grey-centroid");
  EXPECT_STREQ(DotRejectionName(DotRejection::kTouchesBorder), "touches the border");
  EXPECT_STREQ(DotRejectionName(DotRejection::kNotElliptical), "not elliptical");
}

}  // namespace
}  // namespace rtcal::targets
