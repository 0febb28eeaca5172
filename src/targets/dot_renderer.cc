// Synthetic photographs of retro-reflective dots (dot_renderer.h), drawn the way the tag renderer
// draws tags (tag_renderer.cc): each sample position of a pixel taken back through the model to
// its ray and intersected with the dot's plane, S² samples of a Fibonacci lattice only where the
// pixel's corners and centre disagree, one box per dot so that thousands of dots cost their own
// pixels only.
//
// Rays: a dot's pixel corners are taken back exactly (`CamFromImage`); inside a pixel the ray is
// bilinear between its four corners. The ideal pinhole's rays are exactly affine in the pixel
// position, so the interpolation's only error is the distortion's curvature over one pixel
// (below 1e-5 px for the tests' cameras). The struts, not measured, are drawn from rays bilinear
// over a coarser grid (kStrutGridPx).

#include "rtcal/targets/dot_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"
#include "rtcal/core/seeded_random.h"
#include "rtcal/targets/dot_detector.h"

namespace rtcal::targets {
namespace {

constexpr int kBoundarySamples = 64;  // of a dot's rim, for its box in the image
constexpr double kBoxMarginPx = 1.5;  // round the rim's box: the rim bulges between its samples
constexpr int kStrutGridPx = 8;       // rays of the strut pass: exact at these nodes
constexpr int kStrutSegments = 64;    // pieces of a strut's axis for its band in the image

void CheckOptions(const DotRenderOptions& o) {
  const OptionCheck require("DotRenderOptions");
  require(o.supersampling >= 1 && o.supersampling <= 32, "supersampling", "1 … 32",
          o.supersampling);
  require(o.dot_brightness >= 0 && std::isfinite(o.dot_brightness), "dot_brightness", ">= 0",
          o.dot_brightness);
  require(o.reference_distance_m > 0 && std::isfinite(o.reference_distance_m),
          "reference_distance_m", "> 0 m", o.reference_distance_m);
  require(o.incidence_exponent >= 0 && std::isfinite(o.incidence_exponent), "incidence_exponent",
          ">= 0", o.incidence_exponent);
  require(o.beam_exponent >= 0 && std::isfinite(o.beam_exponent), "beam_exponent", ">= 0",
          o.beam_exponent);
  require(std::isfinite(o.strut_value), "strut_value", "finite", o.strut_value);
  require(o.clutter_count >= 0 && o.clutter_count <= 1000000, "clutter_count", "0 … 1000000",
          o.clutter_count);
}

// The S² sample offsets in a pixel ([0, 1)², from its top-left corner) on a Fibonacci lattice
// (every sample its own column and row, tag_renderer.cc says why), made point-symmetric about the
// pixel's centre: the second half mirrors the first. The plain lattice's mean row is off the
// centre by −0.004 px at S = 8 and +0.0008 px at S = 32, which moves every edge pixel's coverage,
// and with it a whole dot's centroid, by about that much; the mirrored pattern's mean is exact.
std::vector<Eigen::Vector2d> SamplePattern(int supersampling) {
  const int n = supersampling * supersampling;
  std::vector<Eigen::Vector2d> pattern(static_cast<std::size_t>(n));
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    const double y = (i + 0.5) * golden;
    pattern[i] = {(i + 0.5) / n, y - std::floor(y)};
    pattern[n - 1 - i] = {1.0 - pattern[i].x(), 1.0 - pattern[i].y()};
  }
  if (n % 2 == 1) pattern[n / 2] = {0.5, 0.5};  // the middle sample is its own mirror
  return pattern;
}

// A strut as the ray tests need it.
struct Cylinder {
  Eigen::Vector3d a, axis;  // start, unit axis
  double length = 0.0, radius = 0.0;
  // The smallest ray parameter t > 0 where origin + t·direction enters the (open) cylinder.
  std::optional<double> Hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
    const Eigen::Vector3d w = origin - a;
    const Eigen::Vector3d d_perp = direction - direction.dot(axis) * axis;
    const Eigen::Vector3d w_perp = w - w.dot(axis) * axis;
    const double A = d_perp.squaredNorm();
    if (!(A > 0)) return std::nullopt;
    const double B = 2.0 * w_perp.dot(d_perp);
    const double C = w_perp.squaredNorm() - radius * radius;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return std::nullopt;
    const double root = std::sqrt(disc);
    for (const double t : {(-B - root) / (2 * A), (-B + root) / (2 * A)}) {
      const double s = (w + t * direction).dot(axis);
      if (t > 0 && s >= 0 && s <= length) return t;
    }
    return std::nullopt;
  }
};

