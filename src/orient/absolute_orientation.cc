#include "rtcal/orient/absolute_orientation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <ceres/rotation.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/core/error.h"
#include "rtcal/core/sigma.h"

#include "orient/least_squares.h"

namespace rtcal::orient {
namespace {

using internal::IsCollinear;

// The parameters: world = scale · exp([δ]×) · R0 · (model − reference) + position. R0 is the start
// rotation, δ a small rotation about the world axes (angle-axis), `position` the world position
// of the model's reference point; the functors receive R0 · (model − reference) precomputed.
template <typename T>
void WorldPoint(const T* scale, const T* delta, const T* position, const Eigen::Vector3d& rotated,
                T* world) {
  const T p[3] = {T(rotated.x()), T(rotated.y()), T(rotated.z())};
  T q[3];
  ceres::AngleAxisRotatePoint(delta, p, q);
  for (int k = 0; k < 3; ++k) world[k] = scale[0] * q[k] + position[k];
}

// One coordinate axis of a control point.
struct ControlAxisError {
  template <typename T>
  bool operator()(const T* scale, const T* delta, const T* position, T* residual) const {
    T world[3];
    WorldPoint(scale, delta, position, rotated_, world);
    residual[0] = (T(value_) - world[axis_]) / T(sigma_);
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector3d& rotated, int axis, double value,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<ControlAxisError, 1, 1, 3, 3>(
        new ControlAxisError{rotated, axis, value, sigma});
  }
  Eigen::Vector3d rotated_;
  int axis_;
  double value_;
  double sigma_;
};

// The model's up direction from points of known world height, z_world ≈ s (up · x) + c. Points
// spread in all three directions give it by regression. Points nearly coplanar in the model —
// the levelled rim of a reflector, the usual case — leave the regression's component along their
// plane's normal to the noise of the heights (and its sign to chance: the start could put the
// cameras under the dish). Then the plane's normal is up, its side the hint's, tilted only by the
// heights' gradient within the plane, which needs the scale s (from distances) to become an
// angle; without it the plane is taken as level and the adjustment tilts it.
Eigen::Vector3d UpFromHeights(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<double>& heights, std::optional<double> scale,
                              const Eigen::Vector3d& hint) {
  const auto n = static_cast<Eigen::Index>(points.size());
  const Eigen::Vector3d centroid = Centroid(points);
  Eigen::MatrixXd centred(n, 3);
  Eigen::VectorXd h(n);
  double mean_height = 0.0;
  for (double z : heights) mean_height += z / static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    centred.row(i) = (points[static_cast<std::size_t>(i)] - centroid).transpose();
    h(i) = heights[static_cast<std::size_t>(i)] - mean_height;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
  const Eigen::Vector3d spread = svd.singularValues();
  constexpr double kFlat = 0.05;  // thinner than 5 % of their extent: a plane
  if (spread(2) > kFlat * spread(0)) {
    return centred.colPivHouseholderQr().solve(h).normalized();
  }
  Eigen::Vector3d normal = svd.matrixV().col(2);
  if (normal.dot(hint) < 0.0) normal = -normal;
  if (!scale) return normal;
  const Eigen::Matrix<double, 3, 2> in_plane = svd.matrixV().leftCols<2>();
  const Eigen::Vector2d gradient =
      (centred * in_plane).colPivHouseholderQr().solve(h) / *scale;  // up's in-plane part
  const double in_plane_share = std::min(gradient.norm(), 1.0);
  return (in_plane * gradient + std::sqrt(1.0 - in_plane_share * in_plane_share) * normal)
      .normalized();
}

// A levelled point's height against its plane's.
struct LevellingError {
  template <typename T>
  bool operator()(const T* scale, const T* delta, const T* position, const T* height,
                  T* residual) const {
    T world[3];
    WorldPoint(scale, delta, position, rotated_, world);
    residual[0] = (height[0] - world[2]) / T(sigma_);
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector3d& rotated, double sigma) {
    return new ceres::AutoDiffCostFunction<LevellingError, 1, 1, 3, 3, 1>(
        new LevellingError{rotated, sigma});
  }
  Eigen::Vector3d rotated_;
  double sigma_;
};

// A measured distance; only the scale acts on it.
struct DistanceError {
  template <typename T>
  bool operator()(const T* scale, T* residual) const {
    residual[0] = (T(distance_) - scale[0] * T(model_length_)) / T(sigma_);
    return true;
  }
  static ceres::CostFunction* Create(double model_length, double distance, double sigma) {
    return new ceres::AutoDiffCostFunction<DistanceError, 1, 1>(
        new DistanceError{model_length, distance, sigma});
  }
  double model_length_;
  double distance_;
  double sigma_;
};

}  // namespace

std::vector<ModelPoint> TransformModel(const Similarity3d& world_from_model,
                                       const std::vector<ModelPoint>& points) {
  std::vector<ModelPoint> result;
  result.reserve(points.size());
  for (const ModelPoint& point : points) {
    result.push_back({point.id, world_from_model * point.point_in_model});
  }
  return result;
}

Similarity3d SimilarityClosedForm(const std::vector<Eigen::Vector3d>& points_in_model,
                                  const std::vector<Eigen::Vector3d>& points_in_world) {
  if (points_in_model.size() != points_in_world.size()) {
    throw InvalidArgumentError(
        "points_in_world", "as many points as points_in_model",
        fmt::format("{} against {}", points_in_world.size(), points_in_model.size()));
  }
  if (points_in_model.size() < 3) {
    throw GeometryError(fmt::format("a similarity transform needs at least 3 point pairs, got {}",
                                    points_in_model.size()));
  }
  if (IsCollinear(points_in_model) || IsCollinear(points_in_world)) {
    throw GeometryError(fmt::format(
        "the {} point pairs are collinear: the rotation about their line is undetermined",
        points_in_model.size()));
  }
  // The points side by side, as the 3 × n matrices Eigen::umeyama takes.
  const auto n = static_cast<Eigen::Index>(points_in_model.size());
  const Eigen::Map<const Eigen::Matrix3Xd> model(points_in_model.front().data(), 3, n);
  const Eigen::Map<const Eigen::Matrix3Xd> world(points_in_world.front().data(), 3, n);
  const Eigen::Matrix4d transform = Eigen::umeyama(model, world, true);
  const Eigen::Matrix3d scaled_rotation = transform.topLeftCorner<3, 3>();
  const double scale = std::cbrt(scaled_rotation.determinant());
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw GeometryError(fmt::format("zero or unknown scale: the closed form gave {}", scale));
  }
  return {scale, Eigen::Quaterniond(scaled_rotation / scale).normalized(),
          transform.topRightCorner<3, 1>()};
}

