#include "dish_survey.h"

#include <algorithm>
#include <cmath>

#include "tag_scenes.h"

namespace rtcal::targets::testing {
namespace {

constexpr double kRingSpacingM = 0.23;   // between dot rings, and between dots along a ring
constexpr double kTagClearanceM = 0.32;  // no dot centre nearer a tag's centre (plan)
constexpr double kSensorWidthM = 36e-3, kSensorHeightM = 24e-3;
constexpr double kPrincipalDistanceM = 20e-3;

Eigen::Vector3d OnDish(double f, double x, double y) { return {x, y, (x * x + y * y) / (4 * f)}; }

// The inward (upward) unit normal of z = r²/4f at plan position (x, y).
Eigen::Vector3d InwardNormal(double f, double x, double y) {
  return Eigen::Vector3d(-x / (2 * f), -y / (2 * f), 1.0).normalized();
}

}  // namespace

DishSurvey MakeDishSurvey(const DishSurveyOptions& options) {
  DishSurvey s;
  const double f = s.focal_length_m, rim = 0.5 * s.diameter_m;
  s.sensor =
      camera::DigitalSensor(options.width_px, options.height_px, kSensorWidthM / options.width_px,
                            kSensorHeightM / options.height_px);
  s.model = camera::CollinearityModel(
      {kPrincipalDistanceM, 0.05e-3, -0.03e-3, -20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});

  // Tags: 8, 14 and 18 on rings of 1.6, 3.4 and 5.2 m.
  std::vector<Eigen::Vector2d> tag_xy;
  std::vector<int> ids;
  const int per_ring[3] = {8, 14, 18};
  const double tag_ring_m[3] = {1.6, 3.4, 5.2};
  for (int ring = 0; ring < 3; ++ring) {
    for (int k = 0; k < per_ring[ring]; ++k) {
      const double angle = 2 * M_PI * (k + 0.25 * ring) / per_ring[ring];
      tag_xy.emplace_back(tag_ring_m[ring] * std::cos(angle), tag_ring_m[ring] * std::sin(angle));
      ids.push_back(static_cast<int>(ids.size()));
    }
  }
  s.tags = TagsOnParaboloid(f, tag_xy, ids, options.tag_size_m);

  // Cameras: three rings of 16, rolled through 0°, 90°, 180°, −90° and a few degrees more.
  struct Ring {
    double radius_m, height_m, aim_m;  // aim: how far across the axis the camera looks
  };
  const Ring rings[3] = {{3.0, 14.0, 1.0}, {6.5, 12.5, 2.0}, {9.0, 11.0, 2.5}};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 16; ++k) {
      const double azimuth = 2 * M_PI * (k + 0.33 * r) / 16;
      const Eigen::Vector2d dir(std::cos(azimuth), std::sin(azimuth));
      const Eigen::Vector3d centre(rings[r].radius_m * dir.x(), rings[r].radius_m * dir.y(),
                                   rings[r].height_m);
      const Eigen::Vector3d target(-rings[r].aim_m * dir.x(), -rings[r].aim_m * dir.y(), 1.0);
      const double roll = 0.5 * M_PI * ((k + r) % 4) + 0.05 * ((k % 3) - 1);
      s.cam_from_world.push_back(LookAt(centre, target, Eigen::Vector3d::UnitZ(), roll));
    }
  }

  // Dots on rings, none near a tag; the diameter from the median distance.
  std::vector<Eigen::Vector2d> dot_xy;
  int ring = 0;
  for (double radius = 0.5; radius < rim - 0.15; radius += kRingSpacingM, ++ring) {
    const int n = static_cast<int>(std::round(2 * M_PI * radius / kRingSpacingM));
    for (int k = 0; k < n; ++k) {
      const double angle = 2 * M_PI * k / n + 0.37 * ring;
      const Eigen::Vector2d xy(radius * std::cos(angle), radius * std::sin(angle));
      if (std::none_of(tag_xy.begin(), tag_xy.end(), [&](const Eigen::Vector2d& t) {
            return (t - xy).norm() < kTagClearanceM;
          })) {
        dot_xy.push_back(xy);
      }
    }
  }
  double diameter = options.dot_diameter_m;
  if (!(diameter > 0)) {
    std::vector<double> distances;
    for (const Rigid3d& pose : s.cam_from_world) {
      const Eigen::Vector3d c = pose.OriginOfBInA();
      for (std::size_t i = 0; i < dot_xy.size(); i += 7) {
        distances.push_back((OnDish(f, dot_xy[i].x(), dot_xy[i].y()) - c).norm());
      }
    }
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    const double median = distances[distances.size() / 2];
    diameter = options.dot_image_px * s.sensor.mean_pitch_m() * median / kPrincipalDistanceM;
  }
  for (const Eigen::Vector2d& xy : dot_xy) {
    s.dots.push_back({OnDish(f, xy.x(), xy.y()), InwardNormal(f, xy.x(), xy.y()), diameter});
  }

  // Feed legs: rim to focus.
  for (int k = 0; k < 4; ++k) {
    const double angle = M_PI / 4 + k * M_PI / 2;
    s.struts.push_back(
        {OnDish(f, rim * std::cos(angle), rim * std::sin(angle)), {0.0, 0.0, f}, 0.05});
  }
  return s;
}