// The smallest distance between segment [p0, p1] and segment [q0, q1].
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) return r.norm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

void CheckStruts(const std::vector<SceneStrut>& struts) {
  for (std::size_t i = 0; i < struts.size(); ++i) {
    const SceneStrut& s = struts[i];
    if (!(s.radius_m > 0) || !std::isfinite(s.radius_m) || !s.a.allFinite() || !s.b.allFinite() ||
        !((s.b - s.a).norm() > 0)) {
      throw InvalidArgumentError(
          fmt::format("strut {}", i), "radius_m > 0 and two distinct finite end points",
          fmt::format("radius {} m, length {} m", s.radius_m, (s.b - s.a).norm()));
    }
  }
}

std::vector<Cylinder> Cylinders(const std::vector<SceneStrut>& struts) {
  std::vector<Cylinder> cylinders;
  for (const SceneStrut& s : struts) {
    Cylinder c;
    c.a = s.a;
    c.length = (s.b - s.a).norm();
    c.axis = (s.b - s.a) / c.length;
    c.radius = s.radius_m;
    cylinders.push_back(c);
  }
  return cylinders;
}

class Scene {
 public:
  Scene(const TagRenderCamera& camera, const std::vector<SceneStrut>& struts)
      : camera_(camera),
        origin_(camera.cam_from_world.OriginOfBInA()),
        world_from_cam_(camera.cam_from_world.rotation.conjugate().toRotationMatrix()),
        cylinders_(Cylinders(struts)) {}

  // The world ray of pixel position (u, v), or none where the model has no inverse there.
  std::optional<Eigen::Vector3d> Ray(double u, double v) const {
    const camera::RayResult ray =
        camera_.model.CamFromImage(camera_.sensor.ImageFromPixel(Eigen::Vector2d(u, v)));
    if (!ray.ok()) return std::nullopt;
    return world_from_cam_ * ray.ray_in_cam;
  }

  std::optional<Eigen::Vector2d> PixelOf(const Eigen::Vector3d& point_in_world) const {
    const auto xy = camera_.model.ImageFromCam(camera_.cam_from_world * point_in_world);
    if (!xy) return std::nullopt;
    return camera_.sensor.PixelFromImage(*xy);
  }

  // Whether a strut of `which` hides the ray's point at parameter t.
  bool Hidden(const Eigen::Vector3d& direction, double t, const std::vector<int>& which) const {
    for (const int k : which) {
      const std::optional<double> hit = cylinders_[k].Hit(origin_, direction);
      if (hit && *hit < t) return true;
    }
    return false;
  }

  const Eigen::Vector3d& origin() const { return origin_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }
  const TagRenderCamera& camera() const { return camera_; }

 private:
  const TagRenderCamera& camera_;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d world_from_cam_;
  std::vector<Cylinder> cylinders_;
};

// What a sample of a dot's pixel sees.
enum Sample : int { kOutside = 0, kOnDot = 1, kOnHiddenDot = 2 };