namespace {

// The control sorted by what it determines, with the model points it refers to.
struct ControlSets {
  std::map<std::string, Eigen::Vector3d> model;  // model points by id
  std::vector<Eigen::Vector3d> full_model;
  std::vector<Eigen::Vector3d> full_world;
  std::vector<Eigen::Vector3d> plan_model;  // full and plan points
  std::vector<Eigen::Vector2d> plan_world;
  std::vector<Eigen::Vector3d> height_model;  // full and height points
  std::vector<double> height_world;
  std::vector<std::vector<Eigen::Vector3d>> levelled;  // per levelling plane
  std::vector<double> model_lengths;                   // per distance

  const Eigen::Vector3d& Find(const std::string& id, const std::string& where) const {
    const auto it = model.find(id);
    if (it == model.end()) {
      throw InvalidArgumentError(where, "the id of a model point", "'" + id + "'");
    }
    return it->second;
  }
};

// Sorts and checks the control: unique model ids, known ids, sigmas > 0, planes that span a plane,
// distances > 0 between distinct model points.
ControlSets SortControl(const AbsoluteOrientationProblem& problem) {
  ControlSets sets;
  for (const ModelPoint& point : problem.model_points) {
    if (!sets.model.emplace(point.id, point.point_in_model).second) {
      throw InvalidArgumentError("model_points", "unique ids", "'" + point.id + "' twice");
    }
  }
  for (std::size_t i = 0; i < problem.control.size(); ++i) {
    const ControlPoint& c = problem.control[i];
    const Eigen::Vector3d x = sets.Find(c.id, fmt::format("control[{}].id", i));
    const bool plan = c.kind != ControlKind::kHeight;
    const bool height = c.kind != ControlKind::kPlan;
    for (int axis = 0; axis < 3; ++axis) {
      if ((axis < 2 && plan) || (axis == 2 && height)) {
        RequireSigma(c.sigma_m(axis), fmt::format("control[{}].sigma_m({})", i, axis));
      }
    }
    if (plan) {
      sets.plan_model.push_back(x);
      sets.plan_world.push_back(c.point_in_world.head<2>());
    }
    if (height) {
      sets.height_model.push_back(x);
      sets.height_world.push_back(c.point_in_world.z());
    }
    if (plan && height) {
      sets.full_model.push_back(x);
      sets.full_world.push_back(c.point_in_world);
    }
  }
  sets.levelled.resize(problem.levelling.size());
  for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
    const LevellingPlane& plane = problem.levelling[k];
    RequireSigma(plane.sigma_m, fmt::format("levelling[{}].sigma_m", k));
    std::vector<Eigen::Vector3d>& points = sets.levelled[k];
    for (std::size_t j = 0; j < plane.ids.size(); ++j) {
      points.push_back(sets.Find(plane.ids[j], fmt::format("levelling[{}].ids[{}]", k, j)));
    }
    if (points.size() < 3 || IsCollinear(points)) {
      throw GeometryError(fmt::format(
          "levelling[{}]: {} points that are collinear or too few (need >= 3 spanning a plane)", k,
          points.size()));
    }
  }
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    const MeasuredDistance& d = problem.distances[i];
    RequireSigma(d.sigma_m, fmt::format("distances[{}].sigma_m", i));
    if (!(d.distance_m > 0.0)) {
      throw InvalidArgumentError(fmt::format("distances[{}].distance_m", i), "> 0 m (zero scale)",
                                 fmt::format("{}", d.distance_m));
    }
    const double length = (sets.Find(d.from_id, fmt::format("distances[{}].from_id", i)) -
                           sets.Find(d.to_id, fmt::format("distances[{}].to_id", i)))
                              .norm();
    if (!(length > 0.0)) {
      throw GeometryError(
          fmt::format("zero scale: distances[{}] joins '{}' and '{}', which coincide in the model",
                      i, d.from_id, d.to_id));
    }
    sets.model_lengths.push_back(length);
  }
  return sets;
}

