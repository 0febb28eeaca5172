#include "rtcal/surface/paraboloid.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"

#include "paraboloid_model.h"
#include "studentized.h"

namespace rtcal::surface {
namespace {

using internal::DeviationInDish;
using internal::RotateIntoDish;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// One point's weighted residual. Parameters: the vertex offset in the starting dish frame (3), the
// tilts (2) and the focal length (1). The point is stored in the starting dish frame.
struct ParaboloidError {
  ParaboloidError(const Eigen::Vector3d& point_in_start, double sqrt_weight,
                  ParaboloidResidual kind)
      : point_(point_in_start), sqrt_weight_(sqrt_weight), kind_(kind) {}

  template <typename T>
  bool operator()(const T* vertex, const T* tilts, const T* focal, T* residual) const {
    const T offset[3] = {T(point_[0]) - vertex[0], T(point_[1]) - vertex[1],
                         T(point_[2]) - vertex[2]};
    T dish[3];
    RotateIntoDish(tilts, offset, dish);
    const auto d = DeviationInDish(dish[0], dish[1], dish[2], focal[0]);
    residual[0] = T(sqrt_weight_) * (kind_ == ParaboloidResidual::kNormal ? d.normal : d.axial);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& point_in_start, double sqrt_weight,
                                     ParaboloidResidual kind) {
    return new ceres::AutoDiffCostFunction<ParaboloidError, 1, 3, 2, 1>(
        new ParaboloidError(point_in_start, sqrt_weight, kind));
  }

