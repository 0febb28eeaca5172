#include "rtcal/targets/tag_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <apriltag/apriltag.h>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"
#include "rtcal/core/seeded_random.h"

#include "targets/grey_image_cv.h"
#include "targets/tag_family.h"

namespace rtcal::targets {
namespace {

// Signs of corner k's tag-frame coordinates, in tag_detector.h's numbering.
constexpr double kCornerSign[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};

// Debian's libapriltag does not export image_u8_destroy; what it does is free the pixel
// buffer and the struct, both calloc'ed by image_u8_create (apriltag 3.3 common/image_u8.c).
struct BitmapDeleter {
  void operator()(image_u8_t* image) const {
    if (image == nullptr) return;
    std::free(image->buf);
    std::free(image);
  }
};

// One tag prepared for drawing: its bitmap as grey values and its frame.
struct PreparedTag {
  const SceneTag* tag = nullptr;
  std::vector<double> cells;  // total_width², row-major, grey values
  int total_width = 0;
  double cell_m = 0.0;
  double half_total_m = 0.0;
};

class Sampler {
 public:
  Sampler(const TagRenderCamera& camera, double background)
      : camera_(camera),
        background_(background),
        centre_in_world_(camera.cam_from_world.OriginOfBInA()),
        world_from_cam_(camera.cam_from_world.rotation.conjugate()) {}

  // The grey value seen at pixel position (u, v) on `tag`, or the background beside it.
  double Value(const PreparedTag& t, double u, double v) const {
    const Eigen::Vector2d xy = camera_.sensor.ImageFromPixel(Eigen::Vector2d(u, v));
    const camera::RayResult ray = camera_.model.CamFromImage(xy);
    if (!ray.ok()) return background_;
    const Eigen::Vector3d direction = world_from_cam_ * ray.ray_in_cam;
    const Eigen::Vector3d normal = t.tag->axes_in_world.col(2);
    const double denominator = normal.dot(direction);
    if (std::abs(denominator) < 1e-12) return background_;
    const double distance = normal.dot(t.tag->centre_in_world - centre_in_world_) / denominator;
    if (!(distance > 0)) return background_;
    const Eigen::Vector3d local =
        t.tag->axes_in_world.transpose() *
        (centre_in_world_ + distance * direction - t.tag->centre_in_world);
    const double col = std::floor((local.x() + t.half_total_m) / t.cell_m);
    const double row = std::floor((local.y() + t.half_total_m) / t.cell_m);
    if (col < 0 || row < 0 || col >= t.total_width || row >= t.total_width) return background_;
    return t.cells[static_cast<std::size_t>(row) * t.total_width + static_cast<std::size_t>(col)];
  }

  std::optional<Eigen::Vector2d> PixelOf(const Eigen::Vector3d& point_in_world) const {
    const auto xy = camera_.model.ImageFromCam(camera_.cam_from_world * point_in_world);
    if (!xy) return std::nullopt;
    return camera_.sensor.PixelFromImage(*xy);
  }

  const Eigen::Vector3d& camera_centre() const { return centre_in_world_; }

 private:
  const TagRenderCamera& camera_;
  double background_;
  Eigen::Vector3d centre_in_world_;
  Eigen::Quaterniond world_from_cam_;
};

void CheckOptions(const TagRenderOptions& o) {
  const OptionCheck require;
  require(o.supersampling >= 1 && o.supersampling <= 32, "supersampling", "1 … 32",
          o.supersampling);
  require(o.blur_sigma_px >= 0, "blur_sigma_px", ">= 0", o.blur_sigma_px);
  require(o.illumination_gradient >= 0 && o.illumination_gradient < 1, "illumination_gradient",
          "in [0, 1)", o.illumination_gradient);
  require(o.vignetting >= 0 && o.vignetting < 1, "vignetting", "in [0, 1)", o.vignetting);
  require(o.noise_sigma >= 0, "noise_sigma", ">= 0", o.noise_sigma);
  require(o.bit_depth == 0 || o.bit_depth == 8 || o.bit_depth == 16, "bit_depth", "0, 8 or 16",
          o.bit_depth);
}

}  // namespace

Eigen::Vector3d SceneTag::CornerInWorld(int k) const {
  const double h = 0.5 * size_m;
  return centre_in_world + axes_in_world.col(0) * (kCornerSign[k][0] * h) +
         axes_in_world.col(1) * (kCornerSign[k][1] * h);
}

std::vector<SceneTag> TagsOnPlane(int columns, int rows, int first_id, double pitch_m,
                                  double size_m, const Rigid3d& world_from_board) {
  if (columns < 1 || rows < 1) {
    throw InvalidArgumentError("columns, rows", ">= 1", fmt::format("{} × {}", columns, rows));
  }
  if (!(size_m > 0) || !(pitch_m > 0)) {
    throw InvalidArgumentError("size_m, pitch_m", "> 0", fmt::format("{}, {}", size_m, pitch_m));
  }
  std::vector<SceneTag> tags;
  const Eigen::Matrix3d axes = world_from_board.rotation.toRotationMatrix();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      SceneTag tag;
      tag.id = first_id + r * columns + c;
      tag.centre_in_world = world_from_board * Eigen::Vector3d(c * pitch_m, r * pitch_m, 0.0);
      tag.axes_in_world = axes;
      tag.size_m = size_m;
      tags.push_back(tag);
    }
  }
  return tags;
}

