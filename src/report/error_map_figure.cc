// Drawing of the error map. One layout, two back ends: every position, size and label placement is
// decided once in Picture against the abstract Canvas, and the SVG (report's Svg) and PNG (OpenCV)
// canvases only translate primitives, so the two pictures agree.

#include "rtcal/report/error_map_figure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/error.h"
#include "rtcal/image_codecs/image_codecs.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::report {
namespace {

using surface::ErrorMap;
using surface::ErrorMapPoint;

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kDarkGrey{60, 60, 60};
constexpr Rgb kGrey{150, 150, 150};
constexpr Rgb kFlagRed{215, 0, 0};

struct Box {
  double x0, y0, x1, y1;
  bool Overlaps(const Box& other) const {
    return x0 < other.x1 && other.x0 < x1 && y0 < other.y1 && other.y0 < y1;
  }
};

// The boxes already taken by dots and labels, bucketed by a coarse square grid so that placing a
// label costs the boxes near it, not all of them.
class Occupancy {
 public:
  Occupancy(int size_px, double bucket_px)
      : bucket_px_(bucket_px),
        buckets_per_side_(std::max(1, static_cast<int>(std::ceil(size_px / bucket_px)))),
        buckets_(static_cast<std::size_t>(buckets_per_side_) * buckets_per_side_) {}

  void Add(const Box& box) {
    ForBuckets(box, [&box](std::vector<Box>& bucket) {
      bucket.push_back(box);
      return true;
    });
  }

  bool Free(const Box& box) {
    return ForBuckets(box, [&box](std::vector<Box>& bucket) {
      return std::none_of(bucket.begin(), bucket.end(),
                          [&box](const Box& taken) { return taken.Overlaps(box); });
    });
  }

 private:
  // Calls `visit` on every bucket `box` touches while it returns true; false if one returned false.
  template <typename Visit>
  bool ForBuckets(const Box& box, Visit visit) {
    const auto index = [this](double v) {
      return std::clamp(static_cast<int>(std::floor(v / bucket_px_)), 0, buckets_per_side_ - 1);
    };
    for (int j = index(box.y0); j <= index(box.y1); ++j) {
      for (int i = index(box.x0); i <= index(box.x1); ++i) {
        if (!visit(buckets_[static_cast<std::size_t>(j) * buckets_per_side_ + i])) return false;
      }
    }
    return true;
  }

  double bucket_px_;
  int buckets_per_side_;
  std::vector<std::vector<Box>> buckets_;
};

// Text metrics come from OpenCV's Hershey font for both back ends; the SVG stretches its text to
// the same width (textLength), so a label placed clear of others stays clear in either picture.
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
double FontScale(double cap_height_px) {
  static const double cap_at_scale_1 = cv::getTextSize("0", kFont, 1.0, 1, nullptr).height;
  return cap_height_px / cap_at_scale_1;
}
double TextWidth(const std::string& text, double cap_height_px) {
  return cv::getTextSize(text, kFont, FontScale(cap_height_px), 1, nullptr).width;
}

// Primitives in image pixels, y down.
class Canvas {
 public:
  virtual ~Canvas() = default;
  // An RGBA raster with its top-left corner at (x, y), inside the canvas; its pixels of alpha 0
  // leave the background, the others (255: the pictures have no translucent ones) paint it.
  virtual void Image(const cv::Mat& rgba, int x, int y) = 0;
  virtual void Polyline(const std::vector<cv::Point2d>& points, bool closed, Rgb colour,
                        double width, const std::string& svg_attributes) = 0;
  virtual void Circle(cv::Point2d centre, double radius, Rgb colour, double width, bool filled) = 0;
  virtual void FillRect(const Box& box, Rgb colour, double opacity) = 0;
  // `text` starts at `baseline_left`; `halo` draws a white outline for legibility over colour.
  virtual void Text(cv::Point2d baseline_left, const std::string& text, double cap_height_px,
                    Rgb colour, bool bold, bool halo) = 0;

  void Line(cv::Point2d a, cv::Point2d b, Rgb colour, double width) {
    Polyline({a, b}, false, colour, width, "");
  }
};

// ---------------------------------------------------------------------------------------------
// SVG back end.

std::vector<std::uint8_t> EncodePng(const cv::Mat& bgr_or_bgra, const char* what) {
  std::vector<std::uint8_t> png;
  std::string error;
  if (!image_codecs::Encode(".png", bgr_or_bgra, &png, &error)) {
    throw InternalError(
        fmt::format("{}: OpenCV could not encode the picture as PNG: {}", what, error));
  }
  return png;
}

class SvgCanvas : public Canvas {
 public:
  explicit SvgCanvas(int size_px) : svg_(size_px, size_px) {}