  Eigen::Vector3d point_;
  double sqrt_weight_;
  ParaboloidResidual kind_;
};

// The starting frame: a plane fit gives the axis (a shallow dish is nearly flat), oriented so the
// dish opens towards +z; a linear fit of z = c r² + b·(x, y) + d in that frame gives f and vertex.
Paraboloid InitialParaboloid(const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(n);
  Eigen::MatrixXd centred(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) centred.row(i) = (points[i] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::Vector3d spread = svd.singularValues();
  if (spread[1] <= 1e-9 * spread[0]) {
    throw GeometryError("the surface points are collinear: they do not determine a paraboloid");
  }
  Eigen::Matrix3d frame = svd.matrixV();
  if (frame.determinant() < 0) frame.col(1) = -frame.col(1);

  auto fit_in = [&](const Eigen::Matrix3d& start_from_data_t) {
    Eigen::MatrixXd design(n, 4);
    Eigen::VectorXd heights(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = start_from_data_t.transpose() * (points[i] - centroid);
      design.row(i) << q.x() * q.x() + q.y() * q.y(), q.x(), q.y(), 1.0;
      heights[i] = q.z();
    }
    return Eigen::Vector4d(design.colPivHouseholderQr().solve(heights));
  };
  Eigen::Vector4d c = fit_in(frame);
  if (c[0] < 0) {  // opens towards −z: turn the frame over (x and z negated keeps it right-handed)
    frame.col(0) = -frame.col(0);
    frame.col(2) = -frame.col(2);
    c = fit_in(frame);
  }
  if (!(c[0] > 0) || !std::isfinite(c[0])) {
    throw GeometryError(
        "the surface points are coplanar (no curvature): they do not determine a paraboloid");
  }
  const double x0 = -c[1] / (2 * c[0]);
  const double y0 = -c[2] / (2 * c[0]);
  const double z0 = c[3] - c[0] * (x0 * x0 + y0 * y0);
  Paraboloid start;
  start.data_from_dish = frame;
  start.vertex_m = centroid + frame * Eigen::Vector3d(x0, y0, z0);
  start.focal_length_m = 1 / (4 * c[0]);
  return start;
}

// Everything one least-squares round needs and produces.
struct Round {
  double vertex[3] = {0, 0, 0};
  double tilts[2] = {0, 0};
  double focal = 1;
};

Paraboloid ToParaboloid(const Paraboloid& start, const Round& round) {
  Paraboloid out;
  // R = Ry(tilt_y) Rx(tilt_x): start ← dish.
  const double cx = std::cos(round.tilts[0]), sx = std::sin(round.tilts[0]);
  const double cy = std::cos(round.tilts[1]), sy = std::sin(round.tilts[1]);
  Eigen::Matrix3d rx, ry;
  rx << 1, 0, 0, 0, cx, -sx, 0, sx, cx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  out.data_from_dish = start.data_from_dish * ry * rx;
  out.vertex_m =
      start.vertex_m +
      start.data_from_dish * Eigen::Vector3d(round.vertex[0], round.vertex[1], round.vertex[2]);
  out.focal_length_m = round.focal;
  return out;
}

}  // namespace

double IlluminationTaper::Amplitude(double radius_m, double aperture_radius_m_resolved) const {
  if (IsUniform()) return 1.0;
  const double pedestal = std::pow(10.0, -edge_taper_db / 20.0);
  const double u = std::min(1.0, radius_m / aperture_radius_m_resolved);
  return pedestal + (1 - pedestal) * std::pow(1 - u * u, exponent);
}

const char* ParaboloidParameterName(int parameter) {
  static constexpr const char* kNames[] = {"vertex_x", "vertex_y", "vertex_z",
                                           "tilt_x",   "tilt_y",   "focal_length"};
  return parameter >= 0 && parameter < kParaboloidParameters ? kNames[parameter] : "unknown";
}

SurfaceDeviation DeviationFrom(const Paraboloid& paraboloid, const Eigen::Vector3d& point_in_data) {
  const Eigen::Vector3d dish = paraboloid.ToDish(point_in_data);
  const auto d = DeviationInDish(dish.x(), dish.y(), dish.z(), paraboloid.focal_length_m);
  return {d.axial, d.normal, d.half_path, std::hypot(dish.x(), dish.y())};
}

namespace {

// The state after one least-squares solve over the active points.
struct Solution {
  std::vector<double> residuals;         // weighted, every point
  std::vector<Vector6d> rows;            // weighted Jacobian rows (free columns), every point
  Matrix6d cofactor = Matrix6d::Zero();  // N⁻¹ over the free parameters
  double weighted_square_sum = 0;
  int used = 0;
  int iterations = 0;
};

// Everything fixed for a whole fit: the points in the starting frame, weights and held parameters.
class ParaboloidProblem {
 public:
  ParaboloidProblem(const MeasuredPoints& points, const ParaboloidFitOptions& options)
      : points_(points), options_(options) {
    free_.fill(true);
    if (options.fix_lateral_shift) free_[kVertexX] = free_[kVertexY] = false;
    if (options.fix_tilts) free_[kTiltX] = free_[kTiltY] = false;
    if (options.fixed_focal_length_m) free_[kFocalLength] = false;
    for (int k = 0; k < 6; ++k)
      if (free_[k]) columns_.push_back(k);
    positions_.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      positions_[i] = points[i].position_m;
      if (!positions_[i].allFinite()) {
        throw InvalidArgumentError(fmt::format("point '{}' position", points[i].id), "finite",
                                   "a non-finite coordinate");
      }
    }
    if (static_cast<int>(points.size()) < Unknowns() + 1) {
      throw GeometryError(
          fmt::format("a paraboloid fit with {} free parameters needs at least {} points, got {}",
                      Unknowns(), Unknowns() + 1, points.size()));
    }
    start_ = options.initial ? *options.initial : InitialParaboloid(positions_);
    round_.focal =
        options.fixed_focal_length_m ? *options.fixed_focal_length_m : start_.focal_length_m;
    double max_radius = 0;
    for (const auto& p : positions_) {
      in_start_.push_back(start_.ToDish(p));
      max_radius = std::max(max_radius, std::hypot(in_start_.back().x(), in_start_.back().y()));
    }
    aperture_ = options.taper.aperture_radius_m > 0 ? options.taper.aperture_radius_m : max_radius;
    sqrt_weights_.assign(points.size(), 1.0);
  }

  int Size() const { return static_cast<int>(points_.size()); }
  int Unknowns() const { return static_cast<int>(columns_.size()); }
  const std::array<bool, 6>& Free() const { return free_; }
  Paraboloid Current() const { return ToParaboloid(start_, round_); }
  const Eigen::Vector3d& Position(int i) const { return positions_[i]; }
  double Weight(int i) const { return sqrt_weights_[i] * sqrt_weights_[i]; }

