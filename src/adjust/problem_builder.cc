#include "adjust/problem_builder.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <ceres/product_manifold.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/sigma.h"

#include "adjust/cost_functions.h"

namespace rtcal::adjust::internal {
namespace {

using Model = camera::CollinearityModel;

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

template <typename Items, typename IdOf>
std::unordered_map<std::string, int> IndexIds(const Items& items, const char* what, IdOf id_of) {
  std::unordered_map<std::string, int> index;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& id = id_of(items[i]);
    // The field name only for a message: this runs per point.
    const auto field = [&] { return fmt::format("{}[{}].id", what, i); };
    if (id.empty()) throw InvalidArgumentError(field(), "a non-empty id", "an empty one");
    if (!index.emplace(id, static_cast<int>(i)).second) {
      throw InvalidArgumentError(field(), "an id unique among the " + std::string(what),
                                 "'" + id + "' a second time");
    }
  }
  return index;
}

int Resolve(const std::unordered_map<std::string, int>& index, const std::string& id,
            const std::string& field, const char* kind) {
  const auto it = index.find(id);
  if (it == index.end()) {
    throw InvalidArgumentError(field, fmt::format("the id of one of the network's {}", kind),
                               "'" + id + "'");
  }
  return it->second;
}

void CheckFinite(const Eigen::Ref<const Eigen::VectorXd>& values, const std::string& field) {
  if (!values.allFinite()) {
    throw InvalidArgumentError(field, "finite values", "a non-finite one");
  }
}

// A sigma or a measured length.
void CheckPositive(double value, const std::string& field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidArgumentError(field, "> 0 and finite", fmt::format("{}", value));
  }
}

}  // namespace

AdjustmentModel::AdjustmentModel(const Network& network,
                                 const std::vector<std::pair<int, int>>& fixed_coordinates)
    : network_(network) {
  const auto id = [](const auto& item) -> const std::string& { return item.id; };
  camera_index_ = IndexIds(network_.cameras, "cameras", id);
  image_index_ = IndexIds(network_.images, "images", id);
  point_index_ = IndexIds(network_.points, "points", id);
  station_index_ = IndexIds(network_.stations, "stations", id);
  TakeCameras();
  TakeImages();
  TakePoints();
  CheckObservations();
  TakeStations();
  AddParameterBlocks(ParameterUseOf(fixed_coordinates));
  AddObservationBlocks();
}

void AdjustmentModel::TakeCameras() {
  intrinsics_.resize(network_.cameras.size());
  for (std::size_t c = 0; c < network_.cameras.size(); ++c) {
    const Camera& camera = network_.cameras[c];
    intrinsics_[c] = camera.model.parameters();
    std::set<int> seen;
    for (const Model::Parameter parameter : camera.free_parameters) {
      if (parameter < 0 || parameter >= Model::kNumParameters || !seen.insert(parameter).second) {
        throw InvalidArgumentError(fmt::format("cameras[{}].free_parameters", c),
                                   "distinct CollinearityModel parameter indices 0..9",
                                   fmt::format("{}{}", static_cast<int>(parameter),
                                               seen.count(parameter) != 0 ? " twice" : ""));
      }
    }
  }
}

void AdjustmentModel::TakeImages() {
  images_.resize(network_.images.size());
  for (std::size_t i = 0; i < network_.images.size(); ++i) {
    const Image& image = network_.images[i];
    const std::string field = fmt::format("images[{}]", i);
    camera_of_image_.push_back(
        Resolve(camera_index_, image.camera_id, field + ".camera_id", "cameras"));
    const Eigen::Vector4d q = image.cam_from_world.rotation.coeffs();
    CheckFinite(q, field + ".cam_from_world.rotation");
    CheckFinite(image.cam_from_world.translation, field + ".cam_from_world.translation");
    if (!(q.norm() > 1e-6)) {
      throw InvalidArgumentError(field + ".cam_from_world.rotation", "a unit quaternion",
                                 fmt::format("norm {}", q.norm()));
    }
    const Eigen::Quaterniond rotation = image.cam_from_world.rotation.normalized();
    std::copy(rotation.coeffs().data(), rotation.coeffs().data() + 4, images_[i].begin());
    const Eigen::Vector3d centre =
        Rigid3d{rotation, image.cam_from_world.translation}.OriginOfBInA();
    std::copy(centre.data(), centre.data() + 3, images_[i].begin() + kPoseSize - 3);
  }
}

