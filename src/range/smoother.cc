#include "range/smoother.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <fmt/format.h>

#include "rtcal/core/error.h"

#include "range/time_checks.h"

namespace rtcal::range {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// Per-axis transition and process noise of the motion model over `dt`, then spread over the
// three axes: state order (p_e, p_n, p_u, v_e, …, a_e, …).
void Model(MotionModel model, double q, double dt, Matrix& f, Matrix& process) {
  const int order = model == MotionModel::kConstantVelocity ? 2 : 3;
  Eigen::Matrix3d f1 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d q1 = Eigen::Matrix3d::Zero();
  if (order == 2) {
    f1(0, 1) = dt;
    // White-noise acceleration of spectral density q (Bar-Shalom, Li & Kirubarajan 2001, 6.2.2).
    q1.topLeftCorner<2, 2>() << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  } else {
    f1 << 1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
    // White-noise jerk of spectral density q (ibid. 6.2.3).
    const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
    q1 << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0, dt4 / 8.0, dt3 / 3.0, dt2 / 2.0, dt3 / 6.0, dt2 / 2.0,
        dt;
  }
  q1 *= q;
  const int n = 3 * order;
  f = Matrix::Zero(n, n);
  process = Matrix::Zero(n, n);
  for (int i = 0; i < order; ++i) {
    for (int j = 0; j < order; ++j) {
      f.block<3, 3>(3 * i, 3 * j) = f1(i, j) * Eigen::Matrix3d::Identity();
      process.block<3, 3>(3 * i, 3 * j) = q1(i, j) * Eigen::Matrix3d::Identity();
    }
  }
}

Matrix Symmetric(const Matrix& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

SmoothedTrack SmoothTrack(const Track& track, const SmoothingOptions& options) {
  const std::vector<TrackPoint>& points = track.points;
  if (points.size() < 2) {
    throw InvalidArgumentError("track.points", "at least 2 points to smooth",
                               fmt::format("{}", points.size()));
  }
  if (!(options.process_noise > 0.0) || !std::isfinite(options.process_noise)) {
    throw InvalidArgumentError("process_noise", "> 0", fmt::format("{}", options.process_noise));
  }
  std::vector<double> times;
  for (const TrackPoint& p : points) times.push_back(p.time_s);
  CheckStrictlyIncreasing(times, "track point times");

  const int order = options.model == MotionModel::kConstantVelocity ? 2 : 3;
  const int n = 3 * order;
  Matrix h = Matrix::Zero(3, n);
  h.leftCols<3>().setIdentity();
  const std::size_t count = points.size();
  std::vector<Vector> predicted_state(count), filtered_state(count);
  std::vector<Matrix> predicted_cov(count), filtered_cov(count), transition(count);

  // A diffuse start at the first position: σ of 10 km, 10 km/s and 1 km/s², far beyond any
  // target, so that the prior does not pull.
  Vector x = Vector::Zero(n);
  x.head<3>() = points[0].position_in_site;
  Matrix p = Matrix::Zero(n, n);
  p.diagonal().head<6>().setConstant(1e8);
  if (order == 3) p.diagonal().segment<3>(6).setConstant(1e6);
  for (std::size_t k = 0; k < count; ++k) {
    if (k > 0) {
      Matrix process;
      Model(options.model, options.process_noise, points[k].time_s - points[k - 1].time_s,
            transition[k], process);
      x = transition[k] * x;
      p = Symmetric(transition[k] * p * transition[k].transpose() + process);
    }
    predicted_state[k] = x;
    predicted_cov[k] = p;
    // The filter sees only the random part of each epoch's covariance; the constant errors are
    // the same from epoch to epoch and are added back below.
    const Eigen::Matrix3d measurement_cov =
        points[k].smoothing_covariance_m2.isZero(0.0)
            ? Eigen::Matrix3d(points[k].covariance_m2 - points[k].systematic_covariance_m2)
            : points[k].smoothing_covariance_m2;
    const Matrix innovation_cov = h * p * h.transpose() + measurement_cov;
    const Matrix gain = p * h.transpose() * innovation_cov.ldlt().solve(Matrix::Identity(3, 3));
    x += gain * (points[k].position_in_site - h * x);
    const Matrix joseph = Matrix::Identity(n, n) - gain * h;  // Joseph form keeps P positive
    p = Symmetric(joseph * p * joseph.transpose() + gain * measurement_cov * gain.transpose());
    filtered_state[k] = x;
    filtered_cov[k] = p;
  }
  // Rauch–Tung–Striebel backward pass.
  std::vector<Vector> state(count);
  std::vector<Matrix> cov(count);
  state[count - 1] = filtered_state[count - 1];
  cov[count - 1] = filtered_cov[count - 1];
  for (std::size_t k = count - 1; k-- > 0;) {
    const Matrix smoother_gain = filtered_cov[k] * transition[k + 1].transpose() *
                                 predicted_cov[k + 1].ldlt().solve(Matrix::Identity(n, n));
    state[k] = filtered_state[k] + smoother_gain * (state[k + 1] - predicted_state[k + 1]);
    cov[k] = Symmetric(filtered_cov[k] + smoother_gain * (cov[k + 1] - predicted_cov[k + 1]) *
                                             smoother_gain.transpose());
  }
  SmoothedTrack result;
  result.model = options.model;
  result.process_noise = options.process_noise;
  for (std::size_t k = 0; k < count; ++k) {
    SmoothedPoint s;
    s.time_s = points[k].time_s;
    s.position_in_site = state[k].head<3>();
    s.velocity_in_site = state[k].segment<3>(3);
    if (order == 3) s.acceleration_in_site = state[k].segment<3>(6);
    s.systematic_covariance_m2 = points[k].systematic_covariance_m2;
    s.covariance_m2 = cov[k].topLeftCorner<3, 3>() + s.systematic_covariance_m2;
    s.velocity_covariance_m2_s2 = cov[k].block<3, 3>(3, 3);
    s.mean_range_m = points[k].mean_range_m;
    result.points.push_back(s);
  }
  return result;
}

}  // namespace rtcal::range
