#include "rtcal/orient/network_initialisation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"
#include "rtcal/orient/absolute_orientation.h"
#include "rtcal/orient/intersection.h"
#include "rtcal/orient/relative_orientation.h"
#include "rtcal/orient/resection.h"

namespace rtcal::orient {
namespace {

constexpr std::size_t kResectionMinimum = 4;
constexpr std::size_t kIntersectionMinimum = 2;
constexpr std::string_view kStage = "network initialisation";

/// The network by index: the point each measurement names, and every point's observations
/// (image, measurement) in image order, so that the search and the growth below touch only what
/// they need instead of looking ids up per image pair or per round.
struct Tracks {
  std::vector<std::string> point_ids;
  std::vector<std::vector<std::size_t>> point_of;  ///< Per image, per measurement.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> seen_by;  ///< Per point.

  explicit Tracks(const std::vector<NetworkImage>& images) : point_of(images.size()) {
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < images.size(); ++i) {
      for (std::size_t m = 0; m < images[i].measurements.size(); ++m) {
        const auto [it, added] =
            index.emplace(images[i].measurements[m].point_id, point_ids.size());
        if (added) {
          point_ids.push_back(it->first);
          seen_by.emplace_back();
        }
        point_of[i].push_back(it->second);
        seen_by[it->second].emplace_back(i, m);
      }
    }
  }
};

/// At most this many of an image's known points go into its start resection. A start needs a pose
/// good enough for the intersections and the adjustment, not the best one: a few hundred points
/// through the frame give it as well as the 40,000 of a densely targeted dish, whose resection
/// (PnP, the candidate starts, the refinement, its covariance: each linear in the points) took
/// 0.2 s per image.
constexpr std::size_t kResectionSample = 300;

/// The stride that takes at most `sample` of `count` items: ⌈count / sample⌉, at least 1.
std::size_t SampleStride(std::size_t count, std::size_t sample) {
  return std::max<std::size_t>(1, (count + sample - 1) / sample);
}

// Resects `image` on the measurements `known` (indices into its measurements, each naming a point
// of `points`); false (reason set) when it cannot. First on every ⌈n / kResectionSample⌉-th of
// them (the measurement order runs through the frame as the points were found), and when that
// fails (a blunder weighs more among fewer points) on all of them.
bool TryResect(const NetworkImage& image, const std::vector<std::size_t>& known,
               const std::map<std::string, Eigen::Vector3d>& points, Rigid3d* cam_from_world,
               std::string* reason) {
  if (known.size() < kResectionMinimum) {
    *reason = fmt::format("sees {} known points, needs {}", known.size(), kResectionMinimum);
    return false;
  }
  const std::size_t sampled = SampleStride(known.size(), kResectionSample);
  for (const std::size_t stride : {sampled, std::size_t{1}}) {
    std::vector<ResectionPoint> chosen;
    for (std::size_t k = 0; k < known.size(); k += stride) {
      const ImageMeasurement& m = image.measurements[known[k]];
      chosen.push_back({m.point_id, points.at(m.point_id), m.image});
    }
    try {
      ResectionOptions options;
      options.max_sigma0 = kNetworkStartMaxSigma0;
      *cam_from_world = Resect(image.camera, chosen, options).cam_from_world;
      return true;
    } catch (const Error& e) {
      *reason = e.what();
    }
    if (stride == 1) break;  // the sample was all of them
  }
  return false;
}

// ---- The start pair -------------------------------------------------------------------------
//
// Common points alone do not choose a start pair: where every image sees every target (a ring of
// images round a dish) all pairs tie, and neighbours a few decimetres apart give rays that meet
// at under a degree — their relative orientation fails or their points do not intersect. So a
// pair is also judged by its parallax, before any orientation, by how far its rays are from a
// pure rotation: two images taken from one centre are related by a rotation exactly, and the
// residual angles of the best rotation (a Kabsch fit of the unit rays, which Eigen::umeyama does
// not offer: it centres the points, and directions must not be) grow with the base. A handful of
// the best pairs are then oriented relatively, and the first whose model points intersect at a
// good angle is taken.

/// How many of the best-observed images are tried as the first image of the pair: the pair
/// search costs (those images × their measurements × the images sharing them).
constexpr std::size_t kFirstImageCandidates = 8;
/// How many pairs are oriented relatively at most.
constexpr std::size_t kStartPairAttempts = 6;
/// Median rotation-fit residual above which a pair's parallax no longer adds to its score: the
/// residual is a fraction of the intersection angle (a rotation absorbs much of a base across
/// a flat object).
constexpr double kParallaxEnough = 0.5 * kDegree;
/// Median intersection angle of the model points at which a start pair is taken without trying
/// more.
constexpr double kStartAngleEnough = 5.0 * kDegree;

/// At most about this many of a pair's common points judge its parallax and orient it relatively
/// in the start pair search (the control points it sees besides): the growth that follows
/// intersects every point, and a relative orientation on 40,000 points (with its covariance)
/// took seconds.
constexpr std::size_t kPairSample = 1000;

struct PairCandidate {
  std::size_t left = 0;   ///< Lower image index (the model frame's camera).
  std::size_t right = 0;  ///< Higher image index.
  std::size_t common = 0;
  double parallax_rad = 0.0;
  double score = 0.0;
};

// Median angle between the rays of `b` and the best rotation of those of `a` (unit vectors).
double RotationFitResidual(const std::vector<Eigen::Vector3d>& a,
                           const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d correlation = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) correlation += b[k] * a[k].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(correlation,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  sign(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d rotation = svd.matrixU() * sign * svd.matrixV().transpose();
  std::vector<double> angles;
  angles.reserve(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    angles.push_back(std::atan2((rotation * a[k]).cross(b[k]).norm(), (rotation * a[k]).dot(b[k])));
  }
  return Median(std::move(angles));
}

// Unit ray of every measurement in its camera frame; zero where the camera gives none.
std::vector<std::vector<Eigen::Vector3d>> UnitRays(const std::vector<NetworkImage>& images) {
  std::vector<std::vector<Eigen::Vector3d>> rays(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    for (const ImageMeasurement& m : images[i].measurements) {
      const camera::RayResult ray = images[i].camera.CamFromImage(m.image.point_in_image_m);
      rays[i].push_back(ray.ok() ? ray.ray_in_cam.normalized() : Eigen::Vector3d::Zero());
    }
  }
  return rays;
}

// The pairs worth orienting, best first: those of the best-observed images with every image
// that shares a point with them, scored by common points × min(1, parallax / enough).
std::vector<PairCandidate> StartPairCandidates(const std::vector<NetworkImage>& images,
                                               const Tracks& tracks) {
  const std::vector<std::vector<Eigen::Vector3d>> rays = UnitRays(images);
  std::vector<std::size_t> first(images.size());
  std::iota(first.begin(), first.end(), std::size_t{0});
  std::stable_sort(first.begin(), first.end(), [&](std::size_t a, std::size_t b) {
    return images[a].measurements.size() > images[b].measurements.size();
  });
  first.resize(std::min(first.size(), kFirstImageCandidates));

  std::map<std::pair<std::size_t, std::size_t>, PairCandidate> candidates;
  for (const std::size_t a : first) {
    // The points a shares with each other image, counted in full; the parallax from every
    // ⌈common / kPairSample⌉-th of them (a median does not need 40,000 rays).
    std::vector<std::size_t> common(images.size(), 0);
    for (const std::size_t point : tracks.point_of[a]) {
      for (const auto& [b, n] : tracks.seen_by[point]) {
        if (b != a) ++common[b];
      }
    }
    std::vector<std::size_t> taken(images.size(), 0);
    std::vector<std::vector<Eigen::Vector3d>> from_a(images.size());
    std::vector<std::vector<Eigen::Vector3d>> from_b(images.size());
    for (std::size_t m = 0; m < tracks.point_of[a].size(); ++m) {
      for (const auto& [b, n] : tracks.seen_by[tracks.point_of[a][m]]) {
        if (b == a || taken[b]++ % SampleStride(common[b], kPairSample) != 0) continue;
        const Eigen::Vector3d& ray_a = rays[a][m];
        const Eigen::Vector3d& ray_b = rays[b][n];
        if (ray_a.isZero() || ray_b.isZero()) continue;
        from_a[b].push_back(ray_a);
        from_b[b].push_back(ray_b);
      }
    }
    for (std::size_t b = 0; b < images.size(); ++b) {
      if (common[b] == 0) continue;
      PairCandidate pair{std::min(a, b), std::max(a, b), common[b]};
      if (candidates.count({pair.left, pair.right})) continue;
      pair.parallax_rad = RotationFitResidual(from_a[b], from_b[b]);
      pair.score =
          static_cast<double>(pair.common) * std::min(1.0, pair.parallax_rad / kParallaxEnough);
      candidates.emplace(std::make_pair(pair.left, pair.right), pair);
    }
  }
  std::vector<PairCandidate> ranked;
  for (const auto& [key, pair] : candidates) ranked.push_back(pair);
  std::stable_sort(
      ranked.begin(), ranked.end(), [](const PairCandidate& x, const PairCandidate& y) {
        return x.score != y.score ? x.score > y.score : x.parallax_rad > y.parallax_rad;
      });
  return ranked;
}

// Median angle at which the rays from the two projection centres meet at the model points.
double MedianIntersectionAngle(const RelativeOrientationResult& model) {
  std::vector<double> angles;
  for (const ModelPoint& point : model.model_points) {
    const Eigen::Vector3d& from_left = point.point_in_model;
    const Eigen::Vector3d from_right = point.point_in_model - model.right_centre_in_model;
    angles.push_back(std::atan2(from_left.cross(from_right).norm(), from_left.dot(from_right)));
  }
  return Median(std::move(angles));
}

struct StartPair {
  std::size_t left = 0;
  std::size_t right = 0;
  RelativeOrientationResult model;
};

// Orients the best candidates relatively and keeps the first whose points intersect at
// kStartAngleEnough, else the best of those tried (inliers × min(1, angle / enough)).
StartPair OrientStartPair(const std::vector<NetworkImage>& images, const Tracks& tracks,
                          const std::map<std::string, Eigen::Vector3d>& control) {
  const std::vector<PairCandidate> candidates = StartPairCandidates(images, tracks);
  if (candidates.empty()) {
    throw GeometryError(
        "network initialisation: no image sees 4 control points and no two images share a "
        "point; nothing can be oriented");
  }
  std::optional<StartPair> best;
  double best_score = -1.0;
  std::string failures;
  for (std::size_t k = 0; k < std::min(candidates.size(), kStartPairAttempts); ++k) {
    const NetworkImage& left = images[candidates[k].left];
    const NetworkImage& right = images[candidates[k].right];
    // A sample of the common points and every control point among them (placing the model in
    // the world needs those).
    const std::size_t stride = SampleStride(candidates[k].common, kPairSample);
    std::vector<PointPair> pairs;
    std::size_t shared = 0;
    for (std::size_t m = 0; m < right.measurements.size(); ++m) {
      for (const auto& [image, n] : tracks.seen_by[tracks.point_of[candidates[k].right][m]]) {
        if (image != candidates[k].left) continue;
        if (shared++ % stride == 0 || control.count(right.measurements[m].point_id)) {
          pairs.push_back({right.measurements[m].point_id, left.measurements[n].image,
                           right.measurements[m].image});
        }
      }
    }
    try {
      StartPair pair{candidates[k].left, candidates[k].right,
                     OrientRelatively(left.camera, right.camera, pairs)};
      const double angle = MedianIntersectionAngle(pair.model);
      const double least = IntersectionOptions{}.min_intersection_angle_rad;
      if (angle < least) {
        throw GeometryError(
            fmt::format("its rays meet at a median {:.2f}°, under the {:.0f}° a "
                        "point needs to be intersected",
                        angle / kDegree, least / kDegree));
      }
      // The common points the model's inlier share stands for.
      const double score = static_cast<double>(candidates[k].common) *
                           static_cast<double>(pair.model.model_points.size()) /
                           static_cast<double>(pairs.size()) *
                           std::min(1.0, angle / kStartAngleEnough);
      if (score > best_score) {
        best_score = score;
        best = std::move(pair);
      }
      if (angle >= kStartAngleEnough) break;
    } catch (const GeometryError& e) {
      failures += fmt::format("\n  images {} and {}: {}", left.id, right.id, e.what());
    }
  }
  if (!best) {
    throw GeometryError(fmt::format(
        "network initialisation: no image sees 4 control points and none of the {} best pairs "
        "of images could be oriented relatively:{}",
        std::min(candidates.size(), kStartPairAttempts), failures));
  }
  return std::move(*best);
}

// Takes the start pair's model into the world when ≥ 3 non-collinear control points are in it;
// otherwise the world is the model frame and the control is dropped.
void PlaceStartPair(const std::vector<NetworkImage>& images, const StartPair& start,
                    NetworkInitialisation& result) {
  std::vector<Eigen::Vector3d> in_model;
  std::vector<Eigen::Vector3d> in_world;
  for (const ModelPoint& point : start.model.model_points) {
    const auto it = result.points_in_world.find(point.id);
    if (it == result.points_in_world.end()) continue;
    in_model.push_back(point.point_in_model);
    in_world.push_back(it->second);
  }
  Similarity3d world_from_model;
  try {
    world_from_model = SimilarityClosedForm(in_model, in_world);
  } catch (const GeometryError&) {
    result.model_frame_only = true;
    result.points_in_world.clear();  // control that cannot be used would mix two frames
  }
  result.cam_from_world[images[start.left].id] = world_from_model.MapPose(Rigid3d{});
  result.cam_from_world[images[start.right].id] =
      world_from_model.MapPose(start.model.right_from_left);
  for (const ModelPoint& point : start.model.model_points) {
    if (!result.points_in_world.count(point.id)) {
      result.points_in_world[point.id] = world_from_model * point.point_in_model;
    }
  }
}

// ---- Growth -------------------------------------------------------------------------------------

/// Step 3 of the header, in rounds: every point seen in ≥ 2 images oriented when the round
/// begins is intersected, then every image that sees ≥ 4 known points is resected. A point or
/// image is tried again only when it gained a ray or a known point since its last try (the
/// solvers are deterministic, so that gives what trying everything every round gives, in time
/// proportional to what changed).
class Growth {
 public:
  Growth(const std::vector<NetworkImage>& images, const Tracks& tracks,
         NetworkInitialisation& result)
      : images_(images),
        tracks_(tracks),
        result_(result),
        oriented_(images.size(), false),
        known_(tracks.point_ids.size(), false),
        rays_(tracks.point_ids.size(), 0),
        known_seen_(images.size(), 0),
        tried_rays_(tracks.point_ids.size(), 0),
        tried_known_(images.size(), 0),
        image_reasons_(images.size()),
        point_reasons_(tracks.point_ids.size()) {
    for (std::size_t p = 0; p < known_.size(); ++p) {
      if (result.points_in_world.count(tracks.point_ids[p])) Know(p);
    }
    for (std::size_t i = 0; i < images.size(); ++i) {
      if (result.cam_from_world.count(images[i].id)) Orient(i);
    }
  }

  /// Grows until nothing changes, reporting each image it orients; false when the reporter
  /// cancelled.
  bool Run(const Reporter& reporter) {
    while (!newly_oriented_.empty()) {
      IntersectRound();
      if (!ResectRound(reporter)) return false;
    }
    return true;
  }

  /// What stays undetermined: images, then points, each by id.
  std::vector<Undetermined> Left() const {
    std::map<std::string, std::string> unoriented;
    for (std::size_t i = 0; i < images_.size(); ++i) {
      if (oriented_[i]) continue;
      unoriented[images_[i].id] =
          known_seen_[i] < kResectionMinimum
              ? fmt::format("sees {} known points, needs {}", known_seen_[i], kResectionMinimum)
              : image_reasons_[i];
    }
    std::vector<Undetermined> list;
    for (const auto& [id, reason] : unoriented)
      list.push_back({Undetermined::Kind::kImage, id, reason});
    std::map<std::string, std::string> points;
    for (std::size_t p = 0; p < known_.size(); ++p) {
      if (known_[p]) continue;
      points[tracks_.point_ids[p]] =
          rays_[p] < kIntersectionMinimum
              ? fmt::format("seen in {} oriented images, needs {}", rays_[p], kIntersectionMinimum)
              : point_reasons_[p];
    }
    for (const auto& [id, reason] : points)
      list.push_back({Undetermined::Kind::kPoint, id, reason});
    return list;
  }

 private:
  void Know(std::size_t point) {
    known_[point] = true;
    for (const auto& [image, m] : tracks_.seen_by[point]) {
      if (!oriented_[image] && ++known_seen_[image] >= kResectionMinimum) {
        resectable_.insert(image);
      }
    }
  }

  void Orient(std::size_t image) {
    oriented_[image] = true;
    newly_oriented_.push_back(image);
  }

  void IntersectRound() {
    std::set<std::size_t> touched;
    for (const std::size_t image : newly_oriented_) {
      for (const std::size_t point : tracks_.point_of[image]) {
        ++rays_[point];
        if (!known_[point]) touched.insert(point);
      }
    }
    newly_oriented_.clear();
    std::vector<std::size_t> intersected;
    for (const std::size_t point : touched) {
      if (rays_[point] < kIntersectionMinimum || rays_[point] == tried_rays_[point]) continue;
      tried_rays_[point] = rays_[point];
      std::vector<IntersectionRay> rays;
      for (const auto& [image, m] : tracks_.seen_by[point]) {
        if (!oriented_[image]) continue;
        rays.push_back({images_[image].camera, result_.cam_from_world.at(images_[image].id),
                        images_[image].measurements[m].image, "image " + images_[image].id});
      }
      try {
        result_.points_in_world[tracks_.point_ids[point]] = IntersectPoint(rays).point_in_world;
        intersected.push_back(point);
      } catch (const Error& e) {
        point_reasons_[point] = e.what();
      }
    }
    for (const std::size_t point : intersected) Know(point);
  }

  bool ResectRound(const Reporter& reporter) {
    const std::set<std::size_t> candidates = std::move(resectable_);
    resectable_.clear();
    for (const std::size_t image : candidates) {
      if (oriented_[image] || known_seen_[image] == tried_known_[image]) continue;
      tried_known_[image] = known_seen_[image];
      std::vector<std::size_t> known;
      for (std::size_t m = 0; m < images_[image].measurements.size(); ++m) {
        if (known_[tracks_.point_of[image][m]]) known.push_back(m);
      }
      Rigid3d pose;
      if (TryResect(images_[image], known, result_.points_in_world, &pose,
                    &image_reasons_[image])) {
        result_.cam_from_world[images_[image].id] = pose;
        Orient(image);
        if (reporter.Report({kStage, static_cast<std::int64_t>(result_.cam_from_world.size()),
                             static_cast<std::int64_t>(images_.size()), images_[image].id}) ==
            ProgressAction::kCancel) {
          return false;
        }
      }
    }
    return true;
  }

  const std::vector<NetworkImage>& images_;
  const Tracks& tracks_;
  NetworkInitialisation& result_;
  std::vector<bool> oriented_;
  std::vector<bool> known_;
  std::vector<std::size_t> rays_;         ///< Per point: oriented images that see it.
  std::vector<std::size_t> known_seen_;   ///< Per image: known points it sees.
  std::vector<std::size_t> tried_rays_;   ///< Per point: rays at its last failed intersection.
  std::vector<std::size_t> tried_known_;  ///< Per image: known points at its last failed try.
  std::vector<std::string> image_reasons_;
  std::vector<std::string> point_reasons_;
  std::vector<std::size_t> newly_oriented_;
  std::set<std::size_t> resectable_;
};

}  // namespace

NetworkInitialisation InitialiseNetwork(const std::vector<NetworkImage>& images,
                                        const std::vector<NetworkControlPoint>& control,
                                        const Reporter& reporter) {
  std::set<std::string> image_ids;
  for (const NetworkImage& image : images) {
    if (!image_ids.insert(image.id).second) {
      throw InvalidArgumentError("images", "unique ids", "'" + image.id + "' twice");
    }
  }
  NetworkInitialisation result;
  for (const NetworkControlPoint& point : control) {
    result.points_in_world[point.id] = point.point_in_world;
  }
  const Tracks tracks(images);

  // 1. Images resected on control.
  for (const NetworkImage& image : images) {
    std::vector<std::size_t> known;
    for (std::size_t m = 0; m < image.measurements.size(); ++m) {
      if (result.points_in_world.count(image.measurements[m].point_id)) known.push_back(m);
    }
    Rigid3d pose;
    std::string reason;
    if (TryResect(image, known, result.points_in_world, &pose, &reason)) {
      result.cam_from_world[image.id] = pose;
    }
  }
  // 2. Without any, the start pair, oriented relatively.
  if (result.cam_from_world.empty())
    PlaceStartPair(images, OrientStartPair(images, tracks, result.points_in_world), result);

  // 3. Intersect and resect until nothing changes.
  Growth growth(images, tracks, result);
  if (!growth.Run(reporter)) {
    result.cancelled = true;
    return result;
  }
  result.undetermined = growth.Left();
  return result;
}

}  // namespace rtcal::orient