  void Image(const cv::Mat& rgba, int x, int y) override {
    cv::Mat bgra;
    cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
    svg_.Png(x, y, rgba.cols, rgba.rows, EncodePng(bgra, "ErrorMapSvg"));
  }

  void Polyline(const std::vector<cv::Point2d>& points, bool closed, Rgb colour, double width,
                const std::string& svg_attributes) override {
    std::vector<std::pair<double, double>> list;
    for (const cv::Point2d& p : points) list.emplace_back(p.x, p.y);
    if (closed && !points.empty()) list.emplace_back(points.front().x, points.front().y);
    Style style = Stroke(colour.Hex(), width);
    style.attributes = svg_attributes.empty() ? std::string("stroke-linecap=\"round\"")
                                              : svg_attributes + " stroke-linecap=\"round\"";
    svg_.Polyline(list, style);
  }

  void Circle(cv::Point2d centre, double radius, Rgb colour, double width, bool filled) override {
    Style style = Stroke(colour.Hex(), width);
    if (filled) style.fill = colour.Hex();
    svg_.Circle(centre.x, centre.y, radius, style);
  }

  void FillRect(const Box& box, Rgb colour, double opacity) override {
    svg_.Rect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0, Fill(colour.Hex(), opacity));
  }

  void Text(cv::Point2d baseline_left, const std::string& text, double cap_height_px, Rgb colour,
            bool bold, bool halo) override {
    // Sans-serif capitals are about 0.72 em high.
    TextStyle style = Font(cap_height_px / 0.72, Anchor::kStart, colour.Hex());
    style.bold = bold;
    style.halo = halo;
    style.length = TextWidth(text, cap_height_px);
    svg_.Text(baseline_left.x, baseline_left.y, text, style);
  }

  std::string Finish() const { return svg_.Finish(); }

 private:
  Svg svg_;
};

// ---------------------------------------------------------------------------------------------
// PNG back end (OpenCV, BGR).

class MatCanvas : public Canvas {
 public:
  explicit MatCanvas(int size_px) : image_(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255)) {}

  void Image(const cv::Mat& rgba, int x, int y) override {
    cv::Mat bgr, alpha;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    cv::extractChannel(rgba, alpha, 3);
    bgr.copyTo(image_(cv::Rect(x, y, rgba.cols, rgba.rows)), alpha);
  }

  void Polyline(const std::vector<cv::Point2d>& points, bool closed, Rgb colour, double width,
                const std::string& /*svg_attributes*/) override {
    std::vector<cv::Point> fixed;
    fixed.reserve(points.size());
    for (const cv::Point2d& p : points) fixed.push_back(Fixed(p));
    cv::polylines(image_, fixed, closed, Bgr(colour), Thickness(width), cv::LINE_AA, kShift);
  }

  void Circle(cv::Point2d centre, double radius, Rgb colour, double width, bool filled) override {
    cv::circle(image_, Fixed(centre), static_cast<int>(std::lround(radius * (1 << kShift))),
               Bgr(colour), filled ? cv::FILLED : Thickness(width), cv::LINE_AA, kShift);
  }

  void FillRect(const Box& box, Rgb colour, double opacity) override {
    const cv::Rect rect =
        cv::Rect(
            cv::Point(static_cast<int>(std::floor(box.x0)), static_cast<int>(std::floor(box.y0))),
            cv::Point(static_cast<int>(std::ceil(box.x1)), static_cast<int>(std::ceil(box.y1)))) &
        cv::Rect(0, 0, image_.cols, image_.rows);
    if (rect.empty()) return;
    cv::Mat roi = image_(rect);
    const cv::Mat fill(roi.size(), roi.type(), Bgr(colour));
    cv::addWeighted(fill, opacity, roi, 1.0 - opacity, 0.0, roi);
  }

  void Text(cv::Point2d baseline_left, const std::string& text, double cap_height_px, Rgb colour,
            bool bold, bool halo) override {
    const double scale = FontScale(cap_height_px);
    const int thickness =
        std::max(1, static_cast<int>(std::lround(cap_height_px / (bold ? 9 : 12))));
    const cv::Point origin(static_cast<int>(std::lround(baseline_left.x)),
                           static_cast<int>(std::lround(baseline_left.y)));
    if (halo) {
      const int halo_width = std::max(2, static_cast<int>(std::lround(cap_height_px / 4)));
      cv::putText(image_, text, origin, kFont, scale, cv::Scalar(255, 255, 255),
                  thickness + halo_width, cv::LINE_AA);
    }
    cv::putText(image_, text, origin, kFont, scale, Bgr(colour), thickness, cv::LINE_AA);
  }

  const cv::Mat& image() const { return image_; }

 private:
  static constexpr int kShift = 4;  // sub-pixel bits of OpenCV's drawing functions
  static cv::Point Fixed(cv::Point2d p) {
    return {static_cast<int>(std::lround(p.x * (1 << kShift))),
            static_cast<int>(std::lround(p.y * (1 << kShift)))};
  }
  static cv::Scalar Bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
  static int Thickness(double width) { return std::max(1, static_cast<int>(std::lround(width))); }

  cv::Mat image_;
};

