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

#include "data_snooping.h"
#include "paraboloid_model.h"
#include "plane_fit.h"
#include "small_solve.h"

namespace rtcal::surface {
namespace {

using internal::DeviationInDish;
using internal::RotateIntoDish;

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
  const internal::PlaneFit plane = internal::FitPlane(
      points, "the surface points are collinear: they do not determine a paraboloid");
  const Eigen::Vector3d& centroid = plane.centroid;
  Eigen::Matrix3d frame = plane.frame;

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

void IlluminationTaper::Validate() const {
  if (!(edge_taper_db >= 0) || !std::isfinite(edge_taper_db) || !(exponent > 0) ||
      !std::isfinite(exponent) || !(aperture_radius_m >= 0) || !std::isfinite(aperture_radius_m)) {
    throw InvalidArgumentError(
        "illumination taper", "edge taper >= 0 dB, exponent > 0 and aperture radius >= 0 m",
        fmt::format("{} dB, exponent {}, radius {} m", edge_taper_db, exponent, aperture_radius_m));
  }
}

const char* ParaboloidParameterName(int parameter) {
  static constexpr const char* kNames[] = {"vertex_x", "vertex_y", "vertex_z",
                                           "tilt_x",   "tilt_y",   "focal_length"};
  return parameter >= 0 && parameter < kParaboloidParameters ? kNames[parameter] : "unknown";
}

SurfaceDeviation DeviationFrom(const Paraboloid& paraboloid, const Eigen::Vector3d& point_in_data) {
  if (!(paraboloid.focal_length_m > 0) || !std::isfinite(paraboloid.focal_length_m)) {
    throw InvalidArgumentError("paraboloid focal length", "finite and > 0 m",
                               fmt::format("{} m", paraboloid.focal_length_m));
  }
  const Eigen::Vector3d dish = paraboloid.ToDish(point_in_data);
  const auto d = DeviationInDish(dish.x(), dish.y(), dish.z(), paraboloid.focal_length_m);
  return {d.axial, d.normal, d.half_path, std::hypot(dish.x(), dish.y())};
}

namespace {

// Everything fixed for a whole fit: the points in the starting frame, weights and held parameters.
class ParaboloidProblem : public internal::SnoopableProblem {
 public:
  ParaboloidProblem(const MeasuredPoints& points, const ParaboloidFitOptions& options)
      : points_(points), options_(options) {
    free_.fill(true);
    if (options.fix_lateral_shift) free_[kVertexX] = free_[kVertexY] = false;
    if (options.fix_tilts) free_[kTiltX] = free_[kTiltY] = false;
    if (options.fixed_focal_length_m) free_[kFocalLength] = false;
    for (int k = 0; k < 6; ++k)
      if (free_[k]) columns_.push_back(k);
    internal::CheckPositionsFinite(points);
    for (const auto& p : points) positions_.push_back(p.position_m);
    if (Size() < Unknowns() + 1) {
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
    weighted_ = options.use_point_covariances &&
                std::any_of(points.begin(), points.end(),
                            [](const MeasuredPoint& p) { return p.covariance_m2.has_value(); });
  }

  std::string DescribeSigma0(double sigma0) const override {
    return weighted_ ? fmt::format("sigma0 {:.4g} (of the points' covariances)", sigma0)
                     : fmt::format("sigma0 {:.4g} mm (unit weights)", sigma0 * 1e3);
  }

  int Size() const override { return static_cast<int>(points_.size()); }
  int Unknowns() const override { return static_cast<int>(columns_.size()); }
  std::string Name(int i) const override { return points_[i].id; }
  const std::array<bool, 6>& Free() const { return free_; }
  const std::vector<int>& Columns() const { return columns_; }
  Paraboloid Current() const { return ToParaboloid(start_, round_); }
  const Eigen::Vector3d& Position(int i) const { return positions_[i]; }
  double Weight(int i) const { return sqrt_weights_[i] * sqrt_weights_[i]; }

  // Weights from the current model: taper × 1/σ² along the minimised direction.
  void UpdateWeights() override {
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

  int Solve(const std::vector<bool>& active, double cauchy_scale) override {
    ceres::Problem problem;
    for (int i = 0; i < Size(); ++i) {
      if (!active[i]) continue;
      problem.AddResidualBlock(
          ParaboloidError::Create(in_start_[i], sqrt_weights_[i], options_.minimise),
          cauchy_scale > 0 ? new ceres::CauchyLoss(cauchy_scale) : nullptr, round_.vertex,
          round_.tilts, &round_.focal);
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
    return internal::SolveSmallProblem(problem, "paraboloid fit");
  }

  // Residuals and Jacobian rows (free columns) of every point at the current parameters, and the
  // cofactor matrix of the active ones.
  internal::LeastSquaresState Evaluate(const std::vector<bool>& active) const override {
    std::vector<std::string> names;
    for (int k : columns_) names.push_back(ParaboloidParameterName(k));
    return internal::EvaluateObservations(
        active, names, "paraboloid",
        "hold some of them (fix_tilts, fix_lateral_shift, fixed focal length)",
        [this](int i, double* residual, Eigen::VectorXd* row) {
          const std::unique_ptr<ceres::CostFunction> cost(
              ParaboloidError::Create(in_start_[i], sqrt_weights_[i], options_.minimise));
          const double* parameters[] = {round_.vertex, round_.tilts, &round_.focal};
          double full[6];
          double* jacobians[] = {full, full + 3, full + 5};
          cost->Evaluate(parameters, residual, jacobians);
          for (int a = 0; a < Unknowns(); ++a) (*row)[a] = full[columns_[a]];
        });
  }

 private:
  const MeasuredPoints& points_;
  const ParaboloidFitOptions& options_;
  std::array<bool, 6> free_{};
  std::vector<int> columns_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Vector3d> in_start_;
  std::vector<double> sqrt_weights_;
  bool weighted_ = false;  // by the points' covariances (σ0 a factor), else unit (σ0 a length)
  Paraboloid start_;
  Round round_;
  double aperture_ = 0;
};

void ValidateOptions(const ParaboloidFitOptions& options) {
  if (options.fixed_focal_length_m && !(*options.fixed_focal_length_m > 0)) {
    throw InvalidArgumentError("fixed focal length", "> 0 m",
                               fmt::format("{} m", *options.fixed_focal_length_m));
  }
  options.taper.Validate();
  internal::CheckSnoopingAlpha(options.snooping_alpha);
}

}  // namespace

ParaboloidFit FitParaboloid(const MeasuredPoints& points, const ParaboloidFitOptions& options,
                            const Reporter& reporter) {
  ValidateOptions(options);
  ParaboloidProblem problem(points, options);
  const internal::SnoopingOutcome outcome = internal::RunDataSnooping(
      problem, options.snooping_alpha, options.max_blunders, reporter, "paraboloid fit");

  ParaboloidFit fit;
  fit.paraboloid = problem.Current();
  fit.estimated = problem.Free();
  fit.observations = outcome.state.used;
  fit.redundancy = outcome.redundancy_total;
  fit.sigma0 =
      fit.redundancy > 0 ? std::sqrt(outcome.state.weighted_square_sum / fit.redundancy) : 0.0;
  fit.critical_value = outcome.critical_value;
  fit.iterations = outcome.iterations;
  fit.cancelled = outcome.cancelled;
  for (int i : outcome.set_aside) fit.blunders.push_back(points[i].id);
  const std::vector<int>& columns = problem.Columns();
  fit.covariance(columns, columns) = fit.sigma0 * fit.sigma0 * outcome.state.cofactor;
  fit.points.resize(points.size());
  for (int i = 0; i < problem.Size(); ++i) {
    ParaboloidPointResult& result = fit.points[i];
    result.id = points[i].id;
    result.deviation = DeviationFrom(fit.paraboloid, problem.Position(i));
    result.weight = problem.Weight(i);
    result.redundancy = outcome.redundancy[i];
    result.test_value = outcome.test_values[i];
    result.blunder = !outcome.active[i];
  }
  for (int k = 0; k < 6; ++k) {
    fit.standard_errors[k] = std::sqrt(std::max(0.0, fit.covariance(k, k)));
  }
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