void AdjustmentModel::TakePoints() {
  points_.resize(network_.points.size());
  for (std::size_t p = 0; p < network_.points.size(); ++p) {
    if (!network_.points[p].point_in_world.allFinite()) {
      CheckFinite(network_.points[p].point_in_world, fmt::format("points[{}].point_in_world", p));
    }
    const Eigen::Vector3d& x = network_.points[p].point_in_world;
    points_[p] = {x.x(), x.y(), x.z()};
  }
}

void AdjustmentModel::CheckObservations() const {
  for (std::size_t k = 0; k < network_.image_points.size(); ++k) {
    const ImagePointObservation& o = network_.image_points[k];
    const bool valid = image_index_.count(o.image_id) != 0 && point_index_.count(o.point_id) != 0 &&
                       o.point_in_image_m.allFinite() && o.sigma_m >= kSmallestSigma &&
                       std::isfinite(o.sigma_m);
    if (valid) continue;  // the field names only for the message: this runs per observation
    const std::string field = fmt::format("image_points[{}]", k);
    Resolve(image_index_, o.image_id, field + ".image_id", "images");
    Resolve(point_index_, o.point_id, field + ".point_id", "points");
    CheckFinite(o.point_in_image_m, field + ".point_in_image_m");
    RequireSigma(o.sigma_m, field + ".sigma_m");
  }
  std::set<int> controlled;
  for (std::size_t k = 0; k < network_.control.size(); ++k) {
    const ControlPoint& control = network_.control[k];
    const std::string field = fmt::format("control[{}]", k);
    const int point = Resolve(point_index_, control.point_id, field + ".point_id", "points");
    CheckFinite(control.point_in_world, field + ".point_in_world");
    for (int axis = 0; axis < 3; ++axis) {
      const double sigma = control.sigma_m[axis];
      if (!(sigma == 0.0 || sigma >= kSmallestSigma)) {
        throw InvalidArgumentError(
            fmt::format("{}.sigma_m[{}]", field, axis),
            fmt::format("0 (fixed), >= {:g} (weighted) or kFreeAxis", kSmallestSigma),
            fmt::format("{}", sigma));
      }
    }
    if (!control.check_only && !controlled.insert(point).second) {
      throw InvalidArgumentError(field + ".point_id", "at most one control entry per point",
                                 "'" + control.point_id + "' a second time");
    }
  }
  for (std::size_t k = 0; k < network_.distances.size(); ++k) {
    const DistanceObservation& d = network_.distances[k];
    const std::string field = fmt::format("distances[{}]", k);
    const int a = Resolve(point_index_, d.point_a, field + ".point_a", "points");
    const int b = Resolve(point_index_, d.point_b, field + ".point_b", "points");
    if (a == b)
      throw InvalidArgumentError(field + ".point_b", "a point other than point_a", d.point_b);
    CheckPositive(d.distance_m, field + ".distance_m");
    RequireSigma(d.sigma_m, field + ".sigma_m");
  }
}

