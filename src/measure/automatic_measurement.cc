#include "rtcal/measure/automatic_measurement.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "rtcal/core/error.h"
#include "rtcal/core/geometry.h"
#include "rtcal/core/option_check.h"
#include "rtcal/orient/network_initialisation.h"
#include "rtcal/orient/resection.h"

#include "measure/point_grid.h"

namespace rtcal::measure {
namespace {

using internal::PointGrid;

// The pixel of a world point, when in front and inside the frame.
std::optional<Eigen::Vector2d> ProjectInto(const MeasureImage& image, const Rigid3d& cam_from_world,
                                           const Eigen::Vector3d& x) {
  const auto in_image = image.model.ImageFromCam(cam_from_world * x);
  if (!in_image) return std::nullopt;
  const Eigen::Vector2d px = image.sensor.PixelFromImage(*in_image);
  if (!(px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= image.sensor.width_px() - 0.5 &&
        px.y() <= image.sensor.height_px() - 0.5))
    return std::nullopt;
  return px;
}

// An image as the matching sees it: its dots (pixels and undistorted normalised coordinates),
// what each is assigned to, and its orientation once known.
struct ImageState {
  const MeasureImage* in = nullptr;
  std::optional<Rigid3d> pose;
  Eigen::Matrix3d world_from_cam = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::string oriented_by;
  std::vector<Eigen::Vector2d> pixel;
  std::vector<Eigen::Vector2d> normalised;  // x/z, y/z of the undistorted ray
  std::vector<char> usable;                 // a ray, and not near a tag
  std::vector<int> point;                   // assigned point, or −1
  std::vector<char> ambiguous;
  std::vector<char> tried;  // hypotheses searched with the current set of oriented images
  PointGrid pixel_grid;
  PointGrid ray_grid;
  double px_per_unit = 1.0;  // pixels per unit of normalised coordinates (c / pitch)
  int near_tags = 0;

  void SetPose(const Rigid3d& cam_from_world, std::string how) {
    pose = cam_from_world;
    world_from_cam = cam_from_world.rotation.conjugate().toRotationMatrix();
    centre = cam_from_world.OriginOfBInA();
    if (!how.empty()) oriented_by = std::move(how);
  }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& x) const {
    return ProjectInto(*in, *pose, x);
  }
  Eigen::Vector3d RayInWorld(int dot) const {
    return (world_from_cam * normalised[dot].homogeneous()).normalized();
  }
};

struct Point {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<std::pair<int, int>> rays;  // (image, dot)
  bool alive = true;
};

// The point nearest to all rays (core's), empty when they are (nearly) parallel.
std::optional<Eigen::Vector3d> NearestToRays(const std::vector<Eigen::Vector3d>& centres,
                                             const std::vector<Eigen::Vector3d>& directions) {
  try {
    return NearestPointToRays(centres, directions);
  } catch (const GeometryError&) {
    return std::nullopt;
  }
}

bool InsideGrownQuad(const std::array<Eigen::Vector2d, 4>& quad, double grow,
                     const Eigen::Vector2d& p) {
  const Eigen::Vector2d centre = 0.25 * (quad[0] + quad[1] + quad[2] + quad[3]);
  int positive = 0;
  int negative = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = centre + grow * (quad[k] - centre);
    const Eigen::Vector2d b = centre + grow * (quad[(k + 1) % 4] - centre);
    const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    (cross >= 0 ? positive : negative)++;
  }
  return positive == 4 || negative == 4;
}

void CheckOptions(const MatchingOptions& o) {
  const OptionCheck require("MatchingOptions");
  require(o.tolerance_px > 0, "tolerance_px", "> 0", o.tolerance_px);
  require(o.epipolar_tolerance_px > 0, "epipolar_tolerance_px", "> 0", o.epipolar_tolerance_px);
  require(o.min_intersection_angle_rad > 0, "min_intersection_angle_rad", "> 0",
          o.min_intersection_angle_rad);
  require(o.min_rays >= 3, "min_rays", ">= 3", o.min_rays);
  require(o.min_support_fraction >= 0 && o.min_support_fraction <= 1, "min_support_fraction",
          "in [0, 1]", o.min_support_fraction);
  require(o.partners >= 1, "partners", ">= 1", o.partners);
  require(o.tag_margin >= 0, "tag_margin", ">= 0", o.tag_margin);
  require(o.point_name.find("{n}") != std::string::npos, "point_name", "a pattern containing {n}",
          o.point_name);
}