std::vector<SceneTag> TagsOnParaboloid(double focal_length_m,
                                       const std::vector<Eigen::Vector2d>& xy_m,
                                       const std::vector<int>& ids, double size_m,
                                       const std::vector<double>& dz_m) {
  if (!(focal_length_m > 0)) {
    throw InvalidArgumentError("focal_length_m", "> 0", fmt::format("{}", focal_length_m));
  }
  if (ids.size() != xy_m.size() || (!dz_m.empty() && dz_m.size() != xy_m.size())) {
    throw InvalidArgumentError("ids, dz_m", "as many as xy_m",
                               fmt::format("{}, {} for {}", ids.size(), dz_m.size(), xy_m.size()));
  }
  std::vector<SceneTag> tags;
  for (std::size_t i = 0; i < xy_m.size(); ++i) {
    const Eigen::Vector2d& p = xy_m[i];
    SceneTag tag;
    tag.id = ids[i];
    tag.size_m = size_m;
    tag.centre_in_world = {p.x(), p.y(),
                           p.squaredNorm() / (4 * focal_length_m) + (dz_m.empty() ? 0.0 : dz_m[i])};
    // Upward normal of z = r²/4f is (−x/2f, −y/2f, 1); the tag's z points into the dish.
    const Eigen::Vector3d z =
        -Eigen::Vector3d(-p.x() / (2 * focal_length_m), -p.y() / (2 * focal_length_m), 1.0)
             .normalized();
    const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - z.x() * z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    tag.axes_in_world << x, y, z;
    tags.push_back(tag);
  }
  return tags;
}