// Draws one dot into `image` and fills its occlusion; `truth` has its centres already.
void DrawDot(GreyImage& image, const Scene& scene, const SceneDot& dot, double value,
             const std::vector<int>& struts, const std::vector<Eigen::Vector2d>& pattern,
             const Eigen::AlignedBox2d& box, DotTruth* truth) {
  const int width = image.width_px, height = image.height_px;
  const int u0 = std::max(0, static_cast<int>(std::floor(box.min().x() - kBoxMarginPx)));
  const int u1 = std::min(width - 1, static_cast<int>(std::ceil(box.max().x() + kBoxMarginPx)));
  const int v0 = std::max(0, static_cast<int>(std::floor(box.min().y() - kBoxMarginPx)));
  const int v1 = std::min(height - 1, static_cast<int>(std::ceil(box.max().y() + kBoxMarginPx)));
  if (u0 > u1 || v0 > v1) return;
  // Exact rays at the pixel corners (u ± ½, v ± ½) of the box, shared by neighbouring pixels.
  const int nu = u1 - u0 + 2, nv = v1 - v0 + 2;
  std::vector<Eigen::Vector3d> corner(static_cast<std::size_t>(nu) * nv);
  std::vector<char> corner_ok(corner.size());
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const std::optional<Eigen::Vector3d> ray = scene.Ray(u0 + i - 0.5, v0 + j - 0.5);
      corner_ok[j * nu + i] = ray.has_value();
      if (ray) corner[j * nu + i] = *ray;
    }
  }
  const Eigen::Vector3d& n = dot.normal_in_world;
  const double plane = n.dot(dot.centre_in_world - scene.origin());
  const double r2 = 0.25 * dot.diameter_m * dot.diameter_m;
  const auto classify = [&](const Eigen::Vector3d& direction) {
    const double denominator = n.dot(direction);
    if (std::abs(denominator) < 1e-15) return kOutside;
    const double t = plane / denominator;
    if (!(t > 0)) return kOutside;
    if ((scene.origin() + t * direction - dot.centre_in_world).squaredNorm() > r2) return kOutside;
    return struts.empty() || !scene.Hidden(direction, t, struts) ? kOnDot : kOnHiddenDot;
  };
  double covered = 0.0, hidden = 0.0;
  std::array<int, 3> counts{};
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const int i = u - u0, j = v - v0;
      const std::size_t c00 = j * nu + i, c10 = c00 + 1, c01 = c00 + nu, c11 = c01 + 1;
      if (!corner_ok[c00] || !corner_ok[c10] || !corner_ok[c01] || !corner_ok[c11]) continue;
      const auto ray_at = [&](double fx, double fy) {
        return ((1 - fy) * ((1 - fx) * corner[c00] + fx * corner[c10]) +
                fy * ((1 - fx) * corner[c01] + fx * corner[c11]))
            .eval();
      };
      const Sample centre = classify(ray_at(0.5, 0.5));
      counts = {0, 0, 0};
      if (classify(corner[c00]) == centre && classify(corner[c10]) == centre &&
          classify(corner[c01]) == centre && classify(corner[c11]) == centre) {
        counts[centre] = static_cast<int>(pattern.size());
      } else {
        for (const Eigen::Vector2d& p : pattern) ++counts[classify(ray_at(p.x(), p.y()))];
      }
      const double on = counts[kOnDot] + counts[kOnHiddenDot];
      if (on == 0) continue;
      const double coverage = on / static_cast<double>(pattern.size());
      covered += coverage;
      hidden += counts[kOnHiddenDot] / static_cast<double>(pattern.size());
      float& pixel = image.at(u, v);
      pixel = static_cast<float>((1 - coverage) * pixel + coverage * value);
    }
  }
  truth->occluded_fraction = covered > 0 ? hidden / covered : 0.0;
}

