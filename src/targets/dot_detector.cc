// Retro-reflective dots (dot_detector.h): local background, threshold, connected components,
// rejections, sub-pixel centre and its precision.
//
// What OpenCV does here: the components (cv::connectedComponentsWithStats), the morphology and
// smoothing of the coarse background grid (cv::erode, cv::dilate, cv::blur) and the ellipse fit
// (cv::fitEllipseDirect). What it lacks and is written here: a background that large bright
// blobs do not raise (a median per tile, then an opening over tiles: a box or Gaussian filter of
// the image would be pulled up by the dots themselves, and a full-resolution opening with an
// 80-px window costs seconds on 45 MP), a robust noise level, the grey-weighted centroid above a
// varying background with its error propagation, and sub-pixel edge points along rays (OpenCV's
// edge detectors give whole pixels).

#include "rtcal/targets/dot_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"
#include "rtcal/core/parallel.h"

#include "targets/grey_image_cv.h"

namespace rtcal::targets {
namespace {

// Tiles of the coarse background grid, px. Small enough to follow a ring flash's fall-off
// (hundreds of pixels), large enough for a stable median.
constexpr int kTilePx = 32;
// The centroid's window: the component's box grown by this, px, so that the blurred rim of a
// dot below the threshold counts too.
constexpr int kWindowMarginPx = 2;
// RMS of the sub-pixel edge points' bias with their phase to the pixel grid, px (blur 0.7 px).
constexpr double kEdgeBiasPx = 0.035;
// The ring the dark-rim test looks at, px from the component (Chebyshev), and "farther".
constexpr int kRimInnerPx = 2;
constexpr int kRimOuterPx = 3;
constexpr std::uint8_t kFar = 255;
// Fewest edge points an ellipse is fitted to (five determine one).
constexpr std::size_t kMinEdgePoints = 8;

void CheckOptions(const DotDetectorOptions& o) {
  const OptionCheck require("DotDetectorOptions");
  require(o.min_diameter_px >= 1 && std::isfinite(o.min_diameter_px), "min_diameter_px", ">= 1",
          o.min_diameter_px);
  require(o.max_diameter_px >= o.min_diameter_px && o.max_diameter_px <= 1000, "max_diameter_px",
          ">= min_diameter_px and <= 1000", o.max_diameter_px);
  require(o.min_contrast > 0 && o.min_contrast < 1, "min_contrast", "in (0, 1)", o.min_contrast);
  require(o.min_axis_ratio >= 0 && o.min_axis_ratio <= 1, "min_axis_ratio", "in [0, 1]",
          o.min_axis_ratio);
  require(o.max_ellipse_rms_px > 0 && std::isfinite(o.max_ellipse_rms_px), "max_ellipse_rms_px",
          "> 0", o.max_ellipse_rms_px);
  require(o.saturation_level > 0 && std::isfinite(o.saturation_level), "saturation_level", "> 0",
          o.saturation_level);
  require(o.max_saturated_px >= 1, "max_saturated_px", ">= 1", o.max_saturated_px);
  require(o.border_margin_px >= 0 && o.border_margin_px <= 1000, "border_margin_px", "0 … 1000",
          o.border_margin_px);
  require(o.dark_rim_sigmas >= 0 && std::isfinite(o.dark_rim_sigmas), "dark_rim_sigmas", ">= 0",
          o.dark_rim_sigmas);
  require(o.threshold_noise_factor >= 0 && std::isfinite(o.threshold_noise_factor),
          "threshold_noise_factor", ">= 0", o.threshold_noise_factor);
  require(o.threshold_contrast_fraction > 0 && o.threshold_contrast_fraction <= 1,
          "threshold_contrast_fraction", "in (0, 1]", o.threshold_contrast_fraction);
  require(o.background_window_px >= 0 && o.background_window_px <= 100000, "background_window_px",
          "0 (automatic) … 100000", o.background_window_px);
}

float Finite(float value) { return std::isfinite(value) ? value : 0.0f; }

// The local background: the median of each tile (every other pixel of it), then an opening
// (erosion, dilation) over `radius` tiles so that tiles a dot fills take their neighbours'
// value, then a 3 × 3 mean; bilinear between tile centres.
class Background {
 public:
  Background(const GreyImage& image, int window_px, int threads)
      : tiles_u_((image.width_px + kTilePx - 1) / kTilePx),
        tiles_v_((image.height_px + kTilePx - 1) / kTilePx),
        grid_(tiles_v_, tiles_u_, CV_32F) {
    ParallelFor(threads, static_cast<std::size_t>(tiles_v_),
                [&](int, std::size_t begin, std::size_t end) {
                  std::vector<float> samples;
                  samples.reserve(kTilePx * kTilePx / 4);
                  for (std::size_t tv = begin; tv < end; ++tv) {
                    for (int tu = 0; tu < tiles_u_; ++tu) {
                      grid_.at<float>(static_cast<int>(tv), tu) =
                          TileMedian(image, tu, static_cast<int>(tv), &samples);
                    }
                  }
                });
    const int radius = std::max(1, (window_px / 2 + kTilePx - 1) / kTilePx);
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1));
    cv::erode(grid_, grid_, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::dilate(grid_, grid_, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::blur(grid_, grid_, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    column_tile_.resize(static_cast<std::size_t>(image.width_px));
    column_weight_.resize(static_cast<std::size_t>(image.width_px));
    for (int u = 0; u < image.width_px; ++u) {
      const double fu = std::clamp((u + 0.5) / kTilePx - 0.5, 0.0, tiles_u_ - 1.0);
      column_tile_[u] = std::min(static_cast<int>(fu), tiles_u_ - 1);
      column_weight_[u] = static_cast<float>(fu - column_tile_[u]);
    }
  }

  // At pixel (u, v).
  double At(double u, double v) const {
    double fu = (u + 0.5) / kTilePx - 0.5, fv = (v + 0.5) / kTilePx - 0.5;
    fu = std::clamp(fu, 0.0, tiles_u_ - 1.0);
    fv = std::clamp(fv, 0.0, tiles_v_ - 1.0);
    const int iu = std::min(static_cast<int>(fu), tiles_u_ - 1);
    const int iv = std::min(static_cast<int>(fv), tiles_v_ - 1);
    const int ju = std::min(iu + 1, tiles_u_ - 1), jv = std::min(iv + 1, tiles_v_ - 1);
    const double a = fu - iu, b = fv - iv;
    const auto g = [&](int r, int c) { return static_cast<double>(grid_.at<float>(r, c)); };
    return (1 - b) * ((1 - a) * g(iv, iu) + a * g(iv, ju)) +
           b * ((1 - a) * g(jv, iu) + a * g(jv, ju));
  }

  // Row v of the background at every column, into `row` (sized to the width): the tile rows'
  // blend once per tile column, then the columns' tables (column_tile_, column_weight_).
  void Row(int v, std::vector<float>* row, std::vector<float>* blended) const {
    const double fv = std::clamp((v + 0.5) / kTilePx - 0.5, 0.0, tiles_v_ - 1.0);
    const int iv = std::min(static_cast<int>(fv), tiles_v_ - 1);
    const int jv = std::min(iv + 1, tiles_v_ - 1);
    const float b = static_cast<float>(fv - iv);
    const float* r0 = grid_.ptr<float>(iv);
    const float* r1 = grid_.ptr<float>(jv);
    blended->resize(static_cast<std::size_t>(tiles_u_) + 1);
    for (int t = 0; t < tiles_u_; ++t) (*blended)[t] = r0[t] + b * (r1[t] - r0[t]);
    (*blended)[tiles_u_] = (*blended)[tiles_u_ - 1];
    const float* g = blended->data();
    const int width = static_cast<int>(row->size());
    for (int u = 0; u < width; ++u) {
      const int t = column_tile_[u];
      (*row)[u] = g[t] + column_weight_[u] * (g[t + 1] - g[t]);
    }
  }

 private:
  static float TileMedian(const GreyImage& image, int tu, int tv, std::vector<float>* samples) {
    samples->clear();
    const int u0 = tu * kTilePx, v0 = tv * kTilePx;
    const int u1 = std::min(image.width_px, u0 + kTilePx);
    const int v1 = std::min(image.height_px, v0 + kTilePx);
    const int step = (u1 - u0) * (v1 - v0) >= 64 ? 2 : 1;
    for (int v = v0; v < v1; v += step) {
      for (int u = u0; u < u1; u += step) samples->push_back(Finite(image.at(u, v)));
    }
    auto middle = samples->begin() + static_cast<std::ptrdiff_t>(samples->size() / 2);
    std::nth_element(samples->begin(), middle, samples->end());
    return *middle;
  }

  int tiles_u_, tiles_v_;
  cv::Mat grid_;
  std::vector<int> column_tile_;  // per column: the tile left of it, and the weight of the next
  std::vector<float> column_weight_;
};

// The noise level: horizontal neighbours' differences d (of every few rows) have variance 2σ²
// for white noise; σ from their median absolute value (robust to edges), then refined as the
// RMS of the differences within 3.5 of those σ (the median of 8-bit differences is a whole
// level, too coarse at 1 % noise), corrected for the truncation.
double EstimateNoise(const GreyImage& image) {
  if (image.width_px < 2) return 0.0;
  const std::size_t target = 1 << 20;
  const std::size_t per_row = static_cast<std::size_t>(image.width_px - 1);
  const int row_step = static_cast<int>(
      std::max<std::size_t>(1, per_row * static_cast<std::size_t>(image.height_px) / target));
  std::vector<float> d;
  d.reserve(std::min(target + per_row, per_row * static_cast<std::size_t>(image.height_px)));
  for (int v = 0; v < image.height_px; v += row_step) {
    const float* row = &image.values[static_cast<std::size_t>(v) * image.width_px];
    for (int u = 0; u + 1 < image.width_px; ++u) d.push_back(Finite(row[u + 1]) - Finite(row[u]));
  }
  if (d.empty()) return 0.0;
  std::vector<float> magnitude(d.size());
  std::transform(d.begin(), d.end(), magnitude.begin(), [](float x) { return std::abs(x); });
  auto middle = magnitude.begin() + static_cast<std::ptrdiff_t>(magnitude.size() / 2);
  std::nth_element(magnitude.begin(), middle, magnitude.end());
  // Whole 16-bit levels at least, so that a noiseless 8-bit picture keeps its ±1-level steps out.
  const double cap = std::max(3.5 * 1.4826 * *middle, 0.5 / 65535.0);
  double sum = 0.0;
  std::size_t n = 0;
  for (float x : d) {
    if (std::abs(x) <= cap) {
      sum += static_cast<double>(x) * x;
      ++n;
    }
  }
  if (n == 0) return 0.0;
  // The variance of a unit normal truncated at ±3.5 is 0.9965.
  return std::sqrt(sum / static_cast<double>(n) / 0.9965 / 2.0);
}

struct Ellipse {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double semi_major = 0.0, semi_minor = 0.0, angle = 0.0;
  double rms = 0.0;  // of the edge points' distances from it, px
  int points = 0;
};

// The outcome of one blob: a dot or a reason.
struct BlobResult {
  bool accepted = false;
  DotObservation dot;
  RejectedBlob rejected;
  std::int64_t first_pixel = 0;  // index of its top-left pixel in raster order
};

// A box of pixels, inclusive.
struct Window {
  int u0, v0, u1, v1;
};

// Scratch space of one thread, reused from blob to blob.
struct Scratch {
  std::vector<float> magnitude, gx, gy;
  std::vector<std::uint8_t> distance, along;
  std::vector<double> residual;
  std::vector<cv::Point2f> edge;
};

class BlobMeasurer {
 public:
  BlobMeasurer(const GreyImage& image, const cv::Mat& labels, const Background& background,
               double noise, const DotDetectorOptions& options)
      : image_(image), labels_(labels), background_(background), noise_(noise), o_(options) {}

  BlobResult Measure(int label, const int* stats, Scratch* scratch) const {
    BlobResult out;
    const int left = stats[cv::CC_STAT_LEFT], top = stats[cv::CC_STAT_TOP];
    const int w = stats[cv::CC_STAT_WIDTH], h = stats[cv::CC_STAT_HEIGHT];
    const int area = stats[cv::CC_STAT_AREA];
    const int* top_row = labels_.ptr<int>(top);
    int first = left;
    while (first < left + w - 1 && top_row[first] != label) ++first;
    out.first_pixel = static_cast<std::int64_t>(top) * image_.width_px + first;
    out.rejected.centre_px = {left + 0.5 * (w - 1), top + 0.5 * (h - 1)};
    const auto reject = [&](DotRejection reason) {
      out.rejected.reason = reason;
      return out;
    };
    const int margin = o_.border_margin_px;
    if (left < margin || top < margin || left + w > image_.width_px - margin ||
        top + h > image_.height_px - margin) {
      return reject(DotRejection::kTouchesBorder);
    }
    // Size first, on the component alone: what cannot be a dot costs no fit.
    const double max_area = 0.25 * M_PI * o_.max_diameter_px * o_.max_diameter_px;
    if (area > 1.5 * max_area + 16 ||
        std::max(w, h) > o_.max_diameter_px + 2 * kWindowMarginPx + 4) {
      return reject(DotRejection::kTooLarge);
    }
    if (area < 0.125 * M_PI * o_.min_diameter_px * o_.min_diameter_px || area < 3) {
      return reject(DotRejection::kTooSmall);
    }

    // The window: the box grown by the margin, inside the image.
    const int u0 = std::max(0, left - kWindowMarginPx), v0 = std::max(0, top - kWindowMarginPx);
    const int u1 = std::min(image_.width_px - 1, left + w - 1 + kWindowMarginPx);
    const int v1 = std::min(image_.height_px - 1, top + h - 1 + kWindowMarginPx);
    // Each pixel's (Chebyshev) distance from the component, over the box grown by the dark
    // rim's reach. The centroid weighs the component's pixels and those within the margin of it
    // (the blurred rim below the threshold), not another component's.
    const Window wide{std::max(0, left - kRimOuterPx), std::max(0, top - kRimOuterPx),
                      std::min(image_.width_px - 1, left + w - 1 + kRimOuterPx),
                      std::min(image_.height_px - 1, top + h - 1 + kRimOuterPx)};
    DistanceMap(label, wide, scratch);
    const std::vector<std::uint8_t>& distance = scratch->distance;
    const int wide_nu = wide.u1 - wide.u0 + 1;
    const auto near = [&](int u, int v) {
      return distance[static_cast<std::size_t>(v - wide.v0) * wide_nu + (u - wide.u0)] <=
             kWindowMarginPx;
    };
    // Grey-weighted centroid above the local background; its error propagated from the noise:
    // σ_u² = σ² Σ (u_i − ū)² / W². The rim's pixels weigh max(0, I − background): a dark
    // neighbour (a strut, a shadow) below the background would otherwise pull the centroid away
    // from itself; noise-only pixels then add a weight of 0.4 σ each, spread round the dot, which
    // moves it by under 1e-3 px.
    double W = 0, Su = 0, Sv = 0, peak = -std::numeric_limits<double>::infinity();
    int saturated = 0;
    for (int v = v0; v <= v1; ++v) {
      const int* lab = labels_.ptr<int>(v);
      for (int u = u0; u <= u1; ++u) {
        if (!near(u, v)) continue;
        const double value = Finite(image_.at(u, v));
        double weight = value - background_.At(u, v);
        if (lab[u] == label) {
          peak = std::max(peak, value);
          saturated += value >= o_.saturation_level;
        } else {
          weight = std::max(0.0, weight);
        }
        W += weight;
        Su += weight * u;
        Sv += weight * v;
      }
    }
    if (!(W > 0)) return reject(DotRejection::kLowContrast);
    const Eigen::Vector2d centroid(Su / W, Sv / W);
    out.rejected.centre_px = centroid;
    const double background = background_.At(centroid.x(), centroid.y());
    if (peak - background < o_.min_contrast) return reject(DotRejection::kLowContrast);
    if (saturated >= o_.max_saturated_px) return reject(DotRejection::kSaturated);
    // Second moments: of the weighed pixels about the centroid (the centroid's error), and of
    // the component's pixels (its size: a uniform ellipse's semi-axis is twice the root of the
    // moment along it; the pixels' own 1/12 px² taken off).
    double Suu = 0, Svv = 0, Muu = 0, Mvv = 0, Muv = 0;
    for (int v = v0; v <= v1; ++v) {
      const int* lab = labels_.ptr<int>(v);
      for (int u = u0; u <= u1; ++u) {
        if (!near(u, v)) continue;
        const double du = u - centroid.x(), dv = v - centroid.y();
        // A rim pixel whose signal is within the noise is clamped about half the time: its
        // weight's variance is that of max(0, n), (1/2 − 1/2π) σ² = 0.34 σ².
        const double share =
            lab[u] == label || Finite(image_.at(u, v)) - background_.At(u, v) > noise_ ? 1.0 : 0.34;
        Suu += share * du * du;
        Svv += share * dv * dv;
        if (lab[u] == label) {
          Muu += du * du;
          Mvv += dv * dv;
          Muv += du * dv;
        }
      }
    }
    const double centroid_sigma = noise_ * std::sqrt(0.5 * (Suu + Svv)) / W;
    if (o_.dark_rim_sigmas > 0 && DarkRim(centroid, wide, distance)) {
      return reject(DotRejection::kNotElliptical);
    }
    const double half_trace = 0.5 * (Muu + Mvv) / area;
    const double spread = std::hypot(0.5 * (Muu - Mvv) / area, Muv / area);
    const double moment_diameter = 4.0 * std::sqrt(std::max(0.0, half_trace + spread - 1.0 / 12));
    if (moment_diameter < o_.min_diameter_px) return reject(DotRejection::kTooSmall);

    const std::optional<Ellipse> ellipse = FitEdges(label, centroid, u0, v0, u1, v1, scratch);
    // Too few edge points: a rim of under 8 px, too small to measure.
    if (!ellipse && scratch->edge.size() < kMinEdgePoints) return reject(DotRejection::kTooSmall);
    if (!ellipse) return reject(DotRejection::kNotElliptical);
    if (2 * ellipse->semi_major > o_.max_diameter_px) return reject(DotRejection::kTooLarge);
    if (2 * ellipse->semi_major < o_.min_diameter_px) return reject(DotRejection::kTooSmall);
    if (ellipse->rms > o_.max_ellipse_rms_px ||
        ellipse->semi_minor < o_.min_axis_ratio * ellipse->semi_major ||
        (ellipse->centre - centroid).norm() > 0.25 * ellipse->semi_minor + 0.2) {
      return reject(DotRejection::kNotElliptical);
    }

    DotObservation dot;
    dot.semi_major_px = ellipse->semi_major;
    dot.semi_minor_px = ellipse->semi_minor;
    dot.angle_rad = ellipse->angle;
    dot.background = background;
    dot.peak = peak;
    dot.area_px = area;
    dot.ellipse_rms_px = ellipse->rms;
    dot.edge_points = ellipse->points;
    if (o_.method == DotCentreMethod::kGreyCentroid) {
      dot.centre_px = centroid;
      dot.sigma_px = centroid_sigma;
    } else {
      dot.centre_px = ellipse->centre;
      // A conic's centre from N points with independent radial errors of RMS r: σ² ≈ 2 r² / N
      // per coordinate (as for a circle), the RMS taken over N − 5 degrees of freedom. Part of
      // the residual is the edge points' own bias with the pixel phase (about kEdgeBiasPx RMS,
      // measured on noiseless renderings), which alternates round the rim and largely cancels
      // in the centre: it is taken off the residual, down to half of it at most.
      const int n = ellipse->points;
      const double r2 = ellipse->rms * ellipse->rms;
      const double random2 = std::max(r2 - kEdgeBiasPx * kEdgeBiasPx, 0.25 * r2);
      dot.sigma_px = std::sqrt(2.0 * random2 / (n - 5));
    }
    if (!dot.centre_px.allFinite() || !std::isfinite(dot.sigma_px)) {
      return reject(DotRejection::kNotElliptical);
    }
    out.accepted = true;
    out.dot = dot;
    return out;
  }

 private:
  // Whether the ring kRimInnerPx … kRimOuterPx outside the component is darker than the
  // background in a quarter arc round the centroid (DotDetectorOptions::dark_rim_sigmas). Not
  // the pixels next to it: the dot's own blurred rim lifts them by up to a tenth of its contrast,
  // more than a dark strut lowers them.
  bool DarkRim(const Eigen::Vector2d& centroid, const Window& wide,
               const std::vector<std::uint8_t>& distance) const {
    constexpr int kSectors = 8;
    std::array<double, kSectors> sum{};
    std::array<int, kSectors> count{};
    const int nu = wide.u1 - wide.u0 + 1;
    for (int v = wide.v0; v <= wide.v1; ++v) {
      for (int u = wide.u0; u <= wide.u1; ++u) {
        const int d = distance[static_cast<std::size_t>(v - wide.v0) * nu + (u - wide.u0)];
        if (d < kRimInnerPx || d > kRimOuterPx) continue;
        const double angle = std::atan2(v - centroid.y(), u - centroid.x());
        const int sector =
            std::clamp(static_cast<int>((angle + M_PI) / (2 * M_PI) * kSectors), 0, kSectors - 1);
        sum[sector] += Finite(image_.at(u, v)) - background_.At(u, v);
        ++count[sector];
      }
    }
    // Quarter arcs (two neighbouring sectors): an occluding edge darkens at least that much of
    // the rim, and twice the pixels halve the noise's reach.
    for (int k = 0; k < kSectors; ++k) {
      const int j = (k + 1) % kSectors;
      const int n = count[k] + count[j];
      if (n < 4) continue;
      const double mean = (sum[k] + sum[j]) / n;
      const double limit =
          std::max(o_.dark_rim_sigmas * noise_ / std::sqrt(double(n)), 0.1 * o_.min_contrast);
      if (mean < -limit) return true;
    }
    return false;
  }

  // scratch->distance over `wide`: each pixel's Chebyshev distance from the nearest pixel of
  // `label`, 0 … kRimOuterPx, or kFar beyond that or for another component's pixel.
  void DistanceMap(int label, const Window& wide, Scratch* scratch) const {
    const int nu = wide.u1 - wide.u0 + 1, nv = wide.v1 - wide.v0 + 1;
    std::vector<std::uint8_t>& distance = scratch->distance;
    std::vector<std::uint8_t>& along = scratch->along;  // the distance along the row alone
    distance.assign(static_cast<std::size_t>(nu) * nv, kFar);
    along.assign(static_cast<std::size_t>(nu) * nv, kFar);
    for (int j = 0; j < nv; ++j) {
      const int* lab = labels_.ptr<int>(wide.v0 + j) + wide.u0;
      std::uint8_t* row = &along[static_cast<std::size_t>(j) * nu];
      for (int i = 0; i < nu; ++i) {
        if (lab[i] != label) continue;
        for (int k = std::max(0, i - kRimOuterPx); k <= std::min(nu - 1, i + kRimOuterPx); ++k) {
          row[k] = std::min<std::uint8_t>(row[k], static_cast<std::uint8_t>(std::abs(k - i)));
        }
      }
    }
    for (int j = 0; j < nv; ++j) {
      const int* lab = labels_.ptr<int>(wide.v0 + j) + wide.u0;
      for (int i = 0; i < nu; ++i) {
        if (lab[i] != label && lab[i] != 0) continue;
        std::uint8_t best = kFar;
        for (int k = std::max(0, j - kRimOuterPx); k <= std::min(nv - 1, j + kRimOuterPx); ++k) {
          const std::uint8_t d = along[static_cast<std::size_t>(k) * nu + i];
          if (d != kFar)
            best = std::min<std::uint8_t>(best, std::max<std::uint8_t>(d, std::abs(k - j)));
        }
        distance[static_cast<std::size_t>(j) * nu + i] = best;
      }
    }
  }

  // Edge points: the maxima of the gradient's magnitude across the rim, to sub-pixel by a
  // parabola through the magnitudes along the gradient's dominant axis (Devernay, "A non-maxima
  // suppression method for edge detection with sub-pixel accuracy", INRIA RR-2724, 1995), about
  // one a pixel of the rim; then the ellipse through them. Rays from the centroid sampled by
  // interpolation were tried first: their steepest points stick to the pixel grid (by up to
  // 0.1 px at 0.6 axis ratio and little blur), which the centre did not average away.
  std::optional<Ellipse> FitEdges(int label, const Eigen::Vector2d& centroid, int u0, int v0,
                                  int u1, int v1, Scratch* scratch) const {
    // Gradients (central differences) where the 3 × 3 neighbourhood is inside the image.
    const int gu0 = std::max(1, u0), gv0 = std::max(1, v0);
    const int gu1 = std::min(image_.width_px - 2, u1), gv1 = std::min(image_.height_px - 2, v1);
    std::vector<cv::Point2f>& edge = scratch->edge;
    edge.clear();
    if (gu1 - gu0 < 2 || gv1 - gv0 < 2) return std::nullopt;
    const int nu = gu1 - gu0 + 1, nv = gv1 - gv0 + 1;
    std::vector<float>& magnitude = scratch->magnitude;
    std::vector<float>& gx = scratch->gx;
    std::vector<float>& gy = scratch->gy;
    const std::size_t n = static_cast<std::size_t>(nu) * nv;
    magnitude.resize(n);
    gx.resize(n);
    gy.resize(n);
    float largest = 0.0f;
    for (int v = gv0; v <= gv1; ++v) {
      for (int u = gu0; u <= gu1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v - gv0) * nu + (u - gu0);
        const float x = 0.5f * (Finite(image_.at(u + 1, v)) - Finite(image_.at(u - 1, v)));
        const float y = 0.5f * (Finite(image_.at(u, v + 1)) - Finite(image_.at(u, v - 1)));
        gx[i] = x;
        gy[i] = y;
        magnitude[i] = std::sqrt(x * x + y * y);
        const int owner = labels_.at<int>(v, u);
        if (owner == label || owner == 0) largest = std::max(largest, magnitude[i]);
      }
    }
    // Gradient noise has σ/√2 a component; its magnitude passes 5 of those once in 3e5 pixels.
    const float floor = std::max(0.3f * largest, static_cast<float>(5.0 * noise_ / std::sqrt(2.0)));
    for (int v = gv0 + 1; v < gv1; ++v) {
      for (int u = gu0 + 1; u < gu1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v - gv0) * nu + (u - gu0);
        const float m = magnitude[i];
        if (!(m > floor)) continue;
        const int owner = labels_.at<int>(v, u);
        if (owner != label && owner != 0) continue;
        // The grey value falls outwards from the dot's centre.
        const double du = u - centroid.x(), dv = v - centroid.y();
        if (gx[i] * du + gy[i] * dv >= 0) continue;
        const bool horizontal = std::abs(gx[i]) >= std::abs(gy[i]);
        const std::size_t step = horizontal ? 1 : static_cast<std::size_t>(nu);
        const float before = magnitude[i - step], after = magnitude[i + step];
        // A maximum along the axis (ties broken to one side so that a plateau gives one point).
        if (!(m > before && m >= after)) continue;
        const float curvature = before - 2 * m + after;
        const double offset = curvature < 0 ? 0.5 * (before - after) / curvature : 0.0;
        const double pu = u + (horizontal ? offset : 0.0), pv = v + (horizontal ? 0.0 : offset);
        edge.emplace_back(static_cast<float>(pu - centroid.x()),
                          static_cast<float>(pv - centroid.y()));
      }
    }
    if (edge.size() < kMinEdgePoints) return std::nullopt;
    std::optional<Ellipse> e = FitEllipse(centroid, edge, &scratch->residual);
    if (!e) return std::nullopt;
    // One round of outlier removal: a noise maximum beside the rim, or a neighbour's edge, is a
    // point or two far off; a shape that is not an ellipse has many, and keeps them.
    const std::vector<double>& residual = scratch->residual;
    const double limit = std::max(3.0 * e->rms, 0.25);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < edge.size(); ++i) kept += std::abs(residual[i]) <= limit;
    if (kept < edge.size() && kept >= 0.9 * edge.size() && kept >= kMinEdgePoints) {
      std::size_t j = 0;
      for (std::size_t i = 0; i < edge.size(); ++i) {
        if (std::abs(residual[i]) <= limit) edge[j++] = edge[i];
      }
      edge.resize(j);
      e = FitEllipse(centroid, edge, &scratch->residual);
    }
    return e;
  }