  // Weights from the current model: taper × 1/σ² along the minimised direction.
  void UpdateWeights() {
    const Paraboloid current = Current();
    for (int i = 0; i < Size(); ++i) {
      const Eigen::Vector3d dish = current.ToDish(positions_[i]);
      const double radius = std::hypot(dish.x(), dish.y());
      double weight = options_.taper.Amplitude(radius, aperture_);
      const auto& covariance = points_[i].covariance_m2;
      if (options_.use_point_covariances && covariance) {
        Eigen::Vector3d direction = current.Axis();
        if (options_.minimise == ParaboloidResidual::kNormal && radius > 0) {
          const double slope = radius / (2 * current.focal_length_m);
          const Eigen::Vector3d radial(dish.x() / radius, dish.y() / radius, 0);
          direction =
              current.data_from_dish * (Eigen::Vector3d(0, 0, 1) - slope * radial).normalized();
        }
        const double variance = direction.dot(*covariance * direction);
        if (!(variance > 0)) {
          throw InvalidArgumentError(fmt::format("point '{}' covariance", points_[i].id),
                                     "positive variance along the surface normal",
                                     fmt::format("{}", variance));
        }
        weight /= variance;
      }
      sqrt_weights_[i] = std::sqrt(weight);
    }
  }

  // Least squares over the active points (with `loss_scale` > 0: Cauchy loss of that scale).
  Solution Solve(const std::vector<bool>& active, double loss_scale) {
    ceres::Problem problem;
    for (int i = 0; i < Size(); ++i) {
      if (!active[i]) continue;
      problem.AddResidualBlock(
          ParaboloidError::Create(in_start_[i], sqrt_weights_[i], options_.minimise),
          loss_scale > 0 ? new ceres::CauchyLoss(loss_scale) : nullptr, round_.vertex, round_.tilts,
          &round_.focal);
    }
    if (options_.fix_lateral_shift) {
      problem.SetManifold(round_.vertex, new ceres::SubsetManifold(3, {0, 1}));
    }
    if (options_.fix_tilts) problem.SetParameterBlockConstant(round_.tilts);
    if (options_.fixed_focal_length_m) {
      problem.SetParameterBlockConstant(&round_.focal);
    } else {
      problem.SetParameterLowerBound(&round_.focal, 0, 1e-9);
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = 100;
    solver_options.function_tolerance = 1e-14;
    solver_options.parameter_tolerance = 1e-14;
    solver_options.gradient_tolerance = 1e-16;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      throw SolveError(fmt::format("paraboloid fit failed: {}", summary.message));
    }
    Solution solution = Evaluate(active);
    solution.iterations = static_cast<int>(summary.iterations.size());
    return solution;
  }

 private:
  // Residuals and Jacobian rows of every point at the current parameters, and the cofactor
  // matrix of the active ones. Throws GeometryError naming the parameters of a rank defect.
  Solution Evaluate(const std::vector<bool>& active) const {
    Solution s;
    s.residuals.assign(points_.size(), 0.0);
    s.rows.assign(points_.size(), Vector6d::Zero());
    Matrix6d normal = Matrix6d::Zero();
    for (int i = 0; i < Size(); ++i) {
      const std::unique_ptr<ceres::CostFunction> cost(
          ParaboloidError::Create(in_start_[i], sqrt_weights_[i], options_.minimise));
      const double* parameters[] = {round_.vertex, round_.tilts, &round_.focal};
      double jv[3], jt[2], jf[1];
      double* jacobians[] = {jv, jt, jf};
      cost->Evaluate(parameters, &s.residuals[i], jacobians);
      s.rows[i] << jv[0], jv[1], jv[2], jt[0], jt[1], jf[0];
      for (int k = 0; k < 6; ++k)
        if (!free_[k]) s.rows[i][k] = 0;
      if (!active[i]) continue;
      normal += s.rows[i] * s.rows[i].transpose();
      s.weighted_square_sum += s.residuals[i] * s.residuals[i];
      ++s.used;
    }
    const int u = Unknowns();
    Eigen::MatrixXd reduced(u, u);
    for (int a = 0; a < u; ++a)
      for (int b = 0; b < u; ++b) reduced(a, b) = normal(columns_[a], columns_[b]);
    // Equilibrate before the eigen-decomposition so that the rank test does not depend on units.
    const Eigen::VectorXd scale = reduced.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scale.asDiagonal() * reduced *
                                                               scale.asDiagonal());
    if (!(eigen.eigenvalues().minCoeff() > 1e-12 * eigen.eigenvalues().maxCoeff())) {
      const Eigen::VectorXd null = eigen.eigenvectors().col(0);
      std::string names;
      for (int k = 0; k < u; ++k) {
        if (std::abs(null[k]) > 0.1) {
          names += (names.empty() ? "" : ", ") + std::string(ParaboloidParameterName(columns_[k]));
        }
      }
      throw GeometryError(fmt::format(
          "paraboloid normal equations have a rank defect: the points do not determine {}; hold "
          "some of them (fix_tilts, fix_lateral_shift, fixed focal length)",
          names));
    }
    const Eigen::MatrixXd inverse = scale.asDiagonal() * eigen.eigenvectors() *
                                    eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                    eigen.eigenvectors().transpose() * scale.asDiagonal();
    for (int a = 0; a < u; ++a)
      for (int b = 0; b < u; ++b) s.cofactor(columns_[a], columns_[b]) = inverse(a, b);
    return s;
  }