// Draws the struts over everything: a band round each strut's projected axis, every pixel of it
// tested by rays bilinear over a grid of exact ones, supersampled where its corners disagree.
void DrawStruts(GreyImage& image, const Scene& scene, const std::vector<SceneStrut>& struts,
                const std::vector<Eigen::Vector2d>& pattern, double strut_value) {
  const int width = image.width_px, height = image.height_px;
  std::vector<std::uint8_t> band(static_cast<std::size_t>(width) * height, 0);
  const TagRenderCamera& camera = scene.camera();
  const double pixels_per_m = camera.model.c_m() / camera.sensor.mean_pitch_m();
  bool any = false;
  for (const SceneStrut& strut : struts) {
    std::optional<Eigen::Vector2d> previous;
    double previous_radius = 0;
    for (int k = 0; k <= kStrutSegments; ++k) {
      const Eigen::Vector3d p = strut.a + (strut.b - strut.a) * (k / double(kStrutSegments));
      const double depth = (camera.cam_from_world * p).z();
      std::optional<Eigen::Vector2d> px;
      if (depth > 1e-3) px = scene.PixelOf(p);
      const double radius = px ? strut.radius_m * pixels_per_m / depth + 3.0 : 0.0;
      if (px && previous && px->allFinite() && previous->allFinite()) {
        const double reach = std::max(radius, previous_radius);
        const Eigen::AlignedBox2d piece(px->cwiseMin(*previous), px->cwiseMax(*previous));
        const int u0 = std::max(0, static_cast<int>(std::floor(piece.min().x() - reach)));
        const int u1 = std::min(width - 1, static_cast<int>(std::ceil(piece.max().x() + reach)));
        const int v0 = std::max(0, static_cast<int>(std::floor(piece.min().y() - reach)));
        const int v1 = std::min(height - 1, static_cast<int>(std::ceil(piece.max().y() + reach)));
        const Eigen::Vector2d d = *px - *previous;
        const double length2 = std::max(d.squaredNorm(), 1e-12);
        for (int v = v0; v <= v1; ++v) {
          for (int u = u0; u <= u1; ++u) {
            const Eigen::Vector2d q(u, v);
            const double s = std::clamp((q - *previous).dot(d) / length2, 0.0, 1.0);
            if ((*previous + s * d - q).norm() <= reach) {
              band[static_cast<std::size_t>(v) * width + u] = 1;
              any = true;
            }
          }
        }
      }
      previous = px;
      previous_radius = radius;
    }
  }
  if (!any) return;
  // The ray grid: node (i, j) at pixel position (i·G − ½, j·G − ½).
  const int gu = width / kStrutGridPx + 2, gv = height / kStrutGridPx + 2;
  std::vector<Eigen::Vector3d> grid(static_cast<std::size_t>(gu) * gv);
  std::vector<char> grid_ok(grid.size(), 0);
  for (int j = 0; j < gv; ++j) {
    for (int i = 0; i < gu; ++i) {
      const std::optional<Eigen::Vector3d> ray =
          scene.Ray(i * kStrutGridPx - 0.5, j * kStrutGridPx - 0.5);
      grid_ok[j * gu + i] = ray.has_value();
      if (ray) grid[j * gu + i] = *ray;
    }
  }
  const auto ray_at = [&](double u, double v) -> std::optional<Eigen::Vector3d> {
    const double fu = (u + 0.5) / kStrutGridPx, fv = (v + 0.5) / kStrutGridPx;
    const int i = std::clamp(static_cast<int>(fu), 0, gu - 2);
    const int j = std::clamp(static_cast<int>(fv), 0, gv - 2);
    const double a = fu - i, b = fv - j;
    const std::size_t c = j * gu + i;
    if (!grid_ok[c] || !grid_ok[c + 1] || !grid_ok[c + gu] || !grid_ok[c + gu + 1]) {
      return std::nullopt;
    }
    return ((1 - b) * ((1 - a) * grid[c] + a * grid[c + 1]) +
            b * ((1 - a) * grid[c + gu] + a * grid[c + gu + 1]))
        .eval();
  };
  std::vector<int> all(scene.cylinders().size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  const auto hidden = [&](double u, double v) {
    const std::optional<Eigen::Vector3d> ray = ray_at(u, v);
    return ray && scene.Hidden(*ray, std::numeric_limits<double>::infinity(), all);
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (!band[static_cast<std::size_t>(v) * width + u]) continue;
      const bool centre = hidden(u, v);
      double coverage = centre ? 1.0 : 0.0;
      if (hidden(u - 0.5, v - 0.5) != centre || hidden(u + 0.5, v - 0.5) != centre ||
          hidden(u - 0.5, v + 0.5) != centre || hidden(u + 0.5, v + 0.5) != centre) {
        int count = 0;
        for (const Eigen::Vector2d& p : pattern) count += hidden(u - 0.5 + p.x(), v - 0.5 + p.y());
        coverage = count / static_cast<double>(pattern.size());
      }
      if (coverage == 0) continue;
      float& pixel = image.at(u, v);
      pixel = static_cast<float>((1 - coverage) * pixel + coverage * strut_value);
    }
  }
}