// Which of the seven parameters the control determines.
struct Determined {
  bool full_closed_form = false;  // ≥ 3 non-collinear full control points
  bool azimuth = false;
  bool plan_position = false;
  bool height = false;
  std::vector<std::string> datum_defined;  // what is held at a definition instead
};

// Throws `GeometryError` when the scale or tilt is undetermined or has no start, or when the datum
// would be free against `options.allow_free_datum`.
Determined WhatTheControlDetermines(const AbsoluteOrientationProblem& problem,
                                    const ControlSets& sets,
                                    const AbsoluteOrientationOptions& options) {
  Determined determined;
  determined.full_closed_form = sets.full_model.size() >= 3 && !IsCollinear(sets.full_model);
  const bool scale_known = !problem.distances.empty() || sets.plan_model.size() >= 2;
  const bool tilt_known = !problem.levelling.empty() ||
                          (sets.height_model.size() >= 3 && !IsCollinear(sets.height_model));
  if (!scale_known) {
    throw GeometryError(
        "zero or unknown scale: the control has no measured distance and fewer than 2 plan "
        "positions");
  }
  if (!tilt_known) {
    throw GeometryError(
        "the tilt is undetermined: no levelling plane and fewer than 3 non-collinear control "
        "points with heights");
  }
  if (!determined.full_closed_form && problem.levelling.empty() && sets.height_model.size() < 4) {
    throw GeometryError(
        "no start for the tilt: give a levelling plane, 3 non-collinear full control points or "
        "4 points with heights");
  }
  determined.azimuth = sets.plan_model.size() >= 2;
  determined.plan_position = !sets.plan_model.empty();
  determined.height = !sets.height_model.empty();
  for (const LevellingPlane& plane : problem.levelling) {
    determined.height |= plane.height_m.has_value();
  }
  std::vector<std::string>& held = determined.datum_defined;
  if (!determined.azimuth) held.push_back("azimuth");
  if (!determined.plan_position) {
    held.push_back("x");
    held.push_back("y");
  }
  if (!determined.height) held.push_back("z");
  if (!held.empty() && !options.allow_free_datum) {
    throw GeometryError(
        fmt::format("the control leaves {} undetermined (AbsoluteOrientationOptions::"
                    "allow_free_datum is off)",
                    fmt::join(held, ", ")));
  }
  return determined;
}