void AdjustmentModel::TakeStations() {
  for (std::size_t s = 0; s < network_.stations.size(); ++s) {
    const TheodoliteStation& station = network_.stations[s];
    station_point_.push_back(
        Resolve(point_index_, station.point_id, fmt::format("stations[{}].point_id", s), "points"));
    if (!std::isfinite(station.orientation_start_rad)) {
      throw InvalidArgumentError(fmt::format("stations[{}].orientation_start_rad", s),
                                 "a finite angle", "a non-finite one");
    }
    orientations_.push_back(station.orientation_start_rad);
  }
  for (std::size_t k = 0; k < network_.theodolite.size(); ++k) {
    const TheodoliteObservation& t = network_.theodolite[k];
    const std::string field = fmt::format("theodolite[{}]", k);
    const int station = Resolve(station_index_, t.station_id, field + ".station_id", "stations");
    const int target = Resolve(point_index_, t.target_id, field + ".target_id", "points");
    if (target == station_point_[static_cast<std::size_t>(station)]) {
      throw InvalidArgumentError(field + ".target_id", "a point other than the station's",
                                 t.target_id);
    }
    CheckFinite(Eigen::Vector2d(t.direction_rad, t.zenith_angle_rad), field + ".direction_rad");
    RequireSigma(t.sigma_direction_rad, field + ".sigma_direction_rad");
    RequireSigma(t.sigma_zenith_rad, field + ".sigma_zenith_rad");
  }
}

AdjustmentModel::ParameterUse AdjustmentModel::ParameterUseOf(
    const std::vector<std::pair<int, int>>& fixed_coordinates) {
  ParameterUse use;
  use.point_used.assign(network_.points.size(), false);
  use.point_linked.assign(network_.points.size(), false);
  use.axis_fixed.assign(network_.points.size(), {false, false, false});
  use.image_used.assign(network_.images.size(), false);
  for (const ImagePointObservation& o : network_.image_points) {
    use.point_used[static_cast<std::size_t>(point_index_.at(o.point_id))] = true;
    use.image_used[static_cast<std::size_t>(image_index_.at(o.image_id))] = true;
  }
  for (const ControlPoint& control : network_.control) {
    if (control.check_only) continue;
    const std::size_t p = static_cast<std::size_t>(point_index_.at(control.point_id));
    for (int axis = 0; axis < 3; ++axis) {
      const double sigma = control.sigma_m[axis];
      if (sigma == 0.0) {
        use.axis_fixed[p][static_cast<std::size_t>(axis)] = true;
        points_[p][static_cast<std::size_t>(axis)] = control.point_in_world[axis];
      }
      if (std::isfinite(sigma)) use.point_used[p] = true;
    }
  }
  for (const auto& [point, axis] : fixed_coordinates) {
    use.axis_fixed[static_cast<std::size_t>(point)][static_cast<std::size_t>(axis)] = true;
  }
  for (const DistanceObservation& d : network_.distances) {
    for (const std::string* end : {&d.point_a, &d.point_b}) {
      const std::size_t p = static_cast<std::size_t>(point_index_.at(*end));
      use.point_used[p] = use.point_linked[p] = true;
    }
  }
  for (const TheodoliteObservation& t : network_.theodolite) {
    const std::size_t station = static_cast<std::size_t>(station_index_.at(t.station_id));
    for (const std::size_t p : {static_cast<std::size_t>(station_point_[station]),
                                static_cast<std::size_t>(point_index_.at(t.target_id))}) {
      use.point_used[p] = use.point_linked[p] = true;
    }
  }
  return use;
}

std::vector<std::vector<int>> AdjustmentModel::FoldCameras(const ParameterUse& use) {
  std::vector<std::vector<int>> free_of_camera(network_.cameras.size());
  std::vector<std::vector<int>> images_of_camera(network_.cameras.size());
  for (std::size_t c = 0; c < network_.cameras.size(); ++c) {
    free_of_camera[c].assign(network_.cameras[c].free_parameters.begin(),
                             network_.cameras[c].free_parameters.end());
    std::sort(free_of_camera[c].begin(), free_of_camera[c].end());
  }
  for (std::size_t i = 0; i < network_.images.size(); ++i) {
    if (use.image_used[i])
      images_of_camera[static_cast<std::size_t>(camera_of_image_[i])].push_back(
          static_cast<int>(i));
  }
  folded_image_.assign(network_.cameras.size(), -1);
  for (std::size_t c = 0; c < network_.cameras.size(); ++c) {
    if (images_of_camera[c].size() != 1 || free_of_camera[c].empty()) continue;
    const int image = images_of_camera[c][0];
    if (network_.images[static_cast<std::size_t>(image)].fixed) continue;
    folded_image_[c] = image;
    std::copy(intrinsics_[c].begin(), intrinsics_[c].end(),
              images_[static_cast<std::size_t>(image)].begin() + kPoseSize);
  }
  return free_of_camera;
}

