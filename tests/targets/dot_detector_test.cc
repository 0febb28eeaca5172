// DetectDots: constructed images (ellipses drawn in pixel space here) for each rejection reason,
// bit depths and bad input; rendered scenes (dot_renderer.h) for accuracy against the truth.

#include "rtcal/targets/dot_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/targets/tag_renderer.h"

namespace rtcal::targets {
namespace {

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
  for (const DotCentreMethod method :
       {DotCentreMethod::kGreyCentroid, DotCentreMethod::kEllipseFit}) {
    DotDetectorOptions options;
    options.method = method;
    const DotDetection found = DetectDots(image, options);
    EXPECT_TRUE(found.dots.empty());
    EXPECT_EQ(Reasons(found), std::vector<DotRejection>{DotRejection::kNotElliptical});
  }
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
      SCOPED_TRACE(testing::Message()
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

TEST(DetectDots, NamesItsMethodsAndReasons) {
  EXPECT_STREQ(DotCentreMethodName(DotCentreMethod::kEllipseFit), "ellipse-fit");
  EXPECT_STREQ(DotCentreMethodName(DotCentreMethod::kGreyCentroid), "grey-centroid");
  EXPECT_STREQ(DotRejectionName(DotRejection::kTouchesBorder), "touches the border");
  EXPECT_STREQ(DotRejectionName(DotRejection::kNotElliptical), "not elliptical");
}

}  // namespace
}  // namespace rtcal::targets