// Bright shapes that are not dots, in pixel space, away from the dots' boxes: a third each of
// streaks (long and thin: not elliptical enough), glints (under 2 px: too small) and large
// blobs (over 100 px: too large).
void DrawClutter(GreyImage& image, const DotRenderOptions& options,
                 const std::vector<Eigen::AlignedBox2d>& keep_clear) {
  SeededRandom random(options.seed);
  const int width = image.width_px, height = image.height_px;
  constexpr int kSamples = 4;  // per axis: clutter is not measured
  for (int k = 0; k < options.clutter_count; ++k) {
    double a = 0, b = 0, value = 0;
    switch (k % 3) {
      case 0:  // streak
        a = 15 + 45 * random.Uniform();
        b = 0.8 + 0.7 * random.Uniform();
        value = 0.4 + 0.5 * random.Uniform();
        break;
      case 1:  // glint
        a = 0.4 + 0.5 * random.Uniform();
        b = a;
        value = 0.7 + 0.3 * random.Uniform();
        break;
      default:  // large blob
        a = 60 + 80 * random.Uniform();
        b = a * (0.7 + 0.3 * random.Uniform());
        value = 0.25 + 0.3 * random.Uniform();
        break;
    }
    const double angle = M_PI * random.Uniform();
    // Up to 20 tries at a place clear of every dot.
    Eigen::Vector2d centre;
    bool placed = false;
    for (int attempt = 0; attempt < 20 && !placed; ++attempt) {
      centre = {random.Uniform() * width, random.Uniform() * height};
      const Eigen::AlignedBox2d mine(centre.array() - (a + 3), centre.array() + (a + 3));
      placed = std::none_of(keep_clear.begin(), keep_clear.end(),
                            [&](const Eigen::AlignedBox2d& box) { return box.intersects(mine); });
    }
    if (!placed) continue;
    const double c = std::cos(angle), s = std::sin(angle);
    const int reach = static_cast<int>(std::ceil(a)) + 1;
    for (int v = std::max(0, static_cast<int>(centre.y()) - reach);
         v <= std::min(height - 1, static_cast<int>(centre.y()) + reach); ++v) {
      for (int u = std::max(0, static_cast<int>(centre.x()) - reach);
           u <= std::min(width - 1, static_cast<int>(centre.x()) + reach); ++u) {
        int inside = 0;
        for (int j = 0; j < kSamples; ++j) {
          for (int i = 0; i < kSamples; ++i) {
            const double du = u - 0.5 + (i + 0.5) / kSamples - centre.x();
            const double dv = v - 0.5 + (j + 0.5) / kSamples - centre.y();
            const double x = c * du + s * dv, y = -s * du + c * dv;
            inside += x * x / (a * a) + y * y / (b * b) <= 1.0;
          }
        }
        if (inside == 0) continue;
        const double coverage = inside / double(kSamples * kSamples);
        float& pixel = image.at(u, v);
        pixel = static_cast<float>((1 - coverage) * pixel + coverage * value);
      }
    }
  }
}

}  // namespace

bool StrutsHide(const Eigen::Vector3d& camera_centre_in_world,
                const Eigen::Vector3d& point_in_world, const std::vector<SceneStrut>& struts) {
  CheckStruts(struts);
  const Eigen::Vector3d direction = point_in_world - camera_centre_in_world;  // t = 1 at the point
  for (const Cylinder& c : Cylinders(struts)) {
    const std::optional<double> hit = c.Hit(camera_centre_in_world, direction);
    if (hit && *hit < 1.0) return true;
  }
  return false;
}

