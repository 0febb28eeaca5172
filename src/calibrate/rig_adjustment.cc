// The rig adjustment: a least-squares problem of its own on Ceres, because adjust::Network has
// no rig constraint (one pose shared by an image of every exposure). Its observations, sigmas
// and camera model are those of the cameras' own adjustments.

#include "rig_adjustment.h"

#include <array>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::calibrate {
namespace {

using Model = camera::CollinearityModel;

// A board corner seen by a camera of the rig in one exposure. Parameters: the camera's 10
// interior parameters, the exposure's ref_from_board (rotation vector, translation) and, for a
// camera other than the reference, its cam_from_ref as (δ, t) with R = exp([δ]×)·R0.
struct RigReprojectionError {
  Eigen::Vector3d corner_in_board;
  Eigen::Vector2d observed_m;
  double sigma_m = 1.0;
  Eigen::Matrix3d start_rotation = Eigen::Matrix3d::Identity();  // R0
  // The interior parameters are estimated divided by these (c, x0, y0 in units of the start c,
  // the distortion coefficients times its powers): columns of one size, so that the covariance's
  // decomposition is not lost to a condition number of 10⁴⁰ (K3 is of order c⁻⁶).
  std::array<double, Model::kNumParameters> scale{};

  template <typename T>
  bool Project(const T* scaled, const T* ref_from_board, const T* cam_from_ref, T* residual) const {
    T intrinsics[Model::kNumParameters];
    for (int i = 0; i < Model::kNumParameters; ++i) intrinsics[i] = scaled[i] * T(scale[i]);
    const T corner[3] = {T(corner_in_board.x()), T(corner_in_board.y()), T(corner_in_board.z())};
    T in_ref[3];
    ceres::AngleAxisRotatePoint(ref_from_board, corner, in_ref);
    for (int i = 0; i < 3; ++i) in_ref[i] += ref_from_board[3 + i];
    T in_cam[3] = {in_ref[0], in_ref[1], in_ref[2]};
    if (cam_from_ref != nullptr) {
      T rotated[3];
      for (int i = 0; i < 3; ++i) {
        rotated[i] = T(start_rotation(i, 0)) * in_ref[0] + T(start_rotation(i, 1)) * in_ref[1] +
                     T(start_rotation(i, 2)) * in_ref[2];
      }
      ceres::AngleAxisRotatePoint(cam_from_ref, rotated, in_cam);
      for (int i = 0; i < 3; ++i) in_cam[i] += cam_from_ref[3 + i];
    }
    T xy[2];
    if (!Model::ImageFromCam(intrinsics, in_cam, xy)) return false;
    residual[0] = (xy[0] - T(observed_m.x())) / T(sigma_m);
    residual[1] = (xy[1] - T(observed_m.y())) / T(sigma_m);
    return true;
  }
};

struct ReferenceError : RigReprojectionError {
  template <typename T>
  bool operator()(const T* intrinsics, const T* ref_from_board, T* residual) const {
    return Project<T>(intrinsics, ref_from_board, nullptr, residual);
  }
  static ceres::CostFunction* Create(ReferenceError e) {
    return new ceres::AutoDiffCostFunction<ReferenceError, 2, 10, 6>(new ReferenceError(e));
  }
};

struct OtherCameraError : RigReprojectionError {
  template <typename T>
  bool operator()(const T* intrinsics, const T* ref_from_board, const T* cam_from_ref,
                  T* residual) const {
    return Project<T>(intrinsics, ref_from_board, cam_from_ref, residual);
  }
  static ceres::CostFunction* Create(OtherCameraError e) {
    return new ceres::AutoDiffCostFunction<OtherCameraError, 2, 10, 6, 6>(new OtherCameraError(e));
  }
};

Eigen::Matrix<double, 6, 1> PoseVector(const Rigid3d& pose) {
  const Eigen::AngleAxisd aa(pose.rotation.normalized());
  Eigen::Matrix<double, 6, 1> v;
  v << aa.axis() * aa.angle(), pose.translation;
  return v;
}

double RotationAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd((a * b.conjugate()).normalized()).angle();
}

}  // namespace