// ---------------------------------------------------------------------------------------------
// The picture.

class Picture {
 public:
  // Draws `map` on a canvas of `size_px` square (the PNG draws at twice its size and shrinks).
  Picture(const ErrorMap& map, int size_px)
      : map_(map),
        size_(size_px),
        u_(size_ / 1000.0),
        unit_per_metre_(1.0 / MetresPer(map.options.display_unit)),
        unit_(LengthUnitSymbol(map.options.display_unit)),
        radius_m_(map.options.aperture_radius_m),
        extent_m_(radius_m_ * 1.06),
        plot_left_(100 * u_),
        plot_top_(75 * u_),
        plot_side_(750 * u_) {
    const double largest = std::max(std::abs(map.min_deviation_m), std::abs(map.max_deviation_m));
    const double interval = map.options.iso_interval_m;
    colour_limit_m_ = std::max(interval, std::ceil(largest / interval - 1e-9) * interval);
    for (const surface::IsoLevel& level : map.levels) {
      LevelPx& drawn = levels_.emplace_back();
      drawn.level = &level;
      drawn.text = FixedLabel(Display(level.level_m), DecimalsFor(Display(interval)));
      for (const surface::IsoPolyline& line : level.polylines) {
        std::vector<cv::Point2d>& px = drawn.lines_px.emplace_back();
        for (const Eigen::Vector2d& v : line.vertices_m) px.push_back(ToPx(v.x(), v.y()));
      }
    }
  }

  void Draw(Canvas& canvas) {
    DrawField(canvas);
    DrawIsoLines(canvas);
    canvas.Circle(ToPx(0, 0), radius_m_ * PxPerMetre(), kBlack, 2.0 * u_, false);
    DrawAxes(canvas);
    PlacePointLabels();
    PlaceIsoLabels();
    for (const Label& label : iso_labels_) {
      canvas.FillRect(label.box, kWhite, 0.8);
      canvas.Text(label.baseline_left, label.text, kIsoLabelCap * u_, kBlack, false, false);
    }
    DrawPoints(canvas);
    DrawLegend(canvas);
    DrawTitleAndCaption(canvas);
  }

 private:
  static constexpr double kIsoLabelCap = 11;
  static constexpr double kPointLabelCap = 10;
  static constexpr double kTickCap = 12;
  static constexpr std::size_t kMaxLabelledPoints = 500;

  struct Label {
    Box box;
    cv::Point2d baseline_left;
    std::string text;
    Rgb colour;
    bool leader = false;  // a label pushed away from its crowded dot gets a line to it
    cv::Point2d anchor{};
  };

  // An iso-level as drawn: its label and its lines in pixels (parallel to its polylines).
  struct LevelPx {
    const surface::IsoLevel* level = nullptr;
    std::string text;
    std::vector<std::vector<cv::Point2d>> lines_px;
  };

  double PxPerMetre() const { return plot_side_ / (2.0 * extent_m_); }
  cv::Point2d ToPx(double x_m, double y_m) const {
    return {plot_left_ + (x_m + extent_m_) * PxPerMetre(),
            plot_top_ + (extent_m_ - y_m) * PxPerMetre()};
  }
  double Display(double metres) const { return metres * unit_per_metre_; }

