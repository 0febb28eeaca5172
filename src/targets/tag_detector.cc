#include "rtcal/targets/tag_detector.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Dense>
#include <apriltag/apriltag.h>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"

#include "targets/grey_image_cv.h"
#include "targets/tag_family.h"

namespace rtcal::targets {
namespace {

// apriltag 3.3 numbers the corners of `apriltag_detection_t::p` starting at the printed
// bottom-left and going round counter-clockwise on the printed tag seen from the front (y down
// on the page); rtcal's corner k (tag_detector.h: 0 top-left, clockwise) is apriltag's
// kApriltagCorner[k]. Found by rendering upright tags (tests/targets: corner order test).
constexpr int kApriltagCorner[4] = {3, 2, 1, 0};

// apriltag's pixel coordinates put pixel i over [i, i + 1] (its centre at i + ½, as its
// decimation rescaling `(p − 0.5)·d + 0.5` shows); rtcal's put the centre at i.
constexpr double kApriltagPixelOffset = 0.5;

// Fixed sigmas of the methods that give no error estimate of their own (their typical accuracy
// on the rendered test images, tests/targets/detection_accuracy_test.cc).
constexpr double kApriltagSigmaPx = 0.1;
constexpr double kCornerSubPixSigmaPx = 0.05;

// The mean edge of one cell of the tag (of `cells_at_border` along the outer black border) in
// the image, px.
double CellPx(const std::array<Eigen::Vector2d, 4>& corners, int cells_at_border) {
  double perimeter = 0;
  for (int k = 0; k < 4; ++k) perimeter += (corners[(k + 1) % 4] - corners[k]).norm();
  return perimeter / 4 / cells_at_border;
}

struct Line {
  Eigen::Vector2d point;      // on the line
  Eigen::Vector2d direction;  // unit
};

std::optional<Eigen::Vector2d> Intersect(const Line& a, const Line& b) {
  Eigen::Matrix2d m;
  m << a.direction, -b.direction;
  if (std::abs(m.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Vector2d t = m.partialPivLu().solve(b.point - a.point);
  return a.point + t[0] * a.direction;
}

// Pixels of the image ↔ pixels of the undistorted image (the same principal distance, principal
// point and sensor, no distortion or affinity), where the images of straight edges are straight.
// Without a camera both are the identity.
class IdealPixels {
 public:
  explicit IdealPixels(const std::optional<DetectorCamera>& camera) : camera_(camera) {
    if (camera_) {
      const auto& p = camera_->model.parameters();
      using Model = camera::CollinearityModel;
      ideal_ = Model::Ideal(p[Model::kC], p[Model::kX0], p[Model::kY0]);
    }
  }
  bool identity() const { return !camera_; }
  // Empty where the model has no ray (outside the region its distortion is valid in).
  std::optional<Eigen::Vector2d> FromPixel(const Eigen::Vector2d& pixel) const {
    if (!camera_) return pixel;
    return Map(camera_->model, ideal_, pixel);
  }
  std::optional<Eigen::Vector2d> ToPixel(const Eigen::Vector2d& ideal_pixel) const {
    if (!camera_) return ideal_pixel;
    return Map(ideal_, camera_->model, ideal_pixel);
  }

 private:
  std::optional<Eigen::Vector2d> Map(const camera::CollinearityModel& from,
                                     const camera::CollinearityModel& to,
                                     const Eigen::Vector2d& pixel) const {
    const camera::RayResult ray = from.CamFromImage(camera_->sensor.ImageFromPixel(pixel));
    if (!ray.ok()) return std::nullopt;
    const auto xy = to.ImageFromCam(ray.ray_in_cam);
    if (!xy) return std::nullopt;
    return camera_->sensor.PixelFromImage(*xy);
  }

  std::optional<DetectorCamera> camera_;
  camera::CollinearityModel ideal_;
};

// An edge line fitted to the gradient centroids across it, with the variances of its offset
// (along the normal at the centroid of the samples) and of its angle.
struct EdgeFit {
  Line line;
  double var_offset = 0.0;  // px²
  double var_angle = 0.0;   // rad²
  double rms_px = 0.0;
  int bins = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // of the bins' edge points: the pivot
};

// Locates one edge from `from` to `to` (initial corners, px). The strip of pixels within
// `half_width` of the current line, away from the corners by `margin`, is cut into bins one
// pixel long; in each bin the gradient component along the edge normal weights the pixels'
// signed distances, whose centroid is the edge there (for a step blurred by any symmetric
// kernel the gradient profile is symmetric about the edge, so its centroid is the edge; signed
// weights keep noise unbiased). A straight line through the bins' centroids is the new edge;
// three rounds re-centre the strip so that its truncation is symmetric too.
std::optional<EdgeFit> FitEdge(const cv::Mat& image, const cv::Mat& gx, const cv::Mat& gy,
                               const IdealPixels& ideal, const Eigen::Vector2d& from,
                               const Eigen::Vector2d& to, double half_width) {
  const double length = (to - from).norm();
  if (!(length > 8.0)) return std::nullopt;
  const double margin = std::max(0.12 * length, half_width + 1.5);
  Line line{from, (to - from) / length};
  EdgeFit fit;
  for (int round = 0; round < 3; ++round) {
    const Eigen::Vector2d t = line.direction;
    const Eigen::Vector2d n(-t.y(), t.x());
    const int bins = static_cast<int>(std::floor(length - 2 * margin));
    if (bins < 4) return std::nullopt;
    std::vector<double> sum_w(bins, 0.0), sum_wd(bins, 0.0);
    double w0 = 0, w1 = 0, w2 = 0, wd0 = 0, wd1 = 0;  // Σw·sʲ, Σw·d·sʲ over every pixel
    const Eigen::Vector2d a = line.point + margin * t;
    const Eigen::Vector2d b = line.point + (margin + bins) * t;
    // The strip's ends in the image itself; across a strip of a few pixels the distortion bends
    // the edge by far less than the `slack` allowed for it.
    const auto a_px = ideal.ToPixel(a);
    const auto b_px = ideal.ToPixel(b);
    if (!a_px || !b_px) return std::nullopt;
    const double slack = ideal.identity() ? 0.0 : 1.0;
    const Eigen::Vector2d t_px = (*b_px - *a_px).normalized();
    const Eigen::Vector2d n_px(-t_px.y(), t_px.x());
    const double reach = half_width + 1.0 + slack;
    const int u0 =
        std::max(1, static_cast<int>(std::floor(std::min(a_px->x(), b_px->x()) - reach)));
    const int u1 = std::min(image.cols - 2,
                            static_cast<int>(std::ceil(std::max(a_px->x(), b_px->x()) + reach)));
    const int v0 =
        std::max(1, static_cast<int>(std::floor(std::min(a_px->y(), b_px->y()) - reach)));
    const int v1 = std::min(image.rows - 2,
                            static_cast<int>(std::ceil(std::max(a_px->y(), b_px->y()) + reach)));
    for (int v = v0; v <= v1; ++v) {
      const float* row_x = gx.ptr<float>(v);
      const float* row_y = gy.ptr<float>(v);
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d pixel(u, v);
        // Mapping only the pixels near the strip keeps the model's iteration off the rest.
        if (std::abs(n_px.dot(pixel - *a_px)) > half_width + 0.5 + slack) continue;
        const auto mapped = ideal.FromPixel(pixel);
        if (!mapped) continue;
        const Eigen::Vector2d& p = *mapped;
        const double d = n.dot(p - line.point);
        if (std::abs(d) > half_width + 0.5) continue;
        const double s = t.dot(p - a);
        if (s < 0 || s >= bins) continue;
        // Each pixel counts with the share of its width inside the strip, not all or nothing:
        // with a hard cut, which pixels fall inside depends on the edge's phase to the pixel
        // grid, and an edge along a row or column (all its pixels in one phase) would be biased
        // by up to 0.2 px. A taper across the whole strip would bias it too (by the sampled
        // profile's asymmetry); this one is flat where the gradient is.
        const double share = std::clamp(half_width + 0.5 - std::abs(d), 0.0, 1.0);
        const double w = (n.x() * row_x[u] + n.y() * row_y[u]) * share;
        const int k = static_cast<int>(s);
        sum_w[k] += w;
        sum_wd[k] += w * d;
        w0 += w;
        w1 += w * s;
        w2 += w * s * s;
        wd0 += w * d;
        wd1 += w * d * s;
      }
    }
    // Polarity: dark inside and light outside or the reverse, whichever the gradient says.
    const double total = std::accumulate(sum_w.begin(), sum_w.end(), 0.0);
    const double sign = total < 0 ? -1.0 : 1.0;
    std::vector<double> ws;
    for (double w : sum_w) ws.push_back(sign * w);
    std::vector<double> sorted = ws;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    if (!(median > 0)) return std::nullopt;
    std::vector<double> s_k, d_k;
    for (int k = 0; k < bins; ++k) {
      if (ws[k] < 0.5 * median) continue;  // a bin the edge barely crosses (or noise)
      s_k.push_back(k + 0.5);
      d_k.push_back(sum_wd[k] / sum_w[k]);
    }
    const int m = static_cast<int>(s_k.size());
    if (m < 4) return std::nullopt;
    // The line d = δ + θ·s from every pixel of the strip at once (weighted least squares with
    // the gradient weights): its pixels sample the edge profile at phases spread over a whole
    // pixel, so the error of sampling a profile at discrete points averages out, which it does
    // not inside one bin (in a bin the centroids err by about 0.06 px on sharp edges).
    const double det = w0 * w2 - w1 * w1;
    if (!(std::abs(det) > 0)) return std::nullopt;
    const double offset = (wd0 * w2 - wd1 * w1) / det;  // δ at s = 0
    const double slope = (w0 * wd1 - w1 * wd0) / det;
    // Standard errors from the bins' scatter about that line: conservative, since the bins'
    // sampling error is part of their scatter but averages out in the line.
    const double s_mean = std::accumulate(s_k.begin(), s_k.end(), 0.0) / m;
    double sss = 0, sr = 0;
    for (int k = 0; k < m; ++k) {
      sss += (s_k[k] - s_mean) * (s_k[k] - s_mean);
      const double r = d_k[k] - offset - slope * s_k[k];
      sr += r * r;
    }
    const double var = sr / std::max(1, m - 2);
    fit.var_offset = var / m;
    fit.var_angle = var / sss;
    fit.rms_px = std::sqrt(sr / m);
    fit.bins = m;
    const Eigen::Vector2d centroid = a + s_mean * t + (offset + slope * s_mean) * n;
    fit.centroid = centroid;
    const Eigen::Vector2d direction = (t + slope * n).normalized();
    // Keep the line's parametrisation from the (moved) start corner.
    line.point = centroid - (margin + s_mean) * direction;
    line.direction = direction;
  }
  fit.line = line;
  return fit;
}

struct Refined {
  std::array<Eigen::Vector2d, 4> corners;
  double sigma_px = 0.0;
  double rms_px = 0.0;
};

// Corners as intersections of the fitted edges, with the edges' variances propagated into each
// corner (by differencing the intersection with respect to each line's offset and angle).
// With a camera the lines are fitted in the undistorted image and their intersections mapped
// back; the covariances stay as they are (the distortion's scale change across one tag is of the
// order of 1e-3).
std::optional<Refined> RefineEdgeLines(const cv::Mat& image, const cv::Mat& gx, const cv::Mat& gy,
                                       const IdealPixels& ideal,
                                       const std::array<Eigen::Vector2d, 4>& corners_px,
                                       int cells_at_border) {
  std::array<Eigen::Vector2d, 4> corners;
  for (int k = 0; k < 4; ++k) {
    const auto mapped = ideal.FromPixel(corners_px[k]);
    if (!mapped) return std::nullopt;
    corners[k] = *mapped;
  }
  const double cell_px = CellPx(corners, cells_at_border);
  std::array<EdgeFit, 4> edges;
  for (int k = 0; k < 4; ++k) {
    // The black border is one cell wide and the white one outside it too: beyond a cell the
    // data bits and the background would bias the centroid, so the strip stays within half a
    // cell — measured across this edge, along its neighbours, which a foreshortened tag shortens.
    const double across_px = std::min((corners[k] - corners[(k + 3) % 4]).norm(),
                                      (corners[(k + 2) % 4] - corners[(k + 1) % 4]).norm()) /
                             cells_at_border;
    const double half_width = std::clamp(0.5 * across_px, 1.5, 5.0);
    const auto fit = FitEdge(image, gx, gy, ideal, corners[k], corners[(k + 1) % 4], half_width);
    if (!fit) return std::nullopt;
    edges[k] = *fit;
  }
  Refined out;
  double sum_var = 0, sum_rms2 = 0;
  for (int k = 0; k < 4; ++k) {
    const EdgeFit& before = edges[(k + 3) % 4];
    const EdgeFit& after = edges[k];
    const auto corner = Intersect(before.line, after.line);
    if (!corner || (*corner - corners[k]).norm() > std::max(2.0, cell_px)) return std::nullopt;
    const auto corner_px = ideal.ToPixel(*corner);
    if (!corner_px) return std::nullopt;
    out.corners[k] = *corner_px;
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    for (const EdgeFit* edge : {&before, &after}) {
      const Eigen::Vector2d t = edge->line.direction;
      const EdgeFit& other = edge == &before ? after : before;
      // A shift of this line along its normal (offset, or the angle times the lever arm from
      // the pivot) slides the corner along the other line by the shift / sin(angle between).
      const double sine =
          std::abs(t.x() * other.line.direction.y() - t.y() * other.line.direction.x());
      const Eigen::Vector2d along_other = other.line.direction / std::max(sine, 1e-3);
      const double lever = t.dot(*corner - edge->centroid);
      covariance += (edge->var_offset + edge->var_angle * lever * lever) * along_other *
                    along_other.transpose();
    }
    sum_var += 0.5 * covariance.trace();
  }
  for (const auto& e : edges) sum_rms2 += e.rms_px * e.rms_px;
  out.sigma_px = std::sqrt(sum_var / 4);
  out.rms_px = std::sqrt(sum_rms2 / 4);
  return out;
}

// The tag's centre: where its diagonals cross (in the undistorted image when the camera is
// known, where they are straight).
std::optional<Eigen::Vector2d> DiagonalsCrossing(const std::array<Eigen::Vector2d, 4>& corners_px,
                                                 const IdealPixels& ideal) {
  std::array<Eigen::Vector2d, 4> c;
  for (int k = 0; k < 4; ++k) {
    const auto mapped = ideal.FromPixel(corners_px[k]);
    if (!mapped) return std::nullopt;
    c[k] = *mapped;
  }
  const auto crossing =
      Intersect({c[0], (c[2] - c[0]).normalized()}, {c[1], (c[3] - c[1]).normalized()});
  if (!crossing) return std::nullopt;
  return ideal.ToPixel(*crossing);
}

}  // namespace

const char* CornerRefinementName(CornerRefinement refinement) noexcept {
  static constexpr const char* kNames[] = {"none", "cornersubpix", "edge_lines"};
  return EnumName<CornerRefinement::kEdgeLines>(kNames, refinement, "?");
}

struct TagDetector::Impl {
  TagDetectorOptions options;
  internal::FamilyPtr family;
  apriltag_detector_t* detector = nullptr;
  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
  }
};

TagDetector::TagDetector(const TagDetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  // The whole numbers among the options print as integers through double too.
  const OptionCheck require;
  require(options.max_bit_errors >= 0 && options.max_bit_errors <= 3, "max_bit_errors", "0 … 3",
          options.max_bit_errors);
  require(options.decimate >= 1.0, "decimate", ">= 1", options.decimate);
  require(options.quad_blur_px >= 0.0, "quad_blur_px", ">= 0", options.quad_blur_px);
  require(options.threads >= 1, "threads", ">= 1", options.threads);
  require(options.min_sigma_px > 0.0, "min_sigma_px", "> 0", options.min_sigma_px);
  impl_->options = options;
  impl_->family = internal::CreateFamily(options.family);
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family.get(), options.max_bit_errors);
  impl_->detector->quad_decimate = static_cast<float>(options.decimate);
  impl_->detector->quad_sigma = static_cast<float>(options.quad_blur_px);
  impl_->detector->nthreads = options.threads;
  impl_->detector->refine_edges = true;
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

const TagDetectorOptions& TagDetector::options() const noexcept { return impl_->options; }

std::vector<TagDetection> TagDetector::Detect(const GreyImage& image) const {
  if (image.empty()) throw InvalidArgumentError("image", "not empty", "an empty image");
  const TagDetectorOptions& options = impl_->options;
  const cv::Mat grey = internal::AsMat(image);
  // apriltag reads 8 bits; a dim or 16-bit image is stretched to its range first so that its
  // thresholds (absolute grey-level differences) see the contrast there is. The refinement
  // works on the floats.
  double lo = 0, hi = 1;
  cv::minMaxLoc(grey, &lo, &hi);
  cv::Mat bytes;
  grey.convertTo(bytes, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0,
                 hi > lo ? -255.0 * lo / (hi - lo) : 0.0);
  image_u8_t u8{bytes.cols, bytes.rows, static_cast<int32_t>(bytes.step[0]), bytes.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &u8);

  cv::Mat gx, gy;
  if (options.refinement == CornerRefinement::kEdgeLines) {
    // Central differences: the gradient at the pixel centre, no smoothing (which would spread
    // it asymmetrically near the tag's other features).
    cv::Mat kernel = (cv::Mat_<float>(1, 3) << -0.5f, 0.0f, 0.5f);
    cv::filter2D(grey, gx, CV_32F, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    cv::filter2D(grey, gy, CV_32F, kernel.t(), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  const int cells_at_border = impl_->family->width_at_border;
  const IdealPixels ideal(options.camera);

  std::vector<TagDetection> detections;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->decision_margin < options.min_decision_margin) continue;
    TagDetection tag;
    tag.id = d->id;
    tag.hamming = d->hamming;
    tag.decision_margin = d->decision_margin;
    for (int k = 0; k < 4; ++k) {
      const double* p = d->p[kApriltagCorner[k]];
      tag.corners_px[k] = Eigen::Vector2d(p[0] - kApriltagPixelOffset, p[1] - kApriltagPixelOffset);
    }
    // A tag the image border cuts (or touches with its white border) has edges that cannot be
    // measured to their ends: apriltag still decodes some, with corners pulled to the border.
    const double cell_px = CellPx(tag.corners_px, cells_at_border);
    const double clearance = std::max(2.0, cell_px);
    const bool inside =
        std::all_of(tag.corners_px.begin(), tag.corners_px.end(), [&](const auto& c) {
          return c.x() >= clearance && c.y() >= clearance &&
                 c.x() <= image.width_px - 1 - clearance &&
                 c.y() <= image.height_px - 1 - clearance;
        });
    if (!inside) continue;
    tag.sigma_px = kApriltagSigmaPx;
    switch (options.refinement) {
      case CornerRefinement::kNone:
        break;
      case CornerRefinement::kCornerSubPix: {
        // The window must stay within the black and white border cells round the corner.
        const int half = std::max(2, static_cast<int>(0.8 * cell_px));
        std::vector<cv::Point2f> points;
        for (const auto& c : tag.corners_px)
          points.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
        cv::cornerSubPix(
            grey, points, cv::Size(half, half), cv::Size(-1, -1),
            cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
        for (int k = 0; k < 4; ++k) tag.corners_px[k] = Eigen::Vector2d(points[k].x, points[k].y);
        tag.sigma_px = kCornerSubPixSigmaPx;
        break;
      }
      case CornerRefinement::kEdgeLines: {
        const auto refined = RefineEdgeLines(grey, gx, gy, ideal, tag.corners_px, cells_at_border);
        if (refined) {
          tag.corners_px = refined->corners;
          tag.sigma_px = refined->sigma_px;
          tag.edge_rms_px = refined->rms_px;
        }
        break;
      }
    }
    tag.sigma_px = std::max(tag.sigma_px, options.min_sigma_px);
    const std::optional<Eigen::Vector2d> centre = DiagonalsCrossing(tag.corners_px, ideal);
    tag.centre_px =
        centre ? *centre
               : Eigen::Vector2d(d->c[0] - kApriltagPixelOffset, d->c[1] - kApriltagPixelOffset);
    tag.centre_sigma_px = std::max(tag.sigma_px / std::sqrt(2.0), options.min_sigma_px);
    detections.push_back(tag);
  }
  apriltag_detections_destroy(found);
  std::stable_sort(detections.begin(), detections.end(),
                   [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return detections;
}

}  // namespace rtcal::targets