RigResult AdjustRig(const std::vector<CameraViews>& views, const std::vector<CameraResult>& cameras,
                    std::vector<std::string>* warnings, const Reporter& reporter) {
  const std::size_t n_cameras = cameras.size();
  std::size_t n_exposures = 0;
  for (const CameraViews& v : views) n_exposures = std::max(n_exposures, v.views.size());
  // Each camera's adjusted board poses by exposure.
  std::vector<std::map<int, Rigid3d>> pose_of(n_cameras);
  for (std::size_t c = 0; c < n_cameras; ++c) {
    for (std::size_t i = 0; i < cameras[c].adjustment.images.size(); ++i) {
      pose_of[c][cameras[c].view_of_image[i]] = cameras[c].adjustment.images[i].cam_from_world;
    }
  }
  RigResult result;
  result.reference_id = cameras[0].id;
  // Start of cam_from_ref: the first exposure both saw; exposures that disagree with it by more
  // than 10° (a chessboard detected the other way round) are left out of that camera.
  std::vector<Rigid3d> start(n_cameras);
  std::vector<bool> in_rig(n_cameras, true);
  std::vector<std::set<int>> left_out(n_cameras);
  for (std::size_t c = 1; c < n_cameras; ++c) {
    bool have = false;
    for (const auto& [k, pose] : pose_of[c]) {
      const auto ref = pose_of[0].find(k);
      if (ref == pose_of[0].end()) continue;
      const Rigid3d relative = pose * ref->second.Inverse();
      if (!have) {
        start[c] = relative;
        have = true;
      } else if (RotationAngle(relative.rotation, start[c].rotation) > 10.0 * M_PI / 180.0) {
        left_out[c].insert(k);
        Warn(reporter, warnings,
             fmt::format("rig: exposure {} of camera {} left out: its board pose disagrees with "
                         "the other exposures' by {:.0f}°",
                         views[c].views[k].image_id, cameras[c].id,
                         RotationAngle(relative.rotation, start[c].rotation) * 180.0 / M_PI));
      }
    }
    if (!have) {
      in_rig[c] = false;
      Warn(reporter, warnings,
           fmt::format("rig: camera {} never saw the board together with {}: left out of the rig",
                       cameras[c].id, cameras[0].id));
    }
  }
  // Board pose per exposure, in the reference camera: its own, else through the first other.
  std::map<int, Eigen::Matrix<double, 6, 1>> board_pose;
  for (std::size_t k = 0; k < n_exposures; ++k) {
    const int e = static_cast<int>(k);
    if (pose_of[0].count(e) != 0) {
      board_pose[e] = PoseVector(pose_of[0].at(e));
      continue;
    }
    for (std::size_t c = 1; c < n_cameras; ++c) {
      if (in_rig[c] && pose_of[c].count(e) != 0 && left_out[c].count(e) == 0) {
        board_pose[e] = PoseVector(start[c].Inverse() * pose_of[c].at(e));
        break;
      }
    }
  }

  ceres::Problem problem;
  std::vector<std::array<double, 10>> intrinsics(n_cameras);
  std::vector<std::array<double, 10>> scales(n_cameras);
  std::vector<Eigen::Matrix<double, 6, 1>> rig(n_cameras, Eigen::Matrix<double, 6, 1>::Zero());
  std::vector<double> block_sigma_px;  // per residual block
  int points = 0;
  for (std::size_t c = 0; c < n_cameras; ++c) {
    if (!in_rig[c]) continue;
    const CameraResult& cam = cameras[c];
    const Model::ParameterVector& start_intrinsics = cam.adjustment.cameras[0].model.parameters();
    const double c0 = start_intrinsics[Model::kC];
    const std::array<double, Model::kNumParameters> scale = ParameterScale(c0);
    scales[c] = scale;
    for (int i = 0; i < Model::kNumParameters; ++i) {
      intrinsics[c][i] = start_intrinsics[i] / scale[i];
    }
    rig[c].tail<3>() = start[c].translation;
    const Eigen::Matrix3d r0 = start[c].rotation.normalized().toRotationMatrix();
    std::map<std::string, int> view_of;
    for (std::size_t i = 0; i < cam.network.images.size(); ++i) {
      view_of[cam.network.images[i].id] = cam.view_of_image[i];
    }
    std::map<std::string, Eigen::Vector3d> corner_of;
    for (const auto& p : cam.network.points) corner_of[p.id] = p.point_in_world;
    for (const adjust::Residual& r : cam.adjustment.residuals) {
      if (r.kind != adjust::ObservationKind::kImagePoint || r.component != 0) continue;
      const adjust::ImagePointObservation& o = cam.network.image_points[r.index];
      const int e = view_of.at(o.image_id);
      if (left_out[c].count(e) != 0 || board_pose.count(e) == 0) continue;
      RigReprojectionError base{corner_of.at(o.point_id), o.point_in_image_m, o.sigma_m, r0, scale};
      if (c == 0) {
        problem.AddResidualBlock(ReferenceError::Create({base}), nullptr, intrinsics[c].data(),
                                 board_pose[e].data());
      } else {
        problem.AddResidualBlock(OtherCameraError::Create({base}), nullptr, intrinsics[c].data(),
                                 board_pose[e].data(), rig[c].data());
      }
      block_sigma_px.push_back(cam.sigma_px);
      ++points;
    }
    std::vector<int> fixed;
    const auto& free = cam.adjustment.cameras[0].free_parameters;
    for (int p = 0; p < Model::kNumParameters; ++p) {
      if (std::find(free.begin(), free.end(), p) == free.end()) fixed.push_back(p);
    }
    if (!fixed.empty()) {
      problem.SetManifold(intrinsics[c].data(), new ceres::SubsetManifold(10, fixed));
    }
    result.unknowns += static_cast<int>(free.size()) + (c == 0 ? 0 : 6);
  }
  result.unknowns += 6 * static_cast<int>(board_pose.size());
  result.exposures = static_cast<int>(board_pose.size());
  result.observations = 2 * points;

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    throw SolveError("rig adjustment failed: " + summary.message);
  }
  result.termination = summary.message;
  const int redundancy = result.observations - result.unknowns;
  result.sigma0 = redundancy > 0 ? std::sqrt(2.0 * summary.final_cost / redundancy) : 0.0;

  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t c = 1; c < n_cameras; ++c) {
    if (in_rig[c]) blocks.emplace_back(rig[c].data(), rig[c].data());
  }
  if (!blocks.empty() && !covariance.Compute(blocks, &problem)) {
    throw SolveError("rig adjustment: the relative poses' covariance is singular");
  }
  for (std::size_t c = 0; c < n_cameras; ++c) {
    Model::ParameterVector adjusted = cameras[c].adjustment.cameras[0].model.parameters();
    if (in_rig[c]) {
      for (int i = 0; i < Model::kNumParameters; ++i) adjusted[i] = intrinsics[c][i] * scales[c][i];
    }
    result.models.emplace_back(adjusted);
    if (c == 0 || !in_rig[c]) continue;
    RigCameraResult camera;
    camera.id = cameras[c].id;
    camera.cam_from_ref.rotation =
        (RotationFromVector(rig[c].head<3>()) * start[c].rotation).normalized();
    camera.cam_from_ref.translation = rig[c].tail<3>();
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> block;
    covariance.GetCovarianceBlock(rig[c].data(), rig[c].data(), block.data());
    // About the adjusted rotation: for the small δ of a converged solution exp([δ]×) is the
    // identity to first order, so the covariance of δ is that of the perturbation of R.
    camera.covariance = block * (result.sigma0 * result.sigma0);
    for (const auto& [e, pose] : pose_of[c]) {
      camera.exposures += (pose_of[0].count(e) != 0 && left_out[c].count(e) == 0) ? 1 : 0;
    }
    result.cameras.push_back(camera);
  }
  // RMS in pixels over every observation at the solution: the whitened residuals (in the order
  // the blocks were added) times their camera's sigma in pixels (square pixels).
  std::vector<double> residuals;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &residuals, nullptr, nullptr);
  double total = 0.0;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    total += std::pow(residuals[i] * block_sigma_px[i / 2], 2);
  }
  result.rms_px = points > 0 ? std::sqrt(total / points) : 0.0;
  return result;
}

}  // namespace rtcal::calibrate