// The reference point whose world position is estimated: the first levelled plane's centroid,
// else that of the controlled points.
Eigen::Vector3d ReferencePoint(const ControlSets& sets) {
  if (!sets.levelled.empty()) return Centroid(sets.levelled[0]);
  std::vector<Eigen::Vector3d> controlled = sets.plan_model;
  controlled.insert(controlled.end(), sets.height_model.begin(), sets.height_model.end());
  return Centroid(controlled);
}

// The mean scale of the measured distances.
double DistanceScale(const AbsoluteOrientationProblem& problem, const ControlSets& sets) {
  double sum = 0.0;
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    sum += problem.distances[i].distance_m / sets.model_lengths[i];
  }
  return sum / static_cast<double>(problem.distances.size());
}

// The start values of the parameters: world = scale · R · (model − reference) + position.
struct StartValues {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// The model's up direction: the levelling plane's normal (least principal axis) on the hint's
// side, or the gradient of world height over the model from ≥ 4 height-bearing points.
Eigen::Vector3d UpInModel(const ControlSets& sets, std::optional<double> distance_scale,
                          const Eigen::Vector3d& up_hint_in_model) {
  if (!sets.levelled.empty()) {
    const Eigen::Matrix3d scatter = ScatterAboutCentroid(sets.levelled[0]);
    Eigen::Vector3d up =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
    if (up.dot(up_hint_in_model) < 0.0) up = -up;
    return up;
  }
  return UpFromHeights(sets.height_model, sets.height_world, distance_scale, up_hint_in_model);
}

// The start without 3 full control points: tilt from levelling or heights, scale from the
// distances (else the plan spread), azimuth by a 2-D Umeyama on the levelled plan coordinates,
// position from the plan and height points (else the datum).
StartValues StartFromPartialControl(const AbsoluteOrientationProblem& problem,
                                    const ControlSets& sets, const Determined& determined,
                                    const Eigen::Vector3d& reference,
                                    const AbsoluteOrientationOptions& options) {
  StartValues start;
  start.position = options.datum_origin_in_world;
  std::optional<double> distance_scale;
  if (!problem.distances.empty()) distance_scale = DistanceScale(problem, sets);
  start.scale = distance_scale.value_or(start.scale);
  const Eigen::Matrix3d tilt =
      Eigen::Quaterniond::FromTwoVectors(UpInModel(sets, distance_scale, options.up_hint_in_model),
                                         Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  Eigen::Matrix3d azimuth = Eigen::Matrix3d::Identity();
  if (determined.azimuth) {
    const auto n = static_cast<Eigen::Index>(sets.plan_model.size());
    // Dynamic-size matrices: g++ 12 reports a false stringop-overread inside Eigen::umeyama for
    // the fixed 2-row ones.
    Eigen::MatrixXd source(2, n);
    Eigen::MatrixXd target(2, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      source.col(i) = (tilt * sets.plan_model[static_cast<std::size_t>(i)]).head<2>();
      target.col(i) = sets.plan_world[static_cast<std::size_t>(i)];
    }
    const Eigen::MatrixXd transform2d = Eigen::umeyama(source, target, true);
    const Eigen::Matrix2d scaled = transform2d.topLeftCorner(2, 2);
    if (problem.distances.empty()) start.scale = std::sqrt(scaled.determinant());
    azimuth.topLeftCorner<2, 2>() = scaled / std::sqrt(scaled.determinant());
  }
  start.rotation = azimuth * tilt;
  const auto in_world_axes = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return start.scale * (start.rotation * (x - reference));
  };
  if (determined.plan_position) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < sets.plan_model.size(); ++i) {
      sum += sets.plan_world[i] - in_world_axes(sets.plan_model[i]).head<2>();
    }
    start.position.head<2>() = sum / static_cast<double>(sets.plan_model.size());
  }
  if (!sets.height_model.empty()) {
    double sum = 0.0;
    for (std::size_t i = 0; i < sets.height_model.size(); ++i) {
      sum += sets.height_world[i] - in_world_axes(sets.height_model[i]).z();
    }
    start.position.z() = sum / static_cast<double>(sets.height_model.size());
  } else {
    for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
      if (!problem.levelling[k].height_m) continue;
      start.position.z() =
          *problem.levelling[k].height_m - in_world_axes(Centroid(sets.levelled[k])).z();
      break;
    }
  }
  return start;
}