void AdjustmentModel::AddParameterBlocks(const ParameterUse& use) {
  const auto add_block = [this](BlockKind kind, int owner, double* data, int tangent,
                                std::vector<int> free_indices, bool eliminated) {
    blocks_.push_back({kind, owner, data, tangent, std::move(free_indices), eliminated});
    return static_cast<int>(blocks_.size()) - 1;
  };
  const std::vector<std::vector<int>> free_of_camera = FoldCameras(use);
  pose_block_.assign(network_.images.size(), -1);
  for (std::size_t i = 0; i < network_.images.size(); ++i) {
    if (!use.image_used[i]) continue;
    const std::size_t c = static_cast<std::size_t>(camera_of_image_[i]);
    const bool folded = folded_image_[c] == static_cast<int>(i);
    const std::vector<int> free = folded ? free_of_camera[c] : std::vector<int>{};
    const int tangent = network_.images[i].fixed ? 0 : 6 + static_cast<int>(free.size());
    pose_block_[i] =
        add_block(BlockKind::kPose, static_cast<int>(i), images_[i].data(), tangent, free, false);
  }
  intrinsics_block_.assign(network_.cameras.size(), -1);
  for (std::size_t c = 0; c < network_.cameras.size(); ++c) {
    if (folded_image_[c] >= 0) continue;
    const int tangent = static_cast<int>(free_of_camera[c].size());
    intrinsics_block_[c] = add_block(BlockKind::kIntrinsics, static_cast<int>(c),
                                     intrinsics_[c].data(), tangent, free_of_camera[c], false);
  }
  orientation_block_.assign(network_.stations.size(), -1);
  for (std::size_t s = 0; s < network_.stations.size(); ++s) {
    orientation_block_[s] =
        add_block(BlockKind::kOrientation, static_cast<int>(s), &orientations_[s], 1, {0}, false);
  }
  point_block_.assign(network_.points.size(), -1);
  for (const bool eliminated : {false, true}) {
    for (std::size_t p = 0; p < network_.points.size(); ++p) {
      if (!use.point_used[p] || use.point_linked[p] == eliminated) continue;
      std::vector<int> free;
      for (int axis = 0; axis < 3; ++axis) {
        if (!use.axis_fixed[p][static_cast<std::size_t>(axis)]) free.push_back(axis);
      }
      const int tangent = static_cast<int>(free.size());
      point_block_[p] = add_block(BlockKind::kPoint, static_cast<int>(p), points_[p].data(),
                                  tangent, std::move(free), eliminated);
    }
  }
}