  // Bilinear interpolation of the grid at (x, y) metres.
  double GridAt(double x_m, double y_m) const {
    const int n = map_.options.grid_size;
    const double gx = std::clamp((x_m + radius_m_) / map_.grid_spacing_m, 0.0, n - 1.0);
    const double gy = std::clamp((y_m + radius_m_) / map_.grid_spacing_m, 0.0, n - 1.0);
    const int i = std::min(static_cast<int>(gx), n - 2);
    const int j = std::min(static_cast<int>(gy), n - 2);
    const double fx = gx - i, fy = gy - j;
    return (1 - fy) * ((1 - fx) * map_.NodeDeviation(i, j) + fx * map_.NodeDeviation(i + 1, j)) +
           fy * ((1 - fx) * map_.NodeDeviation(i, j + 1) + fx * map_.NodeDeviation(i + 1, j + 1));
  }

  void DrawField(Canvas& canvas) const {
    const int side = static_cast<int>(std::lround(plot_side_));
    cv::Mat rgba(side, side, CV_8UC4, cv::Scalar(0, 0, 0, 0));
    const double metres_per_px = 2.0 * extent_m_ / side;
    for (int r = 0; r < side; ++r) {
      const double y = extent_m_ - (r + 0.5) * metres_per_px;
      for (int c = 0; c < side; ++c) {
        const double x = -extent_m_ + (c + 0.5) * metres_per_px;
        if (x * x + y * y > radius_m_ * radius_m_) continue;
        const Rgb colour = Diverging(GridAt(x, y) / colour_limit_m_);
        rgba.at<cv::Vec4b>(r, c) = cv::Vec4b(colour.r, colour.g, colour.b, 255);
      }
    }
    canvas.Image(rgba, static_cast<int>(std::lround(plot_left_)),
                 static_cast<int>(std::lround(plot_top_)));
  }

  void DrawIsoLines(Canvas& canvas) const {
    for (const LevelPx& drawn : levels_) {
      // The zero line is drawn heavier, as on hand-drawn error maps.
      const bool zero = std::abs(drawn.level->level_m) < 0.5 * map_.options.iso_interval_m;
      const std::string attributes =
          fmt::format("class=\"iso-line\" data-level-{}=\"{}\"", unit_, drawn.text);
      for (std::size_t k = 0; k < drawn.lines_px.size(); ++k) {
        const std::vector<cv::Point2d>& px = drawn.lines_px[k];
        const surface::IsoPolyline& line = drawn.level->polylines[k];
        if (px.size() < 2) continue;
        // The traced lines have a vertex on every cell edge they cross; a quarter pixel of
        // Douglas-Peucker simplification keeps the look and shrinks the SVG several times.
        // approxPolyDP takes single precision, plenty for pixel coordinates.
        std::vector<cv::Point2f> traced(px.begin(), px.end()), simplified;
        cv::approxPolyDP(traced, simplified, 0.25 * u_, line.closed);
        canvas.Polyline(std::vector<cv::Point2d>(simplified.begin(), simplified.end()), line.closed,
                        kDarkGrey, (zero ? 2.0 : 1.0) * u_, attributes);
      }
    }
  }

  void DrawAxes(Canvas& canvas) const {
    const double left = plot_left_, top = plot_top_, right = plot_left_ + plot_side_,
                 bottom = plot_top_ + plot_side_;
    canvas.Polyline({{left, top}, {right, top}, {right, bottom}, {left, bottom}}, true, kGrey,
                    1.0 * u_, "");
    const double range = Display(2.0 * extent_m_);
    const double step = NiceStep(range, 8);
    const int decimals = DecimalsFor(step);
    const double tick = 6 * u_;
    const double e = Display(extent_m_);
    for (double v = std::ceil(-e / step) * step; v <= e + 1e-9 * step; v += step) {
      const std::string text = FixedLabel(v, decimals);
      const double w = TextWidth(text, kTickCap * u_);
      const cv::Point2d bx = ToPx(v / unit_per_metre_, -extent_m_);
      canvas.Line(bx, {bx.x, bx.y + tick}, kDarkGrey, 1.0 * u_);
      canvas.Text({bx.x - w / 2, bx.y + tick + 18 * u_}, text, kTickCap * u_, kBlack, false, false);
      const cv::Point2d ly = ToPx(-extent_m_, v / unit_per_metre_);
      canvas.Line(ly, {ly.x - tick, ly.y}, kDarkGrey, 1.0 * u_);
      canvas.Text({ly.x - tick - 5 * u_ - w, ly.y + kTickCap * u_ / 2}, text, kTickCap * u_, kBlack,
                  false, false);
    }
    const std::string x_title = fmt::format("x [{}]", unit_);
    canvas.Text({left + plot_side_ / 2 - TextWidth(x_title, 13 * u_) / 2, bottom + 52 * u_},
                x_title, 13 * u_, kBlack, false, false);
    canvas.Text({left - 8 * u_, top - 10 * u_}, fmt::format("y [{}]", unit_), 13 * u_, kBlack,
                false, false);
  }

