#include "dish_scene.h"

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/geometry.h"

namespace rtcal::measure::testing {
namespace {

constexpr double kTagSizeM = 0.15;

Rigid3d LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target, double roll_rad) {
  const Eigen::Matrix3d cam_from_world =
      Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      CamFromWorldLookingAt(centre, target);
  return Rigid3d::FromRotationAndCentre(Eigen::Quaterniond(cam_from_world), centre);
}

std::optional<Eigen::Vector2d> Pixel(const MeasureImage& image, const Rigid3d& pose,
                                     const Eigen::Vector3d& x) {
  const auto in_image = image.model.ImageFromCam(pose * x);
  if (!in_image) return std::nullopt;
  const Eigen::Vector2d px = image.sensor.PixelFromImage(*in_image);
  if (px.x() < 3 || px.y() < 3 || px.x() > image.sensor.width_px() - 4 ||
      px.y() > image.sensor.height_px() - 4)
    return std::nullopt;
  return px;
}

}  // namespace

DishScene MakeDishScene(const DishSceneOptions& o) {
  DishScene scene;
  std::mt19937 random(o.seed);
  std::normal_distribution<double> noise(0.0, o.noise_px);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = 0.5 * o.diameter_m;
  auto surface = [&](double x, double y) {
    return Eigen::Vector3d(x, y, (x * x + y * y) / (4 * o.focal_length_m));
  };
  // Coded targets on four rings; their tags lie in the surface's tangent plane.
  struct Tag {
    Eigen::Vector3d centre;
    std::array<Eigen::Vector3d, 4> corners;
  };
  std::vector<Tag> tags;
  const int per_ring[4] = {6, 10, 12, 12};
  const double ring_radius[4] = {1.5, 3.0, 4.5, 5.7};
  for (int ring = 0; ring < 4; ++ring) {
    for (int k = 0; k < per_ring[ring]; ++k) {
      const double azimuth = 2 * M_PI * (k + 0.5 * ring) / per_ring[ring];
      const double r = ring_radius[ring];
      Tag tag;
      tag.centre = surface(r * std::cos(azimuth), r * std::sin(azimuth));
      const Eigen::Vector3d normal = Eigen::Vector3d(-tag.centre.x() / (2 * o.focal_length_m),
                                                     -tag.centre.y() / (2 * o.focal_length_m), 1.0)
                                         .normalized();
      const Eigen::Vector3d u = normal.cross(Eigen::Vector3d::UnitY()).normalized();
      const Eigen::Vector3d v = normal.cross(u);
      constexpr double kSign[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int c = 0; c < 4; ++c)
        tag.corners[c] = tag.centre + 0.5 * kTagSizeM * (kSign[c][0] * u + kSign[c][1] * v);
      tags.push_back(tag);
    }
  }
  for (const Tag& tag : tags) scene.tags_in_world.push_back(tag.centre);
  for (int t = 0; t < o.known_coded && t < static_cast<int>(tags.size()); ++t) {
    const int pick = t * static_cast<int>(tags.size()) / o.known_coded;
    scene.known.push_back({fmt::format("T{}", pick), tags[pick].centre});
  }
  // The dots: a regular grid, none under a tag.
  const int n = static_cast<int>(radius / o.dot_pitch_m);
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const double x = i * o.dot_pitch_m;
      const double y = j * o.dot_pitch_m;
      if (x * x + y * y > radius * radius) continue;
      const Eigen::Vector3d p = surface(x, y);
      const bool under_tag = std::any_of(tags.begin(), tags.end(), [&](const Tag& t) {
        return (t.centre - p).norm() < 1.2 * kTagSizeM;
      });
      if (under_tag) continue;
      scene.dots_in_world.push_back(p);
      scene.normals.push_back(
          Eigen::Vector3d(-x / (2 * o.focal_length_m), -y / (2 * o.focal_length_m), 1.0)
              .normalized());
    }
  }
  // Cameras on two rings above the dish, looking at a point above the vertex.
  const camera::DigitalSensor sensor(6000, 4000, 4e-6, 4e-6);
  const camera::CollinearityModel model(
      {20e-3, 0.05e-3, -0.03e-3, -150.0, 2.0e5, 0.0, 1.0e-3, -0.8e-3, 0.0, 0.0});
  const int inner = o.cameras * 9 / 20;
  for (int c = 0; c < o.cameras; ++c) {
    const bool in_inner = c < inner;
    const int count = in_inner ? inner : o.cameras - inner;
    const int k = in_inner ? c : c - inner;
    const double azimuth = 2 * M_PI * (k + 0.3) / count;
    const double ring = in_inner ? 4.0 : 8.0;
    const double height = in_inner ? 14.0 : 11.5;
    const Eigen::Vector3d centre(ring * std::cos(azimuth), ring * std::sin(azimuth), height);
    scene.cam_from_world.push_back(
        LookAt(centre, Eigen::Vector3d(0.2 * std::cos(azimuth), 0.2 * std::sin(azimuth), 1.2),
               0.3 * (unit(random) - 0.5)));
  }
  for (int c = 0; c < o.cameras; ++c) {
    const Rigid3d& pose = scene.cam_from_world[c];
    MeasureImage image;
    image.id = fmt::format("IMG{:02d}", c);
    image.model = model;
    image.sensor = sensor;
    std::vector<int> truth;
    std::vector<Eigen::Vector2d> centres;
    const bool few = std::find(o.few_coded_images.begin(), o.few_coded_images.end(), c) !=
                     o.few_coded_images.end();
    for (std::size_t t = 0; t < tags.size(); ++t) {
      const auto centre = Pixel(image, pose, tags[t].centre);
      if (!centre) continue;
      std::array<Eigen::Vector2d, 4> quad;
      bool whole = true;
      for (int k = 0; k < 4; ++k) {
        const auto corner = Pixel(image, pose, tags[t].corners[k]);
        whole = whole && corner.has_value();
        if (corner) quad[k] = *corner;
      }
      if (!whole || (few && image.coded.size() >= 3)) continue;
      image.coded.push_back({fmt::format("T{}", t),
                             *centre + Eigen::Vector2d(noise(random), noise(random)) * 0.7, 0.02});
      image.tag_quads_px.push_back(quad);
      for (int b = 0; b < o.blobs_per_tag; ++b) {  // white cells: inside the quad
        const double s = 0.25 + 0.5 * unit(random);
        const double r = 0.25 + 0.5 * unit(random);
        const Eigen::Vector2d top = quad[0] + s * (quad[1] - quad[0]);
        const Eigen::Vector2d bottom = quad[3] + s * (quad[2] - quad[3]);
        targets::DotObservation blob;
        blob.centre_px = top + r * (bottom - top);
        blob.sigma_px = o.noise_px;
        image.dots.push_back(blob);
        truth.push_back(-1);
        centres.push_back(blob.centre_px);
      }
    }
    for (std::size_t d = 0; d < scene.dots_in_world.size(); ++d) {
      const auto px = Pixel(image, pose, scene.dots_in_world[d]);
      if (!px || unit(random) < o.missing) continue;
      targets::DotObservation dot;
      dot.centre_px = *px + Eigen::Vector2d(noise(random), noise(random));
      if (o.dot_diameter_m > 0) {
        dot.centre_px += targets::EccentricityOffsetPx(model, sensor, pose, scene.dots_in_world[d],
                                                       scene.normals[d], o.dot_diameter_m);
      }
      dot.sigma_px = o.noise_px > 0 ? o.noise_px : 0.01;
      image.dots.push_back(dot);
      truth.push_back(static_cast<int>(d));
      centres.push_back(*px);
    }
    const std::size_t real = image.dots.size();
    for (int t = 0; t < o.twins && real > 0; ++t) {
      targets::DotObservation twin =
          image.dots[static_cast<std::size_t>(unit(random) * (real - 1))];
      twin.centre_px += Eigen::Vector2d(0.4, 0.0);
      image.dots.push_back(twin);
      truth.push_back(-1);
      centres.push_back(twin.centre_px);
    }
    for (int k = 0; k < o.clutter; ++k) {
      targets::DotObservation blob;
      blob.centre_px = Eigen::Vector2d(unit(random) * (sensor.width_px() - 1),
                                       unit(random) * (sensor.height_px() - 1));
      blob.sigma_px = o.noise_px;
      image.dots.push_back(blob);
      truth.push_back(-1);
      centres.push_back(blob.centre_px);
    }
    scene.images.push_back(std::move(image));
    scene.truth.push_back(std::move(truth));
    scene.centre_px.push_back(std::move(centres));
  }
  return scene;
}

}  // namespace rtcal::measure::testing