void AdjustmentModel::AddObservationBlocks() {
  // Variance-component groups: image points per camera, then one group per other kind.
  for (const Camera& camera : network_.cameras) {
    group_names_.push_back("image points (camera " + camera.id + ")");
  }
  const int control_group = static_cast<int>(group_names_.size());
  group_names_.insert(group_names_.end(), {"control", "distances", "directions and zenith angles"});
  observations_.reserve(network_.image_points.size() + 3 * network_.control.size() +
                        network_.distances.size() + network_.theodolite.size());
  const auto add = [this](ObservationKind kind, std::size_t index, int axis, int size, int group,
                          std::vector<int> blocks) {
    observations_.push_back(
        {kind, static_cast<int>(index), axis, size, group, std::move(blocks), true});
  };

  for (std::size_t k = 0; k < network_.image_points.size(); ++k) {
    const ImagePointObservation& o = network_.image_points[k];
    const int image = image_index_.at(o.image_id);
    const int camera = CameraOfImage(image);
    std::vector<int> blocks = {PoseBlock(image)};
    if (FoldedImage(camera) != image) blocks.push_back(IntrinsicsBlock(camera));
    blocks.push_back(PointBlock(point_index_.at(o.point_id)));
    add(ObservationKind::kImagePoint, k, 0, 2, camera, std::move(blocks));
  }
  for (std::size_t k = 0; k < network_.control.size(); ++k) {
    const ControlPoint& control = network_.control[k];
    if (control.check_only) continue;
    for (int axis = 0; axis < 3; ++axis) {
      const double sigma = control.sigma_m[axis];
      if (!(sigma > 0.0) || !std::isfinite(sigma)) continue;
      add(ObservationKind::kControl, k, axis, 1, control_group,
          {PointBlock(point_index_.at(control.point_id))});
    }
  }
  for (std::size_t k = 0; k < network_.distances.size(); ++k) {
    const DistanceObservation& d = network_.distances[k];
    add(ObservationKind::kDistance, k, 0, 1, control_group + 1,
        {PointBlock(point_index_.at(d.point_a)), PointBlock(point_index_.at(d.point_b))});
  }
  for (std::size_t k = 0; k < network_.theodolite.size(); ++k) {
    const TheodoliteObservation& t = network_.theodolite[k];
    const std::size_t station = static_cast<std::size_t>(station_index_.at(t.station_id));
    add(ObservationKind::kDirection, k, 0, 2, control_group + 2,
        {PointBlock(station_point_[station]), PointBlock(point_index_.at(t.target_id)),
         OrientationBlock(static_cast<int>(station))});
  }
  group_factors_.assign(group_names_.size(), 1.0);
}

int AdjustmentModel::PointIndex(const std::string& id) const {
  return Resolve(point_index_, id, "point id", "points");
}

std::vector<int> AdjustmentModel::ImageCounts() const {
  std::vector<int> counts(network_.points.size(), 0);
  for (const ObservationBlock& o : observations_) {
    if (o.active && o.kind == ObservationKind::kImagePoint) {
      ++counts[static_cast<std::size_t>(blocks_[static_cast<std::size_t>(o.blocks.back())].owner)];
    }
  }
  return counts;
}

std::string AdjustmentModel::CoordinateName(int b, int k) const {
  const ParameterBlock& block = blocks_[static_cast<std::size_t>(b)];
  const std::size_t owner = static_cast<std::size_t>(block.owner);
  switch (block.kind) {
    case BlockKind::kPose:
      if (k < 3) {
        return fmt::format("image {} rotation about camera {}", network_.images[owner].id,
                           kAxisNames[k]);
      }
      if (k < 6)
        return fmt::format("image {} centre {}", network_.images[owner].id, kAxisNames[k - 3]);
      return fmt::format(
          "camera {} {}", network_.cameras[static_cast<std::size_t>(camera_of_image_[owner])].id,
          Model::ParameterName(
              static_cast<Model::Parameter>(block.free_indices[static_cast<std::size_t>(k - 6)])));
    case BlockKind::kIntrinsics:
      return fmt::format("camera {} {}", network_.cameras[owner].id,
                         Model::ParameterName(static_cast<Model::Parameter>(
                             block.free_indices[static_cast<std::size_t>(k)])));
    case BlockKind::kPoint:
      return fmt::format("point {} {}", network_.points[owner].id,
                         kAxisNames[block.free_indices[static_cast<std::size_t>(k)]]);
    case BlockKind::kOrientation:
      return fmt::format("station {} orientation", network_.stations[owner].id);
  }
  return "?";
}

std::string AdjustmentModel::Describe(const ObservationBlock& o) const {
  const std::size_t i = static_cast<std::size_t>(o.index);
  switch (o.kind) {
    case ObservationKind::kImagePoint:
      return fmt::format("image point {} in image {}", network_.image_points[i].point_id,
                         network_.image_points[i].image_id);
    case ObservationKind::kControl:
      return fmt::format("control {} {}", network_.control[i].point_id, kAxisNames[o.axis]);
    case ObservationKind::kDistance:
      return fmt::format("distance {}–{}", network_.distances[i].point_a,
                         network_.distances[i].point_b);
    case ObservationKind::kDirection:
    case ObservationKind::kZenithAngle:
      return fmt::format("direction and zenith angle {} → {}", network_.theodolite[i].station_id,
                         network_.theodolite[i].target_id);
  }
  return "?";
}