  bool Free(const Box& box) {
    if (box.x0 < 0 || box.y0 < 0 || box.x1 > size_ || box.y1 > size_) return false;
    return occupied_.Free(box);
  }

  void PlacePointLabels() {
    const double dot = 3.0 * u_;
    for (const ErrorMapPoint& p : map_.points) {
      const cv::Point2d c = ToPx(p.x_m, p.y_m);
      occupied_.Add({c.x - dot - 1, c.y - dot - 1, c.x + dot + 1, c.y + dot + 1});
    }
    if (map_.points.size() > kMaxLabelledPoints) return;  // ids would only hide each other
    const double h = kPointLabelCap * u_;
    for (const ErrorMapPoint& p : map_.points) {
      const cv::Point2d c = ToPx(p.x_m, p.y_m);
      const double w = TextWidth(p.id, h);
      // Eight directions round the dot, near first, then further out.
      bool placed = false;
      Label fallback{};
      for (const double gap : {3.0 * u_, 9.0 * u_, 16.0 * u_, 25.0 * u_, 36.0 * u_}) {
        const double d = dot + gap;
        const std::array<cv::Point2d, 8> corners{{{c.x + d, c.y + h / 2},
                                                  {c.x + d * 0.7, c.y - d * 0.7},
                                                  {c.x - w / 2, c.y - d},
                                                  {c.x - d * 0.7 - w, c.y - d * 0.7},
                                                  {c.x - d - w, c.y + h / 2},
                                                  {c.x - d * 0.7 - w, c.y + d * 0.7 + h},
                                                  {c.x - w / 2, c.y + d + h},
                                                  {c.x + d * 0.7, c.y + d * 0.7 + h}}};
        for (const cv::Point2d& baseline : corners) {
          const Box box{baseline.x - 1, baseline.y - h - 1, baseline.x + w + 1, baseline.y + 2};
          const Label label{box, baseline, p.id, p.flagged ? kFlagRed : kBlack, gap > 10 * u_, c};
          if (fallback.text.empty()) fallback = label;
          if (Free(box)) {
            point_labels_.push_back(label);
            occupied_.Add(box);
            placed = true;
            break;
          }
        }
        if (placed) break;
      }
      if (!placed) point_labels_.push_back(fallback);  // crowded: better overlapping than lost
    }
  }

  void PlaceIsoLabels() {
    const double h = kIsoLabelCap * u_;
    const double rim_px = radius_m_ * PxPerMetre();
    const cv::Point2d centre = ToPx(0, 0);
    const auto inside_rim = [&](const Box& b) {
      for (const cv::Point2d& q : {cv::Point2d(b.x0, b.y0), cv::Point2d(b.x1, b.y0),
                                   cv::Point2d(b.x0, b.y1), cv::Point2d(b.x1, b.y1)}) {
        if (std::hypot(q.x - centre.x, q.y - centre.y) > rim_px - 2 * u_) return false;
      }
      return true;
    };
    for (const LevelPx& drawn : levels_) {
      const std::string& text = drawn.text;
      const double w = TextWidth(text, h);
      for (const std::vector<cv::Point2d>& px : drawn.lines_px) {
        std::vector<double> along{0.0};
        for (std::size_t k = 1; k < px.size(); ++k) {
          along.push_back(along.back() + std::hypot(px[k].x - px[k - 1].x, px[k].y - px[k - 1].y));
        }
        const double length = along.back();
        if (length < 3.0 * w) continue;
        const int count = std::clamp(static_cast<int>(length / (450 * u_)), 1, 4);
        for (int n = 0; n < count; ++n) {
          for (const double shift : {0.0, 0.08, -0.08, 0.16, -0.16, 0.24, -0.24}) {
            const double s = std::clamp((n + 0.5) / count + shift / count, 0.02, 0.98) * length;
            const std::size_t k = static_cast<std::size_t>(
                std::upper_bound(along.begin(), along.end(), s) - along.begin());
            const std::size_t a = std::clamp<std::size_t>(k, 1, px.size() - 1) - 1;
            const double segment = along[a + 1] - along[a];
            const double f = segment > 0 ? (s - along[a]) / segment : 0.0;
            const cv::Point2d at = px[a] + f * (px[a + 1] - px[a]);
            const Box box{at.x - w / 2 - 2 * u_, at.y - h / 2 - 3 * u_, at.x + w / 2 + 2 * u_,
                          at.y + h / 2 + 3 * u_};
            if (!inside_rim(box) || !Free(box)) continue;
            iso_labels_.push_back({box, {at.x - w / 2, at.y + h / 2}, text, kBlack});
            occupied_.Add(box);
            break;
          }
        }
      }
    }
  }