// The weighted least-squares refinement over all control. Parameter blocks live here; Ceres holds
// pointers to them, so the object stays where it was built.
struct Refinement {
  double scale = 1.0;
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();  // small rotation about the world axes
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<double> plane_heights;
  std::vector<int> held_position;  // position axes held at the datum
  ceres::Problem problem;
};

void BuildRefinement(const AbsoluteOrientationProblem& problem, const ControlSets& sets,
                     const Determined& determined, const Eigen::Vector3d& reference,
                     const StartValues& start, Refinement* refinement) {
  Refinement& r = *refinement;
  r.scale = start.scale;
  r.position = start.position;
  r.plane_heights.resize(problem.levelling.size());
  const auto rotated = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return start.rotation * (x - reference);
  };
  for (const ControlPoint& c : problem.control) {
    const Eigen::Vector3d x = rotated(sets.model.at(c.id));
    for (int axis = 0; axis < 3; ++axis) {
      const bool used = axis < 2 ? c.kind != ControlKind::kHeight : c.kind != ControlKind::kPlan;
      if (!used) continue;
      r.problem.AddResidualBlock(
          ControlAxisError::Create(x, axis, c.point_in_world(axis), c.sigma_m(axis)), nullptr,
          &r.scale, r.delta.data(), r.position.data());
    }
  }
  for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
    r.plane_heights[k] = problem.levelling[k].height_m.value_or(
        r.position.z() +
        r.scale * (Centroid(sets.levelled[k]) - reference).dot(start.rotation.row(2).transpose()));
    for (const Eigen::Vector3d& x : sets.levelled[k]) {
      r.problem.AddResidualBlock(LevellingError::Create(rotated(x), problem.levelling[k].sigma_m),
                                 nullptr, &r.scale, r.delta.data(), r.position.data(),
                                 &r.plane_heights[k]);
    }
    if (problem.levelling[k].height_m) r.problem.SetParameterBlockConstant(&r.plane_heights[k]);
  }
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    r.problem.AddResidualBlock(
        DistanceError::Create(sets.model_lengths[i], problem.distances[i].distance_m,
                              problem.distances[i].sigma_m),
        nullptr, &r.scale);
  }
  if (!determined.azimuth) {
    r.problem.SetManifold(r.delta.data(), new ceres::SubsetManifold(3, {2}));
  }
  if (!determined.plan_position) r.held_position = {0, 1};
  if (!determined.height) r.held_position.push_back(2);
  if (r.held_position.size() == 3) {
    r.problem.SetParameterBlockConstant(r.position.data());
  } else if (!r.held_position.empty()) {
    r.problem.SetManifold(r.position.data(), new ceres::SubsetManifold(3, r.held_position));
  }
}