double AdjustmentModel::Sigma(const ObservationBlock& o, int k) const {
  const std::size_t i = static_cast<std::size_t>(o.index);
  const double factor = group_factors_[static_cast<std::size_t>(o.group)];
  switch (o.kind) {
    case ObservationKind::kImagePoint:
      return network_.image_points[i].sigma_m * factor;
    case ObservationKind::kControl:
      return network_.control[i].sigma_m[o.axis] * factor;
    case ObservationKind::kDistance:
      return network_.distances[i].sigma_m * factor;
    case ObservationKind::kDirection:
    case ObservationKind::kZenithAngle:
      return (k == 0 ? network_.theodolite[i].sigma_direction_rad
                     : network_.theodolite[i].sigma_zenith_rad) *
             factor;
  }
  return 0.0;
}

ceres::CostFunction* AdjustmentModel::MakeCost(const ObservationBlock& o) const {
  const std::size_t i = static_cast<std::size_t>(o.index);
  switch (o.kind) {
    case ObservationKind::kImagePoint:
      if (o.blocks.size() == 2) {
        return new ImagePointWithIntrinsicsCost(network_.image_points[i].point_in_image_m,
                                                Sigma(o, 0));
      }
      return new ImagePointCost(network_.image_points[i].point_in_image_m, Sigma(o, 0));
    case ObservationKind::kControl:
      return new ControlCoordinateCost(o.axis, network_.control[i].point_in_world[o.axis],
                                       Sigma(o, 0));
    case ObservationKind::kDistance:
      return new DistanceCost(network_.distances[i].distance_m, Sigma(o, 0));
    case ObservationKind::kDirection:
    case ObservationKind::kZenithAngle:
      return new TheodoliteCost(network_.theodolite[i].direction_rad,
                                network_.theodolite[i].zenith_angle_rad, Sigma(o, 0), Sigma(o, 1));
  }
  return nullptr;
}

Equations AdjustmentModel::BuildEquations() const {
  Equations equations;
  equations.costs.resize(observations_.size());
  equations.manifolds.resize(blocks_.size());
  equations.ambient_sizes.assign(blocks_.size(), 0);
  for (std::size_t k = 0; k < observations_.size(); ++k) {
    const ObservationBlock& o = observations_[k];
    if (!o.active) continue;
    equations.costs[k].reset(MakeCost(o));
    const std::vector<int32_t>& sizes = equations.costs[k]->parameter_block_sizes();
    for (std::size_t j = 0; j < o.blocks.size(); ++j) {
      equations.ambient_sizes[static_cast<std::size_t>(o.blocks[j])] = sizes[j];
    }
  }
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const int ambient = equations.ambient_sizes[b];
    const ParameterBlock& block = blocks_[b];
    if (ambient == 0 || block.tangent_size == 0) continue;
    const auto held = [&block](int size) {
      std::vector<int> constant;
      for (int a = 0; a < size; ++a) {
        if (std::find(block.free_indices.begin(), block.free_indices.end(), a) ==
            block.free_indices.end()) {
          constant.push_back(a);
        }
      }
      return constant;
    };
    if (block.kind == BlockKind::kPose) {
      using Pose =
          ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;
      using PoseWithIntrinsics =
          ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>,
                                 ceres::SubsetManifold>;
      if (ambient == kPoseSize) {
        equations.manifolds[b] = std::make_unique<Pose>();
      } else {
        equations.manifolds[b] = std::make_unique<PoseWithIntrinsics>(
            ceres::EigenQuaternionManifold{}, ceres::EuclideanManifold<3>{},
            ceres::SubsetManifold(Model::kNumParameters, held(Model::kNumParameters)));
      }
    } else if (static_cast<int>(block.free_indices.size()) < ambient) {
      equations.manifolds[b] = std::make_unique<ceres::SubsetManifold>(ambient, held(ambient));
    }
  }
  return equations;
}