  void DrawPoints(Canvas& canvas) const {
    const double dot = 3.0 * u_;
    for (const ErrorMapPoint& p : map_.points) {
      const cv::Point2d c = ToPx(p.x_m, p.y_m);
      if (p.flagged) {
        const double a = 5.0 * u_;
        for (const auto& [colour, width] :
             {std::pair{kWhite, 4.0 * u_}, std::pair{kFlagRed, 2.0 * u_}}) {
          canvas.Line({c.x - a, c.y - a}, {c.x + a, c.y + a}, colour, width);
          canvas.Line({c.x - a, c.y + a}, {c.x + a, c.y - a}, colour, width);
        }
      } else {
        canvas.Circle(c, dot, kBlack, 1.0, true);
      }
    }
    for (const Label& label : point_labels_) {
      if (label.leader) {
        const cv::Point2d near(std::clamp(label.anchor.x, label.box.x0, label.box.x1),
                               std::clamp(label.anchor.y, label.box.y0, label.box.y1));
        const cv::Point2d d = near - label.anchor;
        const double length = std::hypot(d.x, d.y);
        if (length > dot) canvas.Line(label.anchor + d * (dot / length), near, kDarkGrey, 0.8 * u_);
      }
      canvas.Text(label.baseline_left, label.text, kPointLabelCap * u_, label.colour, false, true);
    }
  }