DishImage RenderDishImage(const DishSurvey& survey, int index, const DishImageOptions& options) {
  DishImage out;
  out.cam_from_world = survey.cam_from_world.at(static_cast<std::size_t>(index));
  const TagRenderCamera camera{survey.model, survey.sensor, out.cam_from_world};

  TagRenderOptions tags;
  tags.supersampling = options.tag_supersampling;
  tags.black = 0.03;
  tags.background = 0.03;
  tags.white = 0.75;
  tags.bit_depth = 0;
  RenderedTags rendered = RenderTags(survey.tags, camera, tags);
  out.image = std::move(rendered.image);
  out.tags = std::move(rendered.tags);
  // A tag a strut crosses is not one to ask a detector for.
  const Eigen::Vector3d origin = out.cam_from_world.OriginOfBInA();
  for (std::size_t i = 0; i < survey.tags.size(); ++i) {
    const SceneTag& tag = survey.tags[i];
    for (int j = 0; j <= 4 && out.tags[i].visible; ++j) {
      for (int k = 0; k <= 4 && out.tags[i].visible; ++k) {
        const Eigen::Vector3d p = tag.centre_in_world +
                                  tag.axes_in_world.col(0) * (0.625 * tag.size_m * (j / 2.0 - 1)) +
                                  tag.axes_in_world.col(1) * (0.625 * tag.size_m * (k / 2.0 - 1));
        if (StrutsHide(origin, p, survey.struts)) out.tags[i].visible = false;
      }
    }
  }

  // The exposure: the brightest dot in view, seen square on from its distance, reaches 0.85.
  DotRenderOptions dots;
  dots.supersampling = options.dot_supersampling;
  dots.beam_exponent = options.beam_exponent;
  dots.clutter_count = options.clutter_count;
  dots.seed = options.seed + static_cast<std::uint64_t>(index);
  double nearest = std::numeric_limits<double>::infinity();
  for (const SceneDot& d : survey.dots) {
    const Eigen::Vector3d in_cam = out.cam_from_world * d.centre_in_world;
    if (in_cam.z() > 0) nearest = std::min(nearest, in_cam.norm());
  }
  dots.reference_distance_m = std::isfinite(nearest) ? nearest : 10.0;
  dots.dot_brightness = 0.85;
  out.dots = DrawDots(out.image, survey.dots, survey.struts, camera, dots);

  TagRenderOptions degrade;
  degrade.blur_sigma_px = options.blur_sigma_px;
  degrade.noise_sigma = options.noise_sigma;
  degrade.bit_depth = options.bit_depth;
  degrade.seed = options.seed * 1000003 + static_cast<std::uint64_t>(index);
  DegradeImage(out.image, degrade);
  return out;
}

}  // namespace rtcal::targets::testing
