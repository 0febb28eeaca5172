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

#include "rtcal/core/error.h"

#include "orient/least_squares.h"

namespace rtcal::orient {
namespace {

using internal::IsCollinear;

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  return mean / static_cast<double>(points.size());
}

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
  ControlAxisError(Eigen::Vector3d rotated, int axis, double value, double sigma)
      : rotated_(std::move(rotated)), axis_(axis), value_(value), sigma_(sigma) {}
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
        new ControlAxisError(rotated, axis, value, sigma));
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
  LevellingError(Eigen::Vector3d rotated, double sigma)
      : rotated_(std::move(rotated)), sigma_(sigma) {}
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
        new LevellingError(rotated, sigma));
  }
  Eigen::Vector3d rotated_;
  double sigma_;
};

// A measured distance; only the scale acts on it.
struct DistanceError {
  DistanceError(double model_length, double distance, double sigma)
      : model_length_(model_length), distance_(distance), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* scale, T* residual) const {
    residual[0] = (T(distance_) - scale[0] * T(model_length_)) / T(sigma_);
    return true;
  }
  static ceres::CostFunction* Create(double model_length, double distance, double sigma) {
    return new ceres::AutoDiffCostFunction<DistanceError, 1, 1>(
        new DistanceError(model_length, distance, sigma));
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
  const auto n = static_cast<Eigen::Index>(points_in_model.size());
  Eigen::Matrix3Xd model(3, n);
  Eigen::Matrix3Xd world(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    model.col(i) = points_in_model[static_cast<std::size_t>(i)];
    world.col(i) = points_in_world[static_cast<std::size_t>(i)];
  }
  const Eigen::Matrix4d transform = Eigen::umeyama(model, world, true);
  const Eigen::Matrix3d scaled_rotation = transform.topLeftCorner<3, 3>();
  const double scale = std::cbrt(scaled_rotation.determinant());
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw GeometryError(fmt::format("zero or unknown scale: the closed form gave {}", scale));
  }
  return {scale, Eigen::Quaterniond(scaled_rotation / scale).normalized(),
          transform.topRightCorner<3, 1>()};
}