bool Equations::Residuals(const AdjustmentModel& model, std::size_t observation,
                          std::vector<const double*>* parameters, double* residuals) const {
  parameters->clear();
  for (const int b : model.observations()[observation].blocks) {
    parameters->push_back(model.blocks()[static_cast<std::size_t>(b)].data);
  }
  const ceres::CostFunction& cost = *costs[observation];
  return cost.Evaluate(parameters->data(), residuals, nullptr) &&
         std::all_of(residuals, residuals + cost.num_residuals(),
                     [](double r) { return std::isfinite(r); });
}

std::unique_ptr<ceres::Problem> AdjustmentModel::BuildProblem(
    const Equations& equations, const ceres::LossFunction* loss) const {
  ceres::Problem::Options problem_options;
  // The equations own the cost functions and manifolds; the loss is the caller's.
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(problem_options);
  std::vector<double*> parameters;
  for (std::size_t k = 0; k < observations_.size(); ++k) {
    if (!equations.Active(k)) continue;
    parameters.clear();
    for (const int b : observations_[k].blocks) {
      parameters.push_back(blocks_[static_cast<std::size_t>(b)].data);
    }
    problem->AddResidualBlock(equations.costs[k].get(), const_cast<ceres::LossFunction*>(loss),
                              parameters);
  }
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (equations.ambient_sizes[b] == 0) continue;
    if (blocks_[b].tangent_size == 0) {
      problem->SetParameterBlockConstant(blocks_[b].data);
    } else if (equations.manifolds[b] != nullptr) {
      problem->SetManifold(blocks_[b].data, equations.manifolds[b].get());
    }
  }
  return problem;
}

Rigid3d AdjustmentModel::CamFromWorld(int image) const {
  const std::size_t i = static_cast<std::size_t>(image);
  const Eigen::Quaterniond rotation(Eigen::Map<const Eigen::Vector4d>(images_[i].data()));
  return Rigid3d::FromRotationAndCentre(rotation.normalized(),
                                        Eigen::Map<const Eigen::Vector3d>(images_[i].data() + 4));
}

Eigen::Vector3d AdjustmentModel::Point(int point) const {
  return Eigen::Map<const Eigen::Vector3d>(points_[static_cast<std::size_t>(point)].data());
}

camera::CollinearityModel AdjustmentModel::CameraModel(int camera) const {
  const int image = FoldedImage(camera);
  if (image < 0) return camera::CollinearityModel(intrinsics_[static_cast<std::size_t>(camera)]);
  Model::ParameterVector parameters;
  const double* folded = images_[static_cast<std::size_t>(image)].data() + kPoseSize;
  std::copy(folded, folded + Model::kNumParameters, parameters.begin());
  return camera::CollinearityModel(parameters);
}

double AdjustmentModel::Orientation(int station) const {
  return orientations_[static_cast<std::size_t>(station)];
}

void AdjustmentModel::ApplySimilarity(const Eigen::Vector3d& centroid, double scale,
                                      const Eigen::Matrix3d& rotation,
                                      const Eigen::Vector3d& shift) {
  const auto move = [&](double* x) {
    Eigen::Map<Eigen::Vector3d> point(x);
    point = centroid + scale * rotation * (point - centroid) + shift;
  };
  for (std::size_t p = 0; p < points_.size(); ++p) move(points_[p].data());
  const Eigen::Quaterniond world_rotation(rotation);
  for (std::size_t i = 0; i < images_.size(); ++i) {
    move(images_[i].data() + 4);
    Eigen::Map<Eigen::Quaterniond> q(images_[i].data());
    // R_cam_from_world' = R_cam_from_world · rotationᵀ.
    q = (q * world_rotation.conjugate()).normalized();
  }
  // A rotation about the vertical by θ turns every azimuth by −θ; the circle turns with it.
  const double vertical_turn = std::atan2(rotation(1, 0), rotation(0, 0));
  for (double& orientation : orientations_) orientation -= vertical_turn;
}

}  // namespace rtcal::adjust::internal