  const MeasuredPoints& points_;
  const ParaboloidFitOptions& options_;
  std::array<bool, 6> free_{};
  std::vector<int> columns_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Vector3d> in_start_;
  std::vector<double> sqrt_weights_;
  Paraboloid start_;
  Round round_;
  double aperture_ = 0;
};

// 1.4826 · median |e|: the standard deviation of normal errors, robust to outliers.
double RobustSigma(const std::vector<double>& residuals, const std::vector<bool>& active) {
  std::vector<double> magnitudes;
  for (size_t i = 0; i < residuals.size(); ++i)
    if (active[i]) magnitudes.push_back(std::abs(residuals[i]));
  if (magnitudes.empty()) return 0;
  std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2,
                   magnitudes.end());
  return 1.4826 * magnitudes[magnitudes.size() / 2];
}

void ValidateOptions(const ParaboloidFitOptions& options) {
  if (options.fixed_focal_length_m && !(*options.fixed_focal_length_m > 0)) {
    throw InvalidArgumentError("fixed focal length", "> 0 m",
                               fmt::format("{} m", *options.fixed_focal_length_m));
  }
  if (options.taper.edge_taper_db < 0 || !(options.taper.exponent > 0)) {
    throw InvalidArgumentError(
        "illumination taper", "edge taper >= 0 dB and exponent > 0",
        fmt::format("{} dB, exponent {}", options.taper.edge_taper_db, options.taper.exponent));
  }
  if (!(options.snooping_alpha >= 0 && options.snooping_alpha < 1)) {
    throw InvalidArgumentError("snooping alpha", "in [0, 1)",
                               fmt::format("{}", options.snooping_alpha));
  }
}

}  // namespace