  void DrawLegend(Canvas& canvas) const {
    const double x0 = plot_left_ + plot_side_ + 45 * u_;
    const double width = 22 * u_;
    const double top = plot_top_ + 50 * u_;
    const double height = plot_side_ - 100 * u_;
    const int rows = std::max(2, static_cast<int>(std::lround(height)));
    cv::Mat bar(rows, std::max(1, static_cast<int>(std::lround(width))), CV_8UC4);
    for (int r = 0; r < rows; ++r) {
      const Rgb c = Diverging(1.0 - 2.0 * (r + 0.5) / rows);
      bar.row(r).setTo(cv::Scalar(c.r, c.g, c.b, 255));
    }
    canvas.Image(bar, static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(top)));
    canvas.Polyline({{x0, top}, {x0 + width, top}, {x0 + width, top + height}, {x0, top + height}},
                    true, kDarkGrey, 1.0 * u_, "");
    const auto y_of = [&](double value_m) {
      return top + (colour_limit_m_ - value_m) / (2.0 * colour_limit_m_) * height;
    };
    // Ticks at the iso-levels when few enough, else at a multiple of the interval.
    const double interval = map_.options.iso_interval_m;
    const double levels = 2.0 * colour_limit_m_ / interval;
    const double stride = levels <= 12 ? 1.0 : NiceStep(levels, 10);  // in intervals
    const double step_m = stride * interval;
    const int decimals = DecimalsFor(Display(step_m));
    for (double k = -std::floor(colour_limit_m_ / step_m + 1e-9);
         k * step_m <= colour_limit_m_ * (1 + 1e-9); k += 1.0) {
      const double y = y_of(k * step_m);
      canvas.Line({x0, y}, {x0 + width + 5 * u_, y}, kDarkGrey, 1.0 * u_);
      canvas.Text({x0 + width + 9 * u_, y + kTickCap * u_ / 2},
                  FixedLabel(Display(k * step_m), decimals), kTickCap * u_, kBlack, false, false);
    }
    canvas.Text({x0 - 10 * u_, top - 36 * u_}, "deviation", 13 * u_, kBlack, false, false);
    canvas.Text({x0 - 10 * u_, top - 17 * u_}, fmt::format("[{}]", unit_), 13 * u_, kBlack, false,
                false);
  }

  // `text` centred on the image at `baseline`, shrunk where it is wider than the image's margins
  // leave room for.
  void CentredText(Canvas& canvas, const std::string& text, double cap, double baseline, Rgb colour,
                   bool bold) const {
    const double room = size_ - 40 * u_;
    const double w = TextWidth(text, cap);
    if (w > room) cap *= room / w;
    canvas.Text({size_ / 2.0 - TextWidth(text, cap) / 2, baseline}, text, cap, colour, bold, false);
  }

  void DrawTitleAndCaption(Canvas& canvas) const {
    const std::string& title = map_.options.title;
    const std::size_t colon = title.find(": ");
    // A title too long for one line goes on two, after its colon ("dish: what is mapped").
    std::vector<std::string> lines{title};
    if (TextWidth(title, 20 * u_) > size_ - 40 * u_ && colon != std::string::npos) {
      lines = {title.substr(0, colon + 1), title.substr(colon + 2)};
    }
    for (std::size_t k = 0; k < lines.size() && !title.empty(); ++k) {
      // What is still too long shrinks to fit.
      CentredText(canvas, lines[k], lines.size() == 1 ? 20 * u_ : 16 * u_,
                  lines.size() == 1 ? 38 * u_ : (k == 0 ? 24 * u_ : 46 * u_), kBlack, true);
    }
    const auto flagged = std::count_if(map_.points.begin(), map_.points.end(),
                                       [](const ErrorMapPoint& p) { return p.flagged; });
    std::string caption = fmt::format("iso-error lines every {} {}; {} points",
                                      FixedLabel(Display(map_.options.iso_interval_m),
                                                 DecimalsFor(Display(map_.options.iso_interval_m))),
                                      unit_, map_.points.size());
    if (map_.requested_iso_interval_m) {
      caption += fmt::format(" (the {} {} asked for would draw more than {} lines)",
                             FixedLabel(Display(*map_.requested_iso_interval_m),
                                        DecimalsFor(Display(*map_.requested_iso_interval_m))),
                             unit_, surface::kMaxIsoLines);
    }
    if (flagged > 0) caption += fmt::format(", {} flagged (red x, not interpolated)", flagged);
    if (map_.points.size() > kMaxLabelledPoints) caption += " (too many to print ids)";
    caption += fmt::format(
        "; rim radius {} {}",
        FixedLabel(Display(radius_m_), DecimalsFor(Display(radius_m_)) > 1 ? 1 : 0), unit_);
    CentredText(canvas, caption, 12 * u_, plot_top_ + plot_side_ + 100 * u_, kDarkGrey, false);
  }

  const ErrorMap& map_;
  const int size_;
  const double u_;  // pixels per thousandth of the image size: every size scales with the image
  const double unit_per_metre_;
  const std::string unit_;
  const double radius_m_;
  const double extent_m_;  // half-width of the plotted square, metres
  const double plot_left_, plot_top_, plot_side_;
  double colour_limit_m_ = 0.0;  // |deviation| drawn at full colour, a multiple of the interval
  Occupancy occupied_{size_, 40.0 * u_};
  std::vector<LevelPx> levels_;
  std::vector<Label> point_labels_;
  std::vector<Label> iso_labels_;
};