std::vector<DotTruth> DrawDots(GreyImage& image, const std::vector<SceneDot>& dots,
                               const std::vector<SceneStrut>& struts, const TagRenderCamera& camera,
                               const DotRenderOptions& options) {
  CheckOptions(options);
  const int width = camera.sensor.width_px(), height = camera.sensor.height_px();
  if (image.width_px != width || image.height_px != height ||
      image.values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw InvalidArgumentError("DrawDots image",
                               fmt::format("{} × {} px (the sensor)", width, height),
                               fmt::format("{} × {} px", image.width_px, image.height_px));
  }
  for (std::size_t i = 0; i < dots.size(); ++i) {
    const SceneDot& d = dots[i];
    if (!(d.diameter_m > 0) || !std::isfinite(d.diameter_m)) {
      throw InvalidArgumentError(fmt::format("dot {} diameter_m", i), "> 0 m",
                                 fmt::format("{}", d.diameter_m));
    }
    if (!(std::abs(d.normal_in_world.norm() - 1.0) < 1e-6) || !d.centre_in_world.allFinite()) {
      throw InvalidArgumentError(fmt::format("dot {} normal_in_world, centre_in_world", i),
                                 "a unit normal and a finite centre",
                                 fmt::format("normal of length {}", d.normal_in_world.norm()));
    }
  }
  CheckStruts(struts);

  const Scene scene(camera, struts);
  const std::vector<Eigen::Vector2d> pattern = SamplePattern(options.supersampling);
  std::vector<DotTruth> truths(dots.size());
  std::vector<Eigen::AlignedBox2d> boxes;
  for (std::size_t i = 0; i < dots.size(); ++i) {
    const SceneDot& dot = dots[i];
    DotTruth& truth = truths[i];
    const std::optional<Eigen::Vector2d> centre = scene.PixelOf(dot.centre_in_world);
    if (centre) truth.centre_px = *centre;
    truth.ellipse_centre_px = truth.centre_px;
    const Eigen::Vector3d to_camera = scene.origin() - dot.centre_in_world;
    const double distance = to_camera.norm();
    const double cos_incidence = dot.normal_in_world.dot(to_camera) / distance;
    if (!centre || !(cos_incidence > 1e-3)) continue;  // behind, turned away or edge-on
    // The rim's box in the image.
    const Eigen::Vector3d e1 = dot.normal_in_world.unitOrthogonal();
    const Eigen::Vector3d e2 = dot.normal_in_world.cross(e1);
    Eigen::AlignedBox2d box;
    bool projected = true;
    for (int k = 0; k < kBoundarySamples && projected; ++k) {
      const double angle = 2.0 * M_PI * k / kBoundarySamples;
      const std::optional<Eigen::Vector2d> px =
          scene.PixelOf(dot.centre_in_world +
                        0.5 * dot.diameter_m * (std::cos(angle) * e1 + std::sin(angle) * e2));
      projected = px.has_value();
      if (px) box.extend(*px);
    }
    if (!projected) continue;
    if (box.max().x() < -kBoxMarginPx || box.max().y() < -kBoxMarginPx ||
        box.min().x() > width - 1 + kBoxMarginPx || box.min().y() > height - 1 + kBoxMarginPx) {
      continue;  // wholly outside the image
    }
    truth.ellipse_centre_px =
        truth.centre_px + EccentricityOffsetPx(camera.model, camera.sensor, camera.cam_from_world,
                                               dot.centre_in_world, dot.normal_in_world,
                                               dot.diameter_m);
    // The struts that could hide a part of it: those passing within a dot radius plus their own
    // of the segment from the camera to its centre (every ray through the dot stays that close).
    std::vector<int> near;
    for (std::size_t k = 0; k < scene.cylinders().size(); ++k) {
      const SceneStrut& s = struts[k];
      if (SegmentDistance(scene.origin(), dot.centre_in_world, s.a, s.b) <=
          s.radius_m + 0.5 * dot.diameter_m) {
        near.push_back(static_cast<int>(k));
      }
    }
    const double value =
        options.dot_brightness * std::pow(options.reference_distance_m / distance, 2) *
        std::pow(cos_incidence, options.incidence_exponent) *
        std::pow(std::max(0.0, (camera.cam_from_world * dot.centre_in_world).z()) / distance,
                 options.beam_exponent);
    DrawDot(image, scene, dot, value, near, pattern, box, &truth);
    boxes.push_back(box);
    truth.visible = box.min().x() >= 0 && box.min().y() >= 0 && box.max().x() <= width - 1 &&
                    box.max().y() <= height - 1 && truth.occluded_fraction == 0.0;
  }
  if (options.clutter_count > 0) DrawClutter(image, options, boxes);
  if (!struts.empty()) DrawStruts(image, scene, struts, pattern, options.strut_value);
  return truths;
}

}  // namespace rtcal::targets