  // cv::fitEllipseDirect through `edge` (relative to `origin`, so that its floats lose nothing),
  // the points' distances from it (to first order: F / |∇F| of F = x²/a² + y²/b² − 1) and their
  // RMS over the points' degrees of freedom (N − 5).
  static std::optional<Ellipse> FitEllipse(const Eigen::Vector2d& origin,
                                           const std::vector<cv::Point2f>& edge,
                                           std::vector<double>* residual) {
    cv::RotatedRect box;
    try {
      box = cv::fitEllipseDirect(edge);
    } catch (const cv::Exception&) {
      return std::nullopt;
    }
    Ellipse e;
    const double a = 0.5 * box.size.width, b = 0.5 * box.size.height;
    if (!(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    e.centre = origin + Eigen::Vector2d(box.center.x, box.center.y);
    double angle = box.angle * M_PI / 180.0;
    e.semi_major = std::max(a, b);
    e.semi_minor = std::min(a, b);
    if (b > a) angle += 0.5 * M_PI;
    e.angle = std::remainder(angle, M_PI);
    const double ca = std::cos(box.angle * M_PI / 180.0), sa = std::sin(box.angle * M_PI / 180.0);
    residual->resize(edge.size());
    double sum = 0;
    for (std::size_t i = 0; i < edge.size(); ++i) {
      const double dx = edge[i].x - box.center.x, dy = edge[i].y - box.center.y;
      const double x = ca * dx + sa * dy, y = -sa * dx + ca * dy;
      const double f = x * x / (a * a) + y * y / (b * b) - 1.0;
      const double g = 2.0 * std::hypot(x / (a * a), y / (b * b));
      (*residual)[i] = g > 0 ? f / g : 0.0;
      sum += (*residual)[i] * (*residual)[i];
    }
    e.points = static_cast<int>(edge.size());
    e.rms = std::sqrt(sum / std::max(1, e.points - 5));
    if (!e.centre.allFinite() || !std::isfinite(e.rms)) return std::nullopt;
    return e;
  }

  const GreyImage& image_;
  const cv::Mat& labels_;
  const Background& background_;
  double noise_;
  const DotDetectorOptions& o_;
};

}  // namespace

const char* DotCentreMethodName(DotCentreMethod method) noexcept {
  static constexpr const char* kNames[] = {"grey-centroid", "ellipse-fit"};
  return EnumName<DotCentreMethod::kEllipseFit>(kNames, method, "unknown");
}

const char* DotRejectionName(DotRejection reason) noexcept {
  static constexpr const char* kNames[] = {"touches the border", "saturated",    "too small",
                                           "too large",          "low contrast", "not elliptical"};
  return EnumName<DotRejection::kNotElliptical>(kNames, reason, "unknown");
}

DotDetection DetectDots(const GreyImage& image, const DotDetectorOptions& options) {
  CheckOptions(options);
  if (options.method != DotCentreMethod::kGreyCentroid &&
      options.method != DotCentreMethod::kEllipseFit) {
    throw InvalidArgumentError("DotDetectorOptions::method", "grey-centroid or ellipse-fit",
                               std::to_string(static_cast<int>(options.method)));
  }
  if (image.width_px < 0 || image.height_px < 0 ||
      image.values.size() !=
          static_cast<std::size_t>(image.width_px) * static_cast<std::size_t>(image.height_px)) {
    throw InvalidArgumentError("DetectDots image", "width × height values",
                               fmt::format("{} values for {} × {} px", image.values.size(),
                                           image.width_px, image.height_px));
  }
  DotDetection out;
  // Fewer than 2 × 2 pixels hold no blob with a rim, and bilinear sampling needs 2 × 2.
  if (image.width_px < 2 || image.height_px < 2) return out;
  const int threads = ResolveThreads(options.threads);

  const double noise = EstimateNoise(image);
  out.noise_sigma = noise;
  const int window = options.background_window_px > 0
                         ? options.background_window_px
                         : static_cast<int>(std::ceil(options.max_diameter_px)) + 2 * kTilePx;
  const Background background(image, window, threads);
  const float above =
      static_cast<float>(std::max(options.threshold_noise_factor * noise,
                                  options.threshold_contrast_fraction * options.min_contrast));

  cv::Mat mask(image.height_px, image.width_px, CV_8U);
  ParallelFor(threads, static_cast<std::size_t>(image.height_px),
              [&](int, std::size_t begin, std::size_t end) {
                std::vector<float> row(static_cast<std::size_t>(image.width_px)), blended;
                for (std::size_t v = begin; v < end; ++v) {
                  background.Row(static_cast<int>(v), &row, &blended);
                  const float* values = &image.values[v * image.width_px];
                  std::uint8_t* m = mask.ptr<std::uint8_t>(static_cast<int>(v));
                  for (int u = 0; u < image.width_px; ++u) {
                    m[u] = values[u] > row[u] + above ? 255 : 0;  // NaN: not above
                  }
                }
              });
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  mask.release();

  const BlobMeasurer measurer(image, labels, background, noise, options);
  std::vector<BlobResult> results(static_cast<std::size_t>(std::max(0, count - 1)));
  ParallelFor(threads, results.size(), [&](int, std::size_t begin, std::size_t end) {
    Scratch scratch;
    for (std::size_t i = begin; i < end; ++i) {
      const int label = static_cast<int>(i) + 1;
      results[i] = measurer.Measure(label, stats.ptr<int>(label), &scratch);
    }
  });
  std::sort(results.begin(), results.end(),
            [](const BlobResult& a, const BlobResult& b) { return a.first_pixel < b.first_pixel; });
  for (const BlobResult& r : results) {
    if (r.accepted) {
      out.dots.push_back(r.dot);
    } else {
      out.rejected.push_back(r.rejected);
    }
  }
  return out;
}

}  // namespace rtcal::targets