// The 7×7 covariance of (scale, δ x y z, position x y z): Ceres' blocks in the tangent spaces,
// spread back into the 7 parameters (zero rows and columns for what the datum holds).
Eigen::Matrix<double, 7, 7> SevenParameterCovariance(Refinement* refinement,
                                                     const Determined& determined) {
  Refinement& r = *refinement;
  std::vector<const double*> blocks = {&r.scale, r.delta.data()};
  // Full indices of the tangent coordinates: 0 scale, 1–3 rotation, 4–6 position.
  std::vector<int> index = {0};
  for (int axis = 0; axis < 3; ++axis) {
    if (determined.azimuth || axis != 2) index.push_back(1 + axis);
  }
  if (r.held_position.size() < 3) {
    blocks.push_back(r.position.data());
    for (int axis = 0; axis < 3; ++axis) {
      if (std::find(r.held_position.begin(), r.held_position.end(), axis) ==
          r.held_position.end()) {
        index.push_back(4 + axis);
      }
    }
  }
  Eigen::Matrix<double, 7, 7> full = Eigen::Matrix<double, 7, 7>::Zero();
  full(index, index) = internal::JointCovariance(&r.problem, blocks, "absolute orientation");
  return full;
}

// The residuals of every observation under the final similarity.
void AddResiduals(const AbsoluteOrientationProblem& problem, const ControlSets& sets,
                  AbsoluteOrientationResult* result) {
  const Similarity3d& world_from_model = result->world_from_model;
  for (const ControlPoint& c : problem.control) {
    Eigen::Vector3d residual = c.point_in_world - world_from_model * sets.model.at(c.id);
    if (c.kind == ControlKind::kPlan) residual.z() = 0.0;
    if (c.kind == ControlKind::kHeight) residual.head<2>().setZero();
    result->control_residuals.push_back({c.id, residual});
  }
  for (std::size_t k = 0; k < sets.levelled.size(); ++k) {
    std::vector<double> residuals;
    for (const Eigen::Vector3d& x : sets.levelled[k]) {
      residuals.push_back(result->plane_heights_m[k] - (world_from_model * x).z());
    }
    result->levelling_residuals_m.push_back(residuals);
  }
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    result->distance_residuals_m.push_back(problem.distances[i].distance_m -
                                           world_from_model.scale * sets.model_lengths[i]);
  }
}

}  // namespace

AbsoluteOrientationResult OrientAbsolutely(const AbsoluteOrientationProblem& problem,
                                           const AbsoluteOrientationOptions& options) {
  const ControlSets sets = SortControl(problem);
  const Determined determined = WhatTheControlDetermines(problem, sets, options);
  const Eigen::Vector3d reference = ReferencePoint(sets);

  StartValues start;
  if (determined.full_closed_form) {
    const Similarity3d closed_form = SimilarityClosedForm(sets.full_model, sets.full_world);
    start.scale = closed_form.scale;
    start.rotation = closed_form.rotation.toRotationMatrix();
    start.position = closed_form * reference;
  } else {
    start = StartFromPartialControl(problem, sets, determined, reference, options);
  }

  Refinement refinement;
  BuildRefinement(problem, sets, determined, reference, start, &refinement);
  AbsoluteOrientationResult result;
  result.summary = internal::Solve(options.least_squares, &refinement.problem);
  if (!(refinement.scale > 0.0)) {
    throw GeometryError(
        fmt::format("zero or unknown scale: the refinement gave {}", refinement.scale));
  }
  result.covariance = SevenParameterCovariance(&refinement, determined);
  result.scale_sigma = std::sqrt(result.covariance(0, 0));
  result.rotation_sigma_rad = result.covariance.diagonal().segment<3>(1).cwiseSqrt();
  result.translation_sigma_m = result.covariance.diagonal().segment<3>(4).cwiseSqrt();

  // The similarity: world = s·Rδ·R0·(x − reference) + position.
  Eigen::Matrix3d delta_rotation;
  ceres::AngleAxisToRotationMatrix(refinement.delta.data(),
                                   ceres::ColumnMajorAdapter3x3(delta_rotation.data()));
  const Eigen::Matrix3d rotation = delta_rotation * start.rotation;
  const double scale = refinement.scale;
  result.world_from_model = {scale, Eigen::Quaterniond(rotation).normalized(),
                             refinement.position - scale * (rotation * reference)};
  result.reference_point_in_model = reference;
  result.plane_heights_m = refinement.plane_heights;
  result.datum_defined = determined.datum_defined;
  AddResiduals(problem, sets, &result);
  return result;
}

}  // namespace rtcal::orient