RenderedTags RenderTags(const std::vector<SceneTag>& tags, const TagRenderCamera& camera,
                        const TagRenderOptions& options) {
  CheckOptions(options);
  const internal::FamilyPtr family = internal::CreateFamily(options.family);
  const int width = camera.sensor.width_px();
  const int height = camera.sensor.height_px();
  RenderedTags out;
  out.image = GreyImage(width, height, static_cast<float>(options.background));
  const Sampler sampler(camera, options.background);
  // The S² samples of a pixel on a Fibonacci lattice, not an S × S grid: every sample has its
  // own column and its own row (steps of 1/S²), so that an edge along a pixel row or column is
  // quantised by 1/S² of a pixel, not 1/S (a grid's samples share S columns, and an aligned
  // edge keeps the same phase in every pixel along it, so nothing averages its error out).
  const int n = options.supersampling * options.supersampling;
  std::vector<Eigen::Vector2d> pattern;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < n; ++i) {
    const double y = (i + 0.5) * golden;
    pattern.emplace_back((i + 0.5) / n, y - std::floor(y));
  }

  for (const SceneTag& tag : tags) {
    if (tag.id < 0 || static_cast<std::uint32_t>(tag.id) >= family->ncodes) {
      throw InvalidArgumentError("tag id",
                                 fmt::format("0 … {} ({})", family->ncodes - 1, options.family),
                                 std::to_string(tag.id));
    }
    if (!(tag.size_m > 0))
      throw InvalidArgumentError("tag size_m", "> 0", fmt::format("{}", tag.size_m));
    PreparedTag t;
    t.tag = &tag;
    std::unique_ptr<image_u8_t, BitmapDeleter> bitmap(apriltag_to_image(family.get(), tag.id));
    t.total_width = bitmap->width;
    t.cell_m = tag.size_m / family->width_at_border;
    t.half_total_m = 0.5 * t.total_width * t.cell_m;
    t.cells.resize(static_cast<std::size_t>(t.total_width) * t.total_width);
    for (int r = 0; r < t.total_width; ++r) {
      for (int c = 0; c < t.total_width; ++c) {
        const double level = bitmap->buf[r * bitmap->stride + c] / 255.0;
        t.cells[r * t.total_width + c] = options.black + level * (options.white - options.black);
      }
    }

    TagTruth truth;
    truth.id = tag.id;
    bool all_projected = true;
    for (int k = 0; k < 4; ++k) {
      const auto px = sampler.PixelOf(tag.CornerInWorld(k));
      all_projected &= px.has_value();
      if (px) truth.corners_px[k] = *px;
    }
    if (const auto c = sampler.PixelOf(tag.centre_in_world)) truth.centre_px = *c;
    // The outer square (white border included) decides visibility and the area drawn.
    SceneTag outer = tag;
    outer.size_m = 2 * t.half_total_m;
    Eigen::AlignedBox2d box;  // of the outer corners in the image
    bool outer_projected = true;
    for (int k = 0; k < 4; ++k) {
      const auto px = sampler.PixelOf(outer.CornerInWorld(k));
      if (!px) {
        outer_projected = false;
        break;
      }
      box.extend(*px);
    }
    const bool facing =
        (sampler.camera_centre() - tag.centre_in_world).dot(tag.axes_in_world.col(2)) < 0;
    truth.visible = all_projected && outer_projected && facing && box.min().x() >= 0 &&
                    box.min().y() >= 0 && box.max().x() <= width - 1 && box.max().y() <= height - 1;
    out.tags.push_back(truth);
    if (!outer_projected || !facing) continue;
    // Distortion bends the edges between the corners: a margin round the corners' box.
    constexpr double kMargin = 3.0;
    const int u0 = std::max(0, static_cast<int>(std::floor(box.min().x() - kMargin)));
    const int u1 = std::min(width - 1, static_cast<int>(std::ceil(box.max().x() + kMargin)));
    const int v0 = std::max(0, static_cast<int>(std::floor(box.min().y() - kMargin)));
    const int v1 = std::min(height - 1, static_cast<int>(std::ceil(box.max().y() + kMargin)));
    if (u0 > u1 || v0 > v1) continue;
    // Values at the pixel corners (u ± ½, v ± ½) of the box, shared by neighbouring pixels.
    const int nu = u1 - u0 + 2;
    std::vector<double> lattice(static_cast<std::size_t>(nu) * (v1 - v0 + 2));
    for (int j = 0; j < v1 - v0 + 2; ++j) {
      for (int i = 0; i < nu; ++i) {
        lattice[j * nu + i] = sampler.Value(t, u0 + i - 0.5, v0 + j - 0.5);
      }
    }
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const int i = u - u0, j = v - v0;
        const double a = lattice[j * nu + i], b = lattice[j * nu + i + 1],
                     c = lattice[(j + 1) * nu + i], d = lattice[(j + 1) * nu + i + 1];
        const double centre = sampler.Value(t, u, v);
        double value = centre;
        if (a != centre || b != centre || c != centre || d != centre) {
          double sum = 0;
          for (const Eigen::Vector2d& offset : pattern) {
            sum += sampler.Value(t, u - 0.5 + offset.x(), v - 0.5 + offset.y());
          }
          value = sum / static_cast<double>(pattern.size());
        }
        // Additive over the background, so that neighbouring tags' boxes may overlap.
        out.image.at(u, v) += static_cast<float>(value - options.background);
      }
    }
  }

  DegradeImage(out.image, options);
  return out;
}

void DegradeImage(GreyImage& image, const TagRenderOptions& options) {
  CheckOptions(options);
  const int width = image.width_px;
  const int height = image.height_px;
  cv::Mat mat = internal::AsMat(image);
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(mat, mat, cv::Size(0, 0), options.blur_sigma_px, options.blur_sigma_px,
                     cv::BORDER_REFLECT);
  }
  const double cu = 0.5 * (width - 1), cv_ = 0.5 * (height - 1);
  const double half_diagonal2 = cu * cu + cv_ * cv_;
  SeededRandom random(options.seed);  // the same picture for a seed anywhere
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double value = image.at(u, v);
      if (options.illumination_gradient > 0 || options.vignetting > 0) {
        const double r2 = ((u - cu) * (u - cu) + (v - cv_) * (v - cv_)) / half_diagonal2;
        value *= 1.0 + options.illumination_gradient * (u - cu) / width - options.vignetting * r2;
      }
      if (options.noise_sigma > 0) value += options.noise_sigma * random.Gaussian();
      if (options.bit_depth > 0) {
        const double levels = options.bit_depth == 8 ? 255.0 : 65535.0;
        value = std::round(std::clamp(value, 0.0, 1.0) * levels) / levels;
      }
      image.at(u, v) = static_cast<float>(value);
    }
  }
}

}  // namespace rtcal::targets