// A hand-made or modified ErrorMap must still be drawable without reading out of bounds.
void CheckDrawable(const ErrorMap& map) {
  const surface::ErrorMapOptions& o = map.options;
  const std::size_t nodes = static_cast<std::size_t>(std::max(o.grid_size, 0)) *
                            static_cast<std::size_t>(std::max(o.grid_size, 0));
  if (o.grid_size < 2 || map.grid_deviation_m.size() != nodes || map.grid_inside.size() != nodes) {
    throw InvalidArgumentError(
        "ErrorMap::grid_deviation_m",
        fmt::format("grid_size² = {} values with grid_size >= 2 (grid_size {})", nodes,
                    o.grid_size),
        fmt::format("{} values", map.grid_deviation_m.size()));
  }
  if (o.image_size_px < 200 || o.image_size_px > 8000) {
    throw InvalidArgumentError("ErrorMap::options.image_size_px", "in [200, 8000] px",
                               fmt::format("{}", o.image_size_px));
  }
  if (!(o.aperture_radius_m > 0.0) || !std::isfinite(o.aperture_radius_m) ||
      !(map.grid_spacing_m > 0.0) || !(o.iso_interval_m > 0.0) ||
      !std::isfinite(o.iso_interval_m) || !std::isfinite(map.min_deviation_m) ||
      !std::isfinite(map.max_deviation_m) || !(MetresPer(o.display_unit) > 0)) {
    throw InvalidArgumentError(
        "ErrorMap",
        "a map from ComputeErrorMap (aperture, spacing and interval > 0, finite deviations)",
        fmt::format("aperture_radius_m {}, grid_spacing_m {}, iso_interval_m {}, deviations "
                    "[{}, {}]",
                    o.aperture_radius_m, map.grid_spacing_m, o.iso_interval_m, map.min_deviation_m,
                    map.max_deviation_m));
  }
}

template <typename Result, typename Body>
Result GuardOpenCv(const char* what, Body body) {
  try {
    return body();
  } catch (const cv::Exception& e) {
    throw InternalError(fmt::format("{}: OpenCV failed: {}", what, e.what()));
  }
}

}  // namespace

std::string ErrorMapSvg(const ErrorMap& map) {
  CheckDrawable(map);
  return GuardOpenCv<std::string>("ErrorMapSvg", [&map]() {
    SvgCanvas canvas(map.options.image_size_px);
    Picture(map, map.options.image_size_px).Draw(canvas);
    return canvas.Finish();
  });
}

std::vector<std::uint8_t> ErrorMapPng(const ErrorMap& map) {
  CheckDrawable(map);
  return GuardOpenCv<std::vector<std::uint8_t>>("ErrorMapPng", [&map]() {
    // OpenCV's anti-aliased polylines darken where their segments overlap, which beads the
    // iso-lines; drawing at twice the size and averaging 2 x 2 blocks gives even lines and text.
    const int size = map.options.image_size_px;
    const int supersampling = size <= 4000 ? 2 : 1;
    MatCanvas canvas(size * supersampling);
    Picture(map, size * supersampling).Draw(canvas);
    cv::Mat image;
    cv::resize(canvas.image(), image, cv::Size(size, size), 0, 0, cv::INTER_AREA);
    return EncodePng(image, "ErrorMapPng");
  });
}

std::vector<OutputFile> ErrorMapPictureFiles(const ErrorMap& map, const std::string& stem) {
  const std::vector<std::uint8_t> png = ErrorMapPng(map);
  return {{stem + ".svg", ErrorMapSvg(map)}, {stem + ".png", std::string(png.begin(), png.end())}};
}

std::vector<OutputFile> ErrorMapFiles(const ErrorMap& map, LengthUnit unit) {
  std::vector<OutputFile> files{{"deviations.csv", DeviationsCsv(map.points, unit)}};
  for (OutputFile& f : ErrorMapPictureFiles(map, "error-map")) files.push_back(std::move(f));
  return files;
}

std::string DeviationsCsv(const std::vector<ErrorMapPoint>& points, LengthUnit unit) {
  const double per_metre = MetresPer(unit);
  if (!(per_metre > 0.0)) {
    throw InvalidArgumentError("unit", "one of the LengthUnit values",
                               fmt::format("{}", static_cast<int>(unit)));
  }
  const std::string u = LengthUnitSymbol(unit);
  io::TableWriter csv({"id", "x_" + u, "y_" + u, "deviation_" + u, "flagged"});
  for (const ErrorMapPoint& p : points) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.deviation_m)) {
      throw InvalidArgumentError(fmt::format("point '{}'", p.id), "finite x, y and deviation",
                                 fmt::format("{}, {}, {}", p.x_m, p.y_m, p.deviation_m));
    }
    csv.Row({p.id, io::TableCell::Digits(p.x_m / per_metre, 9),
             io::TableCell::Digits(p.y_m / per_metre, 9),
             io::TableCell::Digits(p.deviation_m / per_metre, 9), p.flagged ? "true" : "false"});
  }
  return csv.text();
}

}  // namespace rtcal::report