AbsoluteOrientationResult OrientAbsolutely(const AbsoluteOrientationProblem& problem,
                                           const AbsoluteOrientationOptions& options) {
  // Look-up of model points by id.
  std::map<std::string, Eigen::Vector3d> model;
  for (const ModelPoint& point : problem.model_points) {
    if (!model.emplace(point.id, point.point_in_model).second) {
      throw InvalidArgumentError("model_points", "unique ids", "'" + point.id + "' twice");
    }
  }
  const auto find = [&model](const std::string& id, const std::string& where) {
    const auto it = model.find(id);
    if (it == model.end()) {
      throw InvalidArgumentError(where, "the id of a model point", "'" + id + "'");
    }
    return it->second;
  };

  // What the control determines.
  std::vector<Eigen::Vector3d> full_model;
  std::vector<Eigen::Vector3d> full_world;
  std::vector<Eigen::Vector3d> plan_model;  // full and plan points
  std::vector<Eigen::Vector2d> plan_world;
  std::vector<Eigen::Vector3d> height_model;  // full and height points
  std::vector<double> height_world;
  for (std::size_t i = 0; i < problem.control.size(); ++i) {
    const ControlPoint& c = problem.control[i];
    const Eigen::Vector3d x = find(c.id, fmt::format("control[{}].id", i));
    const bool plan = c.kind != ControlKind::kHeight;
    const bool height = c.kind != ControlKind::kPlan;
    for (int axis = 0; axis < 3; ++axis) {
      if ((axis < 2 && plan) || (axis == 2 && height)) {
        internal::CheckSigma(c.sigma_m(axis), fmt::format("control[{}].sigma_m({})", i, axis));
      }
    }
    if (plan) {
      plan_model.push_back(x);
      plan_world.push_back(c.point_in_world.head<2>());
    }
    if (height) {
      height_model.push_back(x);
      height_world.push_back(c.point_in_world.z());
    }
    if (plan && height) {
      full_model.push_back(x);
      full_world.push_back(c.point_in_world);
    }
  }
  std::vector<std::vector<Eigen::Vector3d>> levelled(problem.levelling.size());
  for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
    const LevellingPlane& plane = problem.levelling[k];
    internal::CheckSigma(plane.sigma_m, fmt::format("levelling[{}].sigma_m", k));
    for (std::size_t j = 0; j < plane.ids.size(); ++j) {
      levelled[k].push_back(find(plane.ids[j], fmt::format("levelling[{}].ids[{}]", k, j)));
    }
    if (levelled[k].size() < 3 || IsCollinear(levelled[k])) {
      throw GeometryError(fmt::format(
          "levelling[{}]: {} points that are collinear or too few (need >= 3 spanning a plane)", k,
          levelled[k].size()));
    }
  }
  std::vector<double> model_lengths;
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    const MeasuredDistance& d = problem.distances[i];
    internal::CheckSigma(d.sigma_m, fmt::format("distances[{}].sigma_m", i));
    if (!(d.distance_m > 0.0)) {
      throw InvalidArgumentError(fmt::format("distances[{}].distance_m", i), "> 0 m (zero scale)",
                                 fmt::format("{}", d.distance_m));
    }
    const double length = (find(d.from_id, fmt::format("distances[{}].from_id", i)) -
                           find(d.to_id, fmt::format("distances[{}].to_id", i)))
                              .norm();
    if (!(length > 0.0)) {
      throw GeometryError(
          fmt::format("zero scale: distances[{}] joins '{}' and '{}', which coincide in the model",
                      i, d.from_id, d.to_id));
    }
    model_lengths.push_back(length);
  }

  const bool full_closed_form = full_model.size() >= 3 && !IsCollinear(full_model);
  const bool scale_known = !problem.distances.empty() || plan_model.size() >= 2;
  const bool tilt_known =
      !problem.levelling.empty() || (height_model.size() >= 3 && !IsCollinear(height_model));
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
  if (!full_closed_form && problem.levelling.empty() && height_model.size() < 4) {
    throw GeometryError(
        "no start for the tilt: give a levelling plane, 3 non-collinear full control points or "
        "4 points with heights");
  }
  std::vector<std::string> datum_defined;
  const bool azimuth_known = plan_model.size() >= 2;
  const bool plan_position_known = !plan_model.empty();
  bool height_known = !height_model.empty();
  for (const LevellingPlane& plane : problem.levelling) height_known |= plane.height_m.has_value();
  if (!azimuth_known) datum_defined.push_back("azimuth");
  if (!plan_position_known) {
    datum_defined.push_back("x");
    datum_defined.push_back("y");
  }
  if (!height_known) datum_defined.push_back("z");
  if (!datum_defined.empty() && !options.allow_free_datum) {
    std::string names;
    for (const std::string& name : datum_defined) names += (names.empty() ? "" : ", ") + name;
    throw GeometryError("the control leaves " + names +
                        " undetermined (AbsoluteOrientationOptions::allow_free_datum is off)");
  }

  // The reference point whose world position is estimated.
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  if (!levelled.empty()) {
    reference = Centroid(levelled[0]);
  } else {
    std::vector<Eigen::Vector3d> controlled = plan_model;
    controlled.insert(controlled.end(), height_model.begin(), height_model.end());
    reference = Centroid(controlled);
  }

  // Closed-form start.
  double scale = 1.0;
  Eigen::Matrix3d start_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = options.datum_origin_in_world;
  if (full_closed_form) {
    const Similarity3d start = SimilarityClosedForm(full_model, full_world);
    scale = start.scale;
    start_rotation = start.rotation.toRotationMatrix();
    position = start * reference;
  } else {
    // Tilt: the levelling plane's normal (least principal axis) goes to world z, or the gradient of
    // world height over the model, z_world ≈ g·x + c, from ≥ 4 height-bearing points.
    Eigen::Vector3d up_in_model;
    if (!levelled.empty()) {
      const Eigen::Vector3d mean = Centroid(levelled[0]);
      Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
      for (const Eigen::Vector3d& p : levelled[0]) scatter += (p - mean) * (p - mean).transpose();
      up_in_model = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
      if (up_in_model.dot(options.up_hint_in_model) < 0.0) up_in_model = -up_in_model;
    } else {
      std::optional<double> distance_scale;
      if (!problem.distances.empty()) {
        double sum = 0.0;
        for (std::size_t i = 0; i < problem.distances.size(); ++i) {
          sum += problem.distances[i].distance_m / model_lengths[i];
        }
        distance_scale = sum / static_cast<double>(problem.distances.size());
      }
      up_in_model =
          UpFromHeights(height_model, height_world, distance_scale, options.up_hint_in_model);
    }
    const Eigen::Matrix3d tilt =
        Eigen::Quaterniond::FromTwoVectors(up_in_model, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    // Scale: the distances, else the plan spread.
    if (!problem.distances.empty()) {
      double sum = 0.0;
      for (std::size_t i = 0; i < problem.distances.size(); ++i) {
        sum += problem.distances[i].distance_m / model_lengths[i];
      }
      scale = sum / static_cast<double>(problem.distances.size());
    }
    // Azimuth from ≥ 2 plan points: a 2-D Umeyama on the levelled plan coordinates (with scale
    // when no distance gave it).
    Eigen::Matrix3d azimuth = Eigen::Matrix3d::Identity();
    if (azimuth_known) {
      const auto n = static_cast<Eigen::Index>(plan_model.size());
      // Dynamic-size matrices: g++ 12 reports a false stringop-overread inside Eigen::umeyama for
      // the fixed 2-row ones.
      Eigen::MatrixXd source(2, n);
      Eigen::MatrixXd target(2, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        source.col(i) = (tilt * plan_model[static_cast<std::size_t>(i)]).head<2>();
        target.col(i) = plan_world[static_cast<std::size_t>(i)];
      }
      const Eigen::MatrixXd transform2d = Eigen::umeyama(source, target, true);
      const Eigen::Matrix2d scaled = transform2d.topLeftCorner(2, 2);
      if (problem.distances.empty()) scale = std::sqrt(scaled.determinant());
      azimuth.topLeftCorner<2, 2>() = scaled / std::sqrt(scaled.determinant());
    }
    start_rotation = azimuth * tilt;
    // Position of the reference point from the plan and height points, else the datum.
    if (plan_position_known) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < plan_model.size(); ++i) {
        sum += plan_world[i] - scale * (start_rotation * (plan_model[i] - reference)).head<2>();
      }
      position.head<2>() = sum / static_cast<double>(plan_model.size());
    }
    if (!height_model.empty()) {
      double sum = 0.0;
      for (std::size_t i = 0; i < height_model.size(); ++i) {
        sum += height_world[i] - scale * (start_rotation * (height_model[i] - reference)).z();
      }
      position.z() = sum / static_cast<double>(height_model.size());
    } else {
      for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
        if (!problem.levelling[k].height_m) continue;
        position.z() = *problem.levelling[k].height_m -
                       scale * (start_rotation * (Centroid(levelled[k]) - reference)).z();
        break;
      }
    }
  }

  // Weighted least squares over all control.
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  std::vector<double> plane_heights(problem.levelling.size());
  ceres::Problem ls;
  const auto rotated = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return start_rotation * (x - reference);
  };
  for (const ControlPoint& c : problem.control) {
    const Eigen::Vector3d r = rotated(model.at(c.id));
    for (int axis = 0; axis < 3; ++axis) {
      const bool used = axis < 2 ? c.kind != ControlKind::kHeight : c.kind != ControlKind::kPlan;
      if (!used) continue;
      ls.AddResidualBlock(
          ControlAxisError::Create(r, axis, c.point_in_world(axis), c.sigma_m(axis)), nullptr,
          &scale, delta.data(), position.data());
    }
  }
  for (std::size_t k = 0; k < problem.levelling.size(); ++k) {
    plane_heights[k] = problem.levelling[k].height_m.value_or(
        position.z() +
        scale * (Centroid(levelled[k]) - reference).dot(start_rotation.row(2).transpose()));
    for (const Eigen::Vector3d& x : levelled[k]) {
      ls.AddResidualBlock(LevellingError::Create(rotated(x), problem.levelling[k].sigma_m), nullptr,
                          &scale, delta.data(), position.data(), &plane_heights[k]);
    }
    if (problem.levelling[k].height_m) ls.SetParameterBlockConstant(&plane_heights[k]);
  }
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    ls.AddResidualBlock(DistanceError::Create(model_lengths[i], problem.distances[i].distance_m,
                                              problem.distances[i].sigma_m),
                        nullptr, &scale);
  }
  if (!azimuth_known) ls.SetManifold(delta.data(), new ceres::SubsetManifold(3, {2}));
  std::vector<int> held_position;
  if (!plan_position_known) held_position = {0, 1};
  if (!height_known) held_position.push_back(2);
  if (held_position.size() == 3) {
    ls.SetParameterBlockConstant(position.data());
  } else if (!held_position.empty()) {
    ls.SetManifold(position.data(), new ceres::SubsetManifold(3, held_position));
  }

  AbsoluteOrientationResult result;
  result.summary = internal::Solve(options.least_squares, &ls);
  if (!(scale > 0.0)) {
    throw GeometryError(fmt::format("zero or unknown scale: the refinement gave {}", scale));
  }

  // Covariance in the tangent spaces, spread back into the 7 parameters.
  std::vector<std::pair<const double*, const double*>> blocks = {
      {&scale, &scale}, {&scale, delta.data()}, {delta.data(), delta.data()}};
  const bool position_free = held_position.size() < 3;
  if (position_free) {
    blocks.push_back({&scale, position.data()});
    blocks.push_back({delta.data(), position.data()});
    blocks.push_back({position.data(), position.data()});
  }
  const std::vector<Eigen::MatrixXd> covariance =
      internal::CovarianceBlocks(&ls, blocks, "absolute orientation");
  std::vector<int> delta_axes;
  for (int axis = 0; axis < 3; ++axis) {
    if (azimuth_known || axis != 2) delta_axes.push_back(axis);
  }
  std::vector<int> position_axes;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::find(held_position.begin(), held_position.end(), axis) == held_position.end()) {
      position_axes.push_back(axis);
    }
  }
  // Full indices: 0 scale, 1–3 rotation, 4–6 position.
  std::vector<int> index = {0};
  for (const int axis : delta_axes) index.push_back(1 + axis);
  const std::size_t rotation_end = index.size();
  if (position_free) {
    for (const int axis : position_axes) index.push_back(4 + axis);
  }
  Eigen::MatrixXd tangent = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(index.size()),
                                                  static_cast<Eigen::Index>(index.size()));
  const auto nr = static_cast<Eigen::Index>(rotation_end - 1);
  tangent(0, 0) = covariance[0](0, 0);
  tangent.block(0, 1, 1, nr) = covariance[1];
  tangent.block(1, 0, nr, 1) = covariance[1].transpose();
  tangent.block(1, 1, nr, nr) = covariance[2];
  if (position_free) {
    const auto np = static_cast<Eigen::Index>(position_axes.size());
    const Eigen::Index p0 = 1 + nr;
    tangent.block(0, p0, 1, np) = covariance[3];
    tangent.block(p0, 0, np, 1) = covariance[3].transpose();
    tangent.block(1, p0, nr, np) = covariance[4];
    tangent.block(p0, 1, np, nr) = covariance[4].transpose();
    tangent.block(p0, p0, np, np) = covariance[5];
  }
  for (std::size_t a = 0; a < index.size(); ++a) {
    for (std::size_t b = 0; b < index.size(); ++b) {
      result.covariance(index[a], index[b]) =
          tangent(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    }
  }
  result.scale_sigma = std::sqrt(result.covariance(0, 0));
  result.rotation_sigma_rad = result.covariance.diagonal().segment<3>(1).cwiseSqrt();
  result.translation_sigma_m = result.covariance.diagonal().segment<3>(4).cwiseSqrt();

  // The similarity: world = s·Rδ·R0·(x − reference) + position.
  Eigen::Matrix3d delta_rotation;
  ceres::AngleAxisToRotationMatrix(delta.data(),
                                   ceres::ColumnMajorAdapter3x3(delta_rotation.data()));
  const Eigen::Matrix3d rotation = delta_rotation * start_rotation;
  result.world_from_model.scale = scale;
  result.world_from_model.rotation = Eigen::Quaterniond(rotation).normalized();
  result.world_from_model.translation = position - scale * (rotation * reference);
  result.reference_point_in_model = reference;
  result.plane_heights_m = plane_heights;
  result.datum_defined = datum_defined;

  for (const ControlPoint& c : problem.control) {
    Eigen::Vector3d residual = c.point_in_world - result.world_from_model * model.at(c.id);
    if (c.kind == ControlKind::kPlan) residual.z() = 0.0;
    if (c.kind == ControlKind::kHeight) residual.head<2>().setZero();
    result.control_residuals.push_back({c.id, residual});
  }
  for (std::size_t k = 0; k < levelled.size(); ++k) {
    std::vector<double> residuals;
    for (const Eigen::Vector3d& x : levelled[k]) {
      residuals.push_back(plane_heights[k] - (result.world_from_model * x).z());
    }
    result.levelling_residuals_m.push_back(residuals);
  }
  for (std::size_t i = 0; i < problem.distances.size(); ++i) {
    result.distance_residuals_m.push_back(problem.distances[i].distance_m -
                                          scale * model_lengths[i]);
  }
  return result;
}

}  // namespace rtcal::orient