class Matcher {
 public:
  Matcher(const std::vector<MeasureImage>& images, const std::vector<targets::KnownPoint>& known,
          const MatchingOptions& options, const Reporter& reporter)
      : options_(options), reporter_(reporter), states_(images.size()) {
    Orient(images, known);
    for (std::size_t i = 0; i < images.size(); ++i) Prepare(images[i], states_[i]);
  }

  AutomaticMeasurement Run() {
    bool orientations_changed = true;
    for (result_.rounds = 0; result_.rounds < options_.max_rounds;) {
      ++result_.rounds;
      bool changed = AssignByProjection();
      if (orientations_changed) {
        for (auto& s : states_) std::fill(s.tried.begin(), s.tried.end(), 0);
        const auto created = MatchNewPoints();
        if (!created) return Finish();  // cancelled
        changed |= *created > 0;
      }
      changed |= Reintersect();
      RefineOrientations();
      orientations_changed = Driveback();
      if (!changed && !orientations_changed) break;
    }
    return Finish();
  }

 private:
  void Orient(const std::vector<MeasureImage>& images,
              const std::vector<targets::KnownPoint>& known) {
    std::vector<orient::NetworkImage> network;
    std::set<std::string> ids;
    for (const auto& image : images) {
      if (!ids.insert(image.id).second)
        throw InvalidArgumentError("images", "distinct image ids", "'" + image.id + "' twice");
      orient::NetworkImage n{image.id, image.model, {}};
      for (const auto& c : image.coded) {
        if (!(c.sigma_px > 0))
          throw InvalidArgumentError("coded point " + c.point_id + " sigma_px", "> 0",
                                     fmt::format("{}", c.sigma_px));
        n.measurements.push_back(
            {c.point_id,
             {image.sensor.ImageFromPixel(c.pixel), c.sigma_px * image.sensor.mean_pitch_m()}});
      }
      network.push_back(std::move(n));
    }
    std::vector<orient::NetworkControlPoint> control;
    for (const auto& k : known) control.push_back({k.id, k.position_m});
    const orient::NetworkInitialisation start = orient::InitialiseNetwork(network, control);
    result_.model_frame_only = start.model_frame_only;
    result_.coded_in_world = start.points_in_world;
    for (std::size_t i = 0; i < images.size(); ++i) {
      const auto it = start.cam_from_world.find(images[i].id);
      if (it != start.cam_from_world.end()) states_[i].SetPose(it->second, "coded targets");
    }
    // The object's bounding sphere bounds the epipolar segments.
    if (result_.coded_in_world.empty()) throw GeometryError("the coded targets give no points");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& [id, x] : result_.coded_in_world) sum += x;
    sphere_centre_ = sum / static_cast<double>(result_.coded_in_world.size());
    double radius = 0.0;
    for (const auto& [id, x] : result_.coded_in_world)
      radius = std::max(radius, (x - sphere_centre_).norm());
    sphere_radius_ = 1.5 * radius + 1e-3;
  }

  void Prepare(const MeasureImage& image, ImageState& s) {
    s.in = &image;
    const std::size_t n = image.dots.size();
    s.pixel.resize(n);
    s.normalised.assign(n, Eigen::Vector2d::Zero());
    s.usable.assign(n, 0);
    s.point.assign(n, -1);
    s.ambiguous.assign(n, 0);
    s.tried.assign(n, 0);
    const double grow = 1.0 + 2.0 * options_.tag_margin;
    for (std::size_t d = 0; d < n; ++d) {
      s.pixel[d] = image.dots[d].centre_px;
      const bool near_tag =
          std::any_of(image.tag_quads_px.begin(), image.tag_quads_px.end(),
                      [&](const auto& quad) { return InsideGrownQuad(quad, grow, s.pixel[d]); });
      if (near_tag) {
        ++s.near_tags;
        continue;
      }
      const camera::RayResult ray =
          image.model.CamFromImage(image.sensor.ImageFromPixel(s.pixel[d]));
      if (!ray.ok()) continue;
      s.normalised[d] = ray.ray_in_cam.head<2>();
      s.usable[d] = 1;
    }
    s.px_per_unit = image.model.c_m() / image.sensor.mean_pitch_m();
    const double reach = std::max(options_.tolerance_px, options_.epipolar_tolerance_px);
    s.pixel_grid = PointGrid(s.pixel, s.usable, 2.0 * reach);
    s.ray_grid = PointGrid(s.normalised, s.usable, 2.0 * reach / s.px_per_unit);
  }

  std::vector<int> Oriented() const {
    std::vector<int> list;
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (states_[i].pose) list.push_back(static_cast<int>(i));
    return list;
  }

  // The dots of image `i` within `radius` of `px`: the nearest, and how many.
  std::pair<int, int> DotsNear(const ImageState& s, const Eigen::Vector2d& px,
                               double radius) const {
    int nearest = -1;
    int count = 0;
    double best = 1e300;
    s.pixel_grid.ForEachWithin(px, radius, [&](int d, double distance) {
      ++count;
      if (distance < best) best = distance, nearest = d;
    });
    return {nearest, count};
  }

  struct Hypothesis {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, int>> rays;
    int expected = 0;
  };

  // The rays of the other oriented images that agree with `x` within `radius`: one free dot
  // there (two: ambiguous there; a dot matched already: no agreement).
  void CollectSupport(const Eigen::Vector3d& x, double radius, Hypothesis& h) const {
    h.expected = static_cast<int>(h.rays.size());
    for (const int i : oriented_) {
      if (std::any_of(h.rays.begin(), h.rays.end(), [i](const auto& r) { return r.first == i; }))
        continue;
      const auto px = states_[i].Project(x);
      if (!px) continue;
      ++h.expected;
      const auto [dot, count] = DotsNear(states_[i], *px, radius);
      if (count == 1 && states_[i].point[dot] < 0) h.rays.emplace_back(i, dot);
    }
  }

  bool Supported(const Hypothesis& h) const {
    const int support = static_cast<int>(h.rays.size());
    return support >= options_.min_rays && support >= options_.min_support_fraction * h.expected;
  }

  // The point nearest to the rays (image, dot).
  std::optional<Eigen::Vector3d> Intersect(const std::vector<std::pair<int, int>>& rays) const {
    std::vector<Eigen::Vector3d> centres;
    std::vector<Eigen::Vector3d> directions;
    for (const auto& [i, d] : rays) {
      centres.push_back(states_[i].centre);
      directions.push_back(states_[i].RayInWorld(d));
    }
    return NearestToRays(centres, directions);
  }

  // Whether `x` projects within the tolerance of dot `d` of image `i`.
  bool Agrees(int i, int d, const Eigen::Vector3d& x) const {
    const auto px = states_[i].Project(x);
    return px && (*px - states_[i].pixel[d]).norm() <= options_.tolerance_px;
  }

  // Re-intersects from all rays, keeps those within the tolerance, collects agreement again.
  std::optional<Hypothesis> Refine(Hypothesis h) const {
    for (int pass = 0; pass < 2; ++pass) {
      const auto x = Intersect(h.rays);
      if (!x) return std::nullopt;
      h.position = *x;
      std::vector<std::pair<int, int>> kept;
      for (const auto& [i, d] : h.rays) {
        if (Agrees(i, d, *x)) kept.emplace_back(i, d);
      }
      if (kept.size() < 2) return std::nullopt;
      h.rays = std::move(kept);
      CollectSupport(h.position, options_.tolerance_px, h);
    }
    if (!Supported(h)) return std::nullopt;
    return h;
  }

  // Partners of image a: oriented images that see the object from a usefully different
  // direction, best first.
  std::vector<int> Partners(int a) const {
    std::vector<std::pair<double, int>> scored;
    const Eigen::Vector3d to_a = (states_[a].centre - sphere_centre_).normalized();
    std::set<std::string> coded;
    for (const auto& c : states_[a].in->coded) coded.insert(c.point_id);
    for (const int b : oriented_) {
      if (b == a) continue;
      const Eigen::Vector3d to_b = (states_[b].centre - sphere_centre_).normalized();
      const double angle = std::acos(std::clamp(to_a.dot(to_b), -1.0, 1.0));
      if (angle < options_.min_intersection_angle_rad || angle > 90 * kDegree) continue;
      int common = 1;
      for (const auto& c : states_[b].in->coded) common += coded.count(c.point_id);
      scored.emplace_back(-common * std::min(1.0, angle / (20 * kDegree)), b);
    }
    std::sort(scored.begin(), scored.end());
    std::vector<int> partners;
    for (std::size_t k = 0; k < scored.size() && static_cast<int>(k) < options_.partners; ++k)
      partners.push_back(scored[k].second);
    return partners;
  }

  // The hypotheses of dot `a` of image `ia` with the dots near its epipolar line in `ib`.
  std::vector<Hypothesis> Hypotheses(int ia, int a, int ib) const {
    const ImageState& sa = states_[ia];
    const ImageState& sb = states_[ib];
    const Eigen::Vector3d ray = sa.RayInWorld(a);
    // The ray's stretch inside the bounding sphere…
    const Eigen::Vector3d oc = sa.centre - sphere_centre_;
    const double half_b = ray.dot(oc);
    const double disc = half_b * half_b - (oc.squaredNorm() - sphere_radius_ * sphere_radius_);
    if (!(disc > 0)) return {};
    double t0 = std::max(0.0, -half_b - std::sqrt(disc));
    double t1 = -half_b + std::sqrt(disc);
    // …and in front of camera b.
    const Eigen::Matrix3d b_from_world = sb.world_from_cam.transpose();
    const Eigen::Vector3d q0 = b_from_world * (sa.centre - sb.centre);
    const Eigen::Vector3d qd = b_from_world * ray;
    const double z_min = 1e-3 * sphere_radius_;
    if (qd.z() > 0) {
      t0 = std::max(t0, (z_min - q0.z()) / qd.z());
    } else if (qd.z() < 0) {
      t1 = std::min(t1, (z_min - q0.z()) / qd.z());
    } else if (q0.z() < z_min) {
      return {};
    }
    if (!(t1 > t0)) return {};
    const Eigen::Vector3d e0 = q0 + t0 * qd;
    const Eigen::Vector3d e1 = q0 + t1 * qd;
    std::vector<int> candidates;
    sb.ray_grid.ForEachNearSegment(e0.head<2>() / e0.z(), e1.head<2>() / e1.z(),
                                   options_.epipolar_tolerance_px / sb.px_per_unit,
                                   [&](int b, double, double) {
                                     if (sb.point[b] < 0) candidates.push_back(b);
                                   });
    std::vector<Hypothesis> found;
    for (const int b : candidates) {
      const Eigen::Vector3d ray_b = sb.RayInWorld(b);
      if (std::acos(std::clamp(ray.dot(ray_b), -1.0, 1.0)) < options_.min_intersection_angle_rad)
        continue;
      const auto x = NearestToRays({sa.centre, sb.centre}, {ray, ray_b});
      if (!x || (*x - sa.centre).dot(ray) <= 0 || (*x - sb.centre).dot(ray_b) <= 0) continue;
      Hypothesis h;
      h.position = *x;
      h.rays = {{ia, a}, {ib, b}};
      CollectSupport(*x, options_.epipolar_tolerance_px, h);
      if (!Supported(h)) continue;
      if (auto refined = Refine(std::move(h))) found.push_back(std::move(*refined));
    }
    return found;
  }

  int AddPoint(const Hypothesis& h) {
    const int id = static_cast<int>(points_.size());
    points_.push_back({h.position, h.rays, true});
    for (const auto& [i, d] : h.rays) states_[i].point[d] = id;
    return id;
  }

  // Step 2 of the file comment. The number of points made; empty when cancelled.
  std::optional<int> MatchNewPoints() {
    oriented_ = Oriented();
    int created = 0;
    for (std::size_t k = 0; k < oriented_.size(); ++k) {
      const int ia = oriented_[k];
      ImageState& sa = states_[ia];
      if (reporter_.Report({"dot matching", static_cast<std::int64_t>(k),
                            static_cast<std::int64_t>(oriented_.size()), sa.in->id}) ==
          ProgressAction::kCancel) {
        result_.cancelled = true;
        return std::nullopt;
      }
      const std::vector<int> partners = Partners(ia);
      for (std::size_t a = 0; a < sa.pixel.size(); ++a) {
        if (!sa.usable[a] || sa.point[a] >= 0 || sa.tried[a]) continue;
        sa.tried[a] = 1;
        for (const int ib : partners) {
          std::vector<Hypothesis> found = Hypotheses(ia, static_cast<int>(a), ib);
          if (found.empty()) continue;
          if (found.size() > 1) {  // two points agree as well: held back
            sa.ambiguous[a] = 1;
            break;
          }
          AddPoint(found.front());
          ++created;
          break;
        }
      }
    }
    return created;
  }

  // Every point into every oriented image it is not matched in yet: a free dot within the
  // tolerance that no other point claims is assigned; two dots there, or two points for one
  // dot, are ambiguous.
  bool AssignByProjection() {
    oriented_ = Oriented();
    std::map<std::pair<int, int>, std::vector<int>> claims;
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (!points_[p].alive) continue;
      for (const int i : oriented_) {
        const auto& rays = points_[p].rays;
        if (std::any_of(rays.begin(), rays.end(), [i](const auto& r) { return r.first == i; }))
          continue;
        ImageState& s = states_[i];
        const auto px = s.Project(points_[p].position);
        if (!px) continue;
        std::vector<int> near;
        s.pixel_grid.ForEachWithin(*px, options_.tolerance_px,
                                   [&](int d, double) { near.push_back(d); });
        if (near.size() == 1 && s.point[near[0]] < 0) {
          claims[{i, near[0]}].push_back(static_cast<int>(p));
        } else if (near.size() > 1) {
          for (const int d : near) s.ambiguous[d] = 1;
        }
      }
    }
    bool changed = false;
    for (const auto& [dot, by] : claims) {
      if (by.size() > 1) {
        states_[dot.first].ambiguous[dot.second] = 1;
        continue;
      }
      states_[dot.first].point[dot.second] = by[0];
      points_[by[0]].rays.push_back(dot);
      changed = true;
    }
    return changed;
  }

  // Each point from all its rays; rays beyond the tolerance are released, and a point left
  // with too few is dissolved.
  bool Reintersect() {
    bool changed = false;
    for (std::size_t p = 0; p < points_.size(); ++p) {
      Point& point = points_[p];
      if (!point.alive) continue;
      if (const auto x = Intersect(point.rays)) point.position = *x;
      std::vector<std::pair<int, int>> kept;
      for (const auto& [i, d] : point.rays) {
        if (Agrees(i, d, point.position)) {
          kept.emplace_back(i, d);
        } else {
          states_[i].point[d] = -1;
          changed = true;
        }
      }
      point.rays = std::move(kept);
      if (static_cast<int>(point.rays.size()) < options_.min_rays) {
        for (const auto& [i, d] : point.rays) states_[i].point[d] = -1;
        point.rays.clear();
        point.alive = false;
        changed = true;
      }
    }
    return changed;
  }

  double SigmaPx(const ImageState& s, int d) const {
    const double sigma = s.in->dots[d].sigma_px;
    return sigma > 0 ? sigma : options_.tolerance_px / 3.0;
  }

  // The image's coded points with positions, and its matched dots, as resection points.
  std::vector<orient::ResectionPoint> ControlOf(const ImageState& s) const {
    std::vector<orient::ResectionPoint> control;
    const double pitch = s.in->sensor.mean_pitch_m();
    for (const auto& c : s.in->coded) {
      const auto it = result_.coded_in_world.find(c.point_id);
      if (it == result_.coded_in_world.end()) continue;
      control.push_back(
          {c.point_id, it->second, {s.in->sensor.ImageFromPixel(c.pixel), c.sigma_px * pitch}});
    }
    for (std::size_t d = 0; d < s.point.size(); ++d) {
      if (s.point[d] < 0) continue;
      control.push_back(
          {"",
           points_[s.point[d]].position,
           {s.in->sensor.ImageFromPixel(s.pixel[d]), SigmaPx(s, static_cast<int>(d)) * pitch}});
    }
    return control;
  }

  // The oriented images resected again from their coded points and matched dots, so that the
  // later projections are as good as the dots allow.
  void RefineOrientations() {
    for (auto& s : states_) {
      if (!s.pose) continue;
      const auto control = ControlOf(s);
      if (control.size() < 6) continue;
      try {
        s.SetPose(orient::Resect(s.in->model, control).cam_from_world, "");
      } catch (const GeometryError&) {
        // keeps the orientation it has
      }
    }
  }

  // The free dots within `radius` of the projections of the known points, unambiguous ones.
  std::vector<orient::ResectionPoint> AssignTentatively(const ImageState& s, const Rigid3d& pose,
                                                        double radius) const {
    std::vector<orient::ResectionPoint> found = ControlOf(s);
    const double pitch = s.in->sensor.mean_pitch_m();
    for (const auto& point : points_) {
      if (!point.alive) continue;
      const auto px = ProjectInto(*s.in, pose, point.position);
      if (!px) continue;
      const auto [dot, count] = DotsNear(s, *px, radius);
      if (count != 1 || s.point[dot] >= 0) continue;
      found.push_back({"",
                       point.position,
                       {s.in->sensor.ImageFromPixel(s.pixel[dot]), SigmaPx(s, dot) * pitch}});
    }
    return found;
  }

  // Poses of an image from its coded points alone: a resection with ≥ 4, P3P's solutions
  // with 3.
  std::vector<Rigid3d> CodedPoses(const ImageState& s) const {
    const auto control = ControlOf(s);
    std::vector<Rigid3d> poses;
    if (control.size() >= 4) {
      try {
        orient::ResectionOptions o;
        o.use_ransac = true;
        o.ransac_threshold_m = 4 * options_.tolerance_px * s.in->sensor.mean_pitch_m();
        poses.push_back(orient::Resect(s.in->model, control, o).cam_from_world);
      } catch (const GeometryError&) {
      }
      return poses;
    }
    if (control.size() != 3) return poses;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const auto& c : control) {
      const camera::RayResult ray = s.in->model.CamFromImage(c.image.point_in_image_m);
      if (!ray.ok()) return poses;
      object.emplace_back(c.point_in_world.x(), c.point_in_world.y(), c.point_in_world.z());
      image.emplace_back(ray.ray_in_cam.x(), ray.ray_in_cam.y());
    }
    std::vector<cv::Mat> rvecs;
    std::vector<cv::Mat> tvecs;
    try {
      cv::solveP3P(object, image, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvecs, tvecs,
                   cv::SOLVEPNP_P3P);
    } catch (const cv::Exception&) {
      return poses;
    }
    for (std::size_t k = 0; k < rvecs.size(); ++k) {
      cv::Mat r;
      cv::Rodrigues(rvecs[k], r);
      Eigen::Matrix3d rotation;
      Eigen::Vector3d translation;
      cv::cv2eigen(r, rotation);
      cv::cv2eigen(tvecs[k], translation);
      if (!rotation.allFinite() || !translation.allFinite()) continue;
      poses.push_back({Eigen::Quaterniond(rotation).normalized(), translation});
    }
    return poses;
  }

  // Step 3's resection of the images not oriented yet: each candidate pose from the coded
  // points assigns the known points' nearest dots (wide, then at the tolerance, resecting from
  // them each time); the candidate that assigns the most wins when no other comes close.
  bool Driveback() {
    bool oriented_any = false;
    for (auto& s : states_) {
      if (s.pose) continue;
      std::vector<std::pair<std::size_t, Rigid3d>> outcomes;
      for (Rigid3d pose : CodedPoses(s)) {
        bool ok = true;
        for (const double radius : {8.0 * options_.tolerance_px, options_.tolerance_px}) {
          const auto control = AssignTentatively(s, pose, radius);
          if (control.size() < 8) {
            ok = false;
            break;
          }
          try {
            orient::ResectionOptions o;
            o.use_ransac = true;
            o.ransac_threshold_m = 2 * options_.tolerance_px * s.in->sensor.mean_pitch_m();
            pose = orient::Resect(s.in->model, control, o).cam_from_world;
          } catch (const GeometryError&) {
            ok = false;
            break;
          }
        }
        if (ok)
          outcomes.emplace_back(AssignTentatively(s, pose, options_.tolerance_px).size(), pose);
      }
      std::sort(outcomes.begin(), outcomes.end(),
                [](const auto& x, const auto& y) { return x.first > y.first; });
      if (outcomes.empty()) continue;
      // Candidates that converged to one pose agree; a different pose that assigns nearly as
      // many leaves the image unclear.
      const Rigid3d& best = outcomes.front().second;
      const bool unclear = std::any_of(outcomes.begin() + 1, outcomes.end(), [&](const auto& o) {
        const bool same =
            (o.second.OriginOfBInA() - best.OriginOfBInA()).norm() < 1e-3 * sphere_radius_ &&
            o.second.rotation.angularDistance(best.rotation) < 1e-3;
        return !same && o.first * 2 > outcomes.front().first;
      });
      if (unclear) continue;
      s.SetPose(outcomes.front().second, "driveback");
      oriented_any = true;
    }
    return oriented_any;
  }

  AutomaticMeasurement Finish() {
    std::vector<int> number(points_.size(), 0);
    int n = 0;
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (!points_[p].alive) continue;
      number[p] = ++n;
      result_.points_in_world[Name(n)] = points_[p].position;
    }
    for (const auto& s : states_) {
      ImageMatches m;
      m.image_id = s.in->id;
      m.cam_from_world = s.pose;
      m.oriented_by = s.oriented_by;
      m.coded_points = static_cast<int>(s.in->coded.size());
      m.dots_found = static_cast<int>(s.pixel.size());
      m.dots_near_tags = s.near_tags;
      for (std::size_t d = 0; d < s.pixel.size(); ++d) {
        if (s.point[d] >= 0) {
          m.points.push_back({Name(number[s.point[d]]), static_cast<int>(d), s.pixel[d],
                              SigmaPx(s, static_cast<int>(d))});
        } else if (s.usable[d] && s.ambiguous[d]) {
          ++m.ambiguous;
        }
      }
      m.matched = static_cast<int>(m.points.size());
      m.unmatched = m.dots_found - m.dots_near_tags - m.matched - m.ambiguous;
      if (!s.pose) {
        result_.warnings.push_back(fmt::format(
            "image {}: not oriented ({} coded points; an image needs 3 with known positions, or "
            "4 for a resection); its {} dots are left unmatched",
            m.image_id, m.coded_points, m.dots_found));
      }
      result_.images.push_back(std::move(m));
    }
    return std::move(result_);
  }

  std::string Name(int n) const {
    std::string name = options_.point_name;
    const std::size_t at = name.find("{n}");
    name.replace(at, 3, std::to_string(n));
    return name;
  }

  const MatchingOptions& options_;
  const Reporter& reporter_;
  std::vector<ImageState> states_;
  std::vector<Point> points_;
  std::vector<int> oriented_;
  Eigen::Vector3d sphere_centre_ = Eigen::Vector3d::Zero();
  double sphere_radius_ = 0.0;
  AutomaticMeasurement result_;
};

}  // namespace

AutomaticMeasurement MeasureAutomatically(const std::vector<MeasureImage>& images,
                                          const std::vector<targets::KnownPoint>& known,
                                          const MatchingOptions& options,
                                          const Reporter& reporter) {
  CheckOptions(options);
  Matcher matcher(images, known, options, reporter);
  return matcher.Run();
}

}  // namespace rtcal::measure