ParaboloidFit FitParaboloid(const MeasuredPoints& points, const ParaboloidFitOptions& options,
                            const Reporter& reporter) {
  ValidateOptions(options);
  ParaboloidProblem problem(points, options);
  const int n = problem.Size();
  const int unknowns = problem.Unknowns();
  const bool snooping = options.snooping_alpha > 0;
  const int max_blunders =
      !snooping ? 0 : (options.max_blunders >= 0 ? options.max_blunders : n / 4);
  std::vector<bool> active(points.size(), true);
  ParaboloidFit fit;

  problem.UpdateWeights();
  Solution solution;
  if (snooping) {
    // A robust start, so that a group of blunders cannot drag the least-squares fit towards
    // itself and hide (mask) one another: Cauchy loss at the robust scale of the residuals,
    // rescaled twice as the fit settles; points beyond the critical value are set aside.
    const double z = NormalQuantile(1 - options.snooping_alpha / 2);
    solution = problem.Solve(active, 0.0);
    for (int pass = 0; pass < 3; ++pass) {
      const double sigma = RobustSigma(solution.residuals, active);
      if (!(sigma > 0)) break;
      solution = problem.Solve(active, 2.385 * sigma);  // 95 % efficiency constant of Cauchy
      fit.iterations += solution.iterations;
    }
    const double sigma = RobustSigma(solution.residuals, active);
    std::vector<std::pair<double, int>> suspects;
    for (int i = 0; i < n; ++i)
      if (std::abs(solution.residuals[i]) > z * sigma)
        suspects.push_back({-std::abs(solution.residuals[i]), i});
    std::sort(suspects.begin(), suspects.end());
    for (const auto& [magnitude, i] : suspects) {
      if (static_cast<int>(fit.blunders.size()) >= max_blunders) break;
      active[i] = false;
      fit.blunders.push_back(points[i].id);
    }
  }

  double critical = 0;
  for (int round = 1;; ++round) {
    problem.UpdateWeights();
    solution = problem.Solve(active, 0.0);
    fit.iterations += solution.iterations;
    const int redundancy = solution.used - unknowns;
    critical = snooping && redundancy > 1
                   ? StudentTQuantile(1 - options.snooping_alpha / 2, redundancy - 1)
                   : 0.0;
    std::vector<double> redundancy_numbers(points.size(), 0.0);
    for (int i = 0; i < n; ++i)
      if (active[i])
        redundancy_numbers[i] = 1 - solution.rows[i].dot(solution.cofactor * solution.rows[i]);
    const StudentizedResiduals tests = Studentize(solution.residuals, redundancy_numbers, active,
                                                  solution.weighted_square_sum, redundancy);
    const double variance = redundancy > 0 ? solution.weighted_square_sum / redundancy : 0.0;
    fit.points.assign(points.size(), {});
    for (int i = 0; i < n; ++i) {
      ParaboloidPointResult& result = fit.points[i];
      result.id = points[i].id;
      result.weight = problem.Weight(i);
      result.blunder = !active[i];
      if (active[i]) {
        result.redundancy = redundancy_numbers[i];
        result.test_value = tests.values[i];
      } else if (variance > 0) {
        // A set-aside point is tested against the fit it took no part in: its residual's
        // variance is that of a prediction, σ0² (1 + jᵀ N⁻¹ j).
        result.test_value =
            solution.residuals[i] /
            std::sqrt(variance * (1 + solution.rows[i].dot(solution.cofactor * solution.rows[i])));
      }
    }
    reporter.Report({"paraboloid fit", round, 0,
                     fmt::format("sigma0 {:.4g}, {} points set aside", std::sqrt(variance),
                                 fit.blunders.size())});
    if (!snooping) break;

    // Re-admit the set-aside point that fits best, if it passes; otherwise set aside the worst
    // active point, if it fails; otherwise done.
    int readmit = -1;
    for (int i = 0; i < n; ++i) {
      if (!active[i] && std::abs(fit.points[i].test_value) <= critical &&
          (readmit < 0 ||
           std::abs(fit.points[i].test_value) < std::abs(fit.points[readmit].test_value))) {
        readmit = i;
      }
    }
    if (readmit >= 0 && round < 4 * n) {
      active[readmit] = true;
      fit.blunders.erase(std::find(fit.blunders.begin(), fit.blunders.end(), points[readmit].id));
      continue;
    }
    const bool can_remove = static_cast<int>(fit.blunders.size()) < max_blunders &&
                            solution.used - 1 > unknowns + 1 && tests.largest >= 0;
    if (!can_remove || std::abs(tests.values[tests.largest]) <= critical) break;
    active[tests.largest] = false;
    fit.blunders.push_back(points[tests.largest].id);
    reporter.Log(LogLevel::kInfo,
                 fmt::format("paraboloid fit: point {} set aside (test value {:.2f} > {:.2f})",
                             points[tests.largest].id, tests.values[tests.largest], critical));
  }

  fit.paraboloid = problem.Current();
  fit.estimated = problem.Free();
  fit.observations = solution.used;
  fit.redundancy = solution.used - unknowns;
  fit.sigma0 = fit.redundancy > 0 ? std::sqrt(solution.weighted_square_sum / fit.redundancy) : 0.0;
  fit.critical_value = critical;
  fit.covariance = fit.sigma0 * fit.sigma0 * solution.cofactor;
  for (int i = 0; i < n; ++i)
    fit.points[i].deviation = DeviationFrom(fit.paraboloid, problem.Position(i));

  for (int k = 0; k < 6; ++k)
    fit.standard_errors[k] = std::sqrt(std::max(0.0, fit.covariance(k, k)));
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b) {
      const double denominator = fit.standard_errors[a] * fit.standard_errors[b];
      fit.correlation(a, b) = denominator > 0 ? fit.covariance(a, b) / denominator : (a == b);
      if (a < b && std::abs(fit.correlation(a, b)) > 0.95) {
        fit.warnings.push_back(fmt::format(
            "{} and {} are correlated {:+.3f}: the points hardly tell them apart (a shallow dish "
            "confuses lateral shift and tilt); hold one if it is known",
            ParaboloidParameterName(a), ParaboloidParameterName(b), fit.correlation(a, b)));
      }
    }
  }
  return fit;
}

}  // namespace rtcal::surface
