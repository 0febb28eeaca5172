#include "rtcal/surface/paraboloid.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"
#include "rtcal/core/parallel.h"

#include "data_snooping.h"
#include "paraboloid_model.h"
#include "plane_fit.h"

namespace rtcal::surface {
namespace {

using internal::DeviationInDish;

// The starting frame: a plane fit gives the axis (a shallow dish is nearly flat), oriented so the
// dish opens towards +z; a linear fit of z = c r² + b·(x, y) + d in that frame gives f and vertex.
Paraboloid InitialParaboloid(const std::vector<Eigen::Vector3d>& points, int threads) {
  const internal::PlaneFit plane = internal::FitPlane(
      points, "the surface points are collinear: they do not determine a paraboloid", threads);
  const Eigen::Vector3d& centroid = plane.centroid;
  Eigen::Matrix3d frame = plane.frame;

  // Normal equations of the linear fit, summed in one pass (a start only: the refinement makes it
  // exact, so their squared condition number does not matter).
  using Sums = Eigen::Matrix<double, 4, 5>;  // N, then the right-hand side
  auto fit_in = [&](const Eigen::Matrix3d& start_from_data_t) {
    const Sums sums = internal::SumOverChunks<Sums>(
        static_cast<int>(points.size()), threads, Sums::Zero(), [&](int begin, int end) {
          Sums part = Sums::Zero();
          for (int i = begin; i < end; ++i) {
            const Eigen::Vector3d q = start_from_data_t.transpose() * (points[i] - centroid);
            const Eigen::Vector4d row(q.x() * q.x() + q.y() * q.y(), q.x(), q.y(), 1.0);
            part.leftCols<4>().noalias() += row * row.transpose();
            part.col(4) += q.z() * row;
          }
          return part;
        });
    const Eigen::Matrix4d normal = sums.leftCols<4>();
    return Eigen::Vector4d(normal.ldlt().solve(sums.col(4)));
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
  return {centroid + frame * Eigen::Vector3d(x0, y0, z0), frame, 1 / (4 * c[0])};
}

// Everything one least-squares round needs and produces.
struct Round {
  double vertex[3] = {0, 0, 0};
  double tilts[2] = {0, 0};
  double focal = 1;
};

// Ry(tilt_y) and Rx(tilt_x) of a round's tilts; R = Ry Rx: start ← dish.
std::pair<Eigen::Matrix3d, Eigen::Matrix3d> TiltRotations(const double* tilts) {
  const double cx = std::cos(tilts[0]), sx = std::sin(tilts[0]);
  const double cy = std::cos(tilts[1]), sy = std::sin(tilts[1]);
  Eigen::Matrix3d rx, ry;
  rx << 1, 0, 0, 0, cx, -sx, 0, sx, cx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  return {ry, rx};
}

Paraboloid ToParaboloid(const Paraboloid& start, const Round& round) {
  Paraboloid out;
  const auto [ry, rx] = TiltRotations(round.tilts);
  out.data_from_dish = start.data_from_dish * ry * rx;
  out.vertex_m =
      start.vertex_m +
      start.data_from_dish * Eigen::Vector3d(round.vertex[0], round.vertex[1], round.vertex[2]);
  out.focal_length_m = round.focal;
  return out;
}

}  // namespace

Paraboloid WithDataAzimuth(const Paraboloid& paraboloid) {
  const Eigen::Vector3d z = paraboloid.Axis().normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 0.1) x = Eigen::Vector3d::UnitY() - z.y() * z;
  Paraboloid out = paraboloid;
  out.data_from_dish.col(0) = x.normalized();
  out.data_from_dish.col(1) = z.cross(out.data_from_dish.col(0));
  out.data_from_dish.col(2) = z;
  return out;
}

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
    threads_ = ResolveThreads(options.num_threads);
    CopyPositions();
    if (Size() < Unknowns() + 1) {
      throw GeometryError(
          fmt::format("a paraboloid fit with {} free parameters needs at least {} points, got {}",
                      Unknowns(), Unknowns() + 1, points.size()));
    }
    start_ = options.initial ? *options.initial : InitialParaboloid(positions_, threads_);
    round_.focal =
        options.fixed_focal_length_m ? *options.fixed_focal_length_m : start_.focal_length_m;
    ResizeLarge(in_start_, positions_.size());
    std::vector<double> max_radius2(static_cast<std::size_t>(threads_), 0.0);
    ParallelFor(threads_, positions_.size(), [&](int thread, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        in_start_[i] = start_.ToDish(positions_[i]);
        max_radius2[thread] = std::max(max_radius2[thread], in_start_[i].head<2>().squaredNorm());
      }
    });
    const double max_radius = std::sqrt(*std::max_element(max_radius2.begin(), max_radius2.end()));
    aperture_ = options.taper.aperture_radius_m > 0 ? options.taper.aperture_radius_m : max_radius;
    AssignLarge(sqrt_weights_, points.size(), 1.0);
  }

  // The points' positions into positions_, in one pass on the threads that also checks them
  // (CheckPositionsFinite's message, for the first point in input order) and notes whether any
  // point has a covariance to weight by.
  void CopyPositions() {
    const std::size_t n = points_.size();
    ResizeLarge(positions_, n);
    std::vector<std::size_t> first_bad(static_cast<std::size_t>(threads_), n);
    std::vector<char> has_covariance(static_cast<std::size_t>(threads_), 0);
    ParallelFor(threads_, n, [&](int thread, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const MeasuredPoint& point = points_[i];
        positions_[i] = point.position_m;
        if (!point.position_m.allFinite() && first_bad[thread] == n) first_bad[thread] = i;
        if (point.covariance_m2) has_covariance[thread] = 1;
      }
    });
    const std::size_t bad = *std::min_element(first_bad.begin(), first_bad.end());
    if (bad < n) internal::CheckPositionsFinite({points_[bad]});
    weighted_ = options_.use_point_covariances &&
                std::find(has_covariance.begin(), has_covariance.end(), 1) != has_covariance.end();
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
  bool Weighted() const { return weighted_; }
  /// ∂(parameters in the current dish frame)/∂(the solver's parameters): the solver's vertex
  /// offsets are along the starting frame's axes and its tilts are R = Ry(ty) Rx(tx) from that
  /// frame. With R the rotation start ← dish, a vertex offset δv becomes Rᵀ δv along the dish
  /// axes, and Rᵀ dR = [ex dtx + Rxᵀ ey dty]× turns the tilts into small rotations about the dish
  /// axes: δθx = dtx, δθy = cos(tx) dty (the third component spins the dish about its own axis,
  /// which a paraboloid of revolution does not see).
  Eigen::Matrix<double, 6, 6> ToDishFrame() const {
    const auto [ry, rx] = TiltRotations(round_.tilts);
    Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
    j.topLeftCorner<3, 3>() = (ry * rx).transpose();
    j(kTiltX, kTiltX) = 1;
    j(kTiltY, kTiltY) = rx(1, 1);  // cos(tilt_x)
    j(kFocalLength, kFocalLength) = 1;
    return j;
  }
  const Eigen::Vector3d& Position(int i) const { return positions_[i]; }
  double Weight(int i) const { return sqrt_weights_[i] * sqrt_weights_[i]; }

  // Weights from the current model: taper × 1/σ² along the minimised direction.
  void UpdateWeights() override {
    if (!weighted_ && options_.taper.IsUniform()) return;  // all 1, as constructed
    const Paraboloid current = Current();
    ParallelFor(threads_, positions_.size(), [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) UpdateWeight(current, i);
    });
  }

  // One point's weight (UpdateWeights).
  void UpdateWeight(const Paraboloid& current, std::size_t i) {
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

  std::vector<std::string> ParameterNames() const override {
    std::vector<std::string> names;
    for (int k : columns_) names.push_back(ParaboloidParameterName(k));
    return names;
  }
  std::string What() const override { return "paraboloid"; }
  std::string RankDefectRemedy() const override {
    return "hold some of them (fix_tilts, fix_lateral_shift, fixed focal length)";
  }
  int Threads() const override { return threads_; }
  Eigen::VectorXd Parameters() const override {
    Eigen::VectorXd p(6);
    p << round_.vertex[0], round_.vertex[1], round_.vertex[2], round_.tilts[0], round_.tilts[1],
        round_.focal;
    return p;
  }
  void SetParameters(const Eigen::VectorXd& p) override {
    round_ = {{p[0], p[1], p[2]}, {p[3], p[4]}, p[5]};
  }
  bool Plus(const Eigen::VectorXd& step) override {
    Eigen::VectorXd p = Parameters();
    for (int a = 0; a < Unknowns(); ++a) p[columns_[a]] += step[a];
    if (!p.allFinite() || !(p[kFocalLength] > 1e-9)) return false;
    SetParameters(p);
    return true;
  }

  // r = √w · deviation(Rᵀ (p − v), f) with R = Ry(tilt_y) Rx(tilt_x) (start ← dish) and v the
  // vertex offset, both in the starting frame. With g the deviation's gradient by the dish-frame
  // point: ∂r/∂v = −√w R g, ∂r/∂tilt = √w gᵀ ∂(Rᵀ)/∂tilt (p − v), ∂r/∂f as the model gives it.
  void Linearise(int begin, int end, double* residuals, double* jacobian) const override {
    const double cx = std::cos(round_.tilts[0]), sx = std::sin(round_.tilts[0]);
    const double cy = std::cos(round_.tilts[1]), sy = std::sin(round_.tilts[1]);
    const double f = round_.focal;
    const int unknowns = Unknowns();
    const bool normal = options_.minimise == ParaboloidResidual::kNormal;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d& p = in_start_[static_cast<std::size_t>(i)];
      const double q0 = p[0] - round_.vertex[0], q1 = p[1] - round_.vertex[1],
                   q2 = p[2] - round_.vertex[2];
      // u = Ryᵀ q, then dish = Rxᵀ u (RotateIntoDish, written out for the derivatives).
      const double u0 = cy * q0 - sy * q2, u1 = q1, u2 = sy * q0 + cy * q2;
      const double x = u0, y = cx * u1 + sx * u2, z = -sx * u1 + cx * u2;
      const internal::DeviationDerivatives d =
          normal ? internal::NormalDeviationDerivatives(x, y, z, f)
                 : internal::AxialDeviationDerivatives(x, y, z, f);
      const double root_weight = sqrt_weights_[static_cast<std::size_t>(i)];
      residuals[i - begin] = root_weight * d.value;
      if (jacobian == nullptr) continue;
      // g in the u frame (Rx g), then in the start frame (Ry Rx g).
      const double gu0 = d.by_x, gu1 = cx * d.by_y - sx * d.by_z, gu2 = sx * d.by_y + cx * d.by_z;
      const double gq0 = cy * gu0 + sy * gu2, gq1 = gu1, gq2 = -sy * gu0 + cy * gu2;
      // ∂dish/∂tilt_x = ∂(Rxᵀ)/∂tilt_x u; ∂dish/∂tilt_y = Rxᵀ ∂(Ryᵀ)/∂tilt_y q.
      const double by_tilt_x = d.by_y * (-sx * u1 + cx * u2) + d.by_z * (-cx * u1 - sx * u2);
      const double w0 = -sy * q0 - cy * q2, w2 = cy * q0 - sy * q2;  // ∂u/∂tilt_y
      const double by_tilt_y = d.by_x * w0 + d.by_y * sx * w2 + d.by_z * cx * w2;
      const double full[6] = {-gq0, -gq1, -gq2, by_tilt_x, by_tilt_y, d.by_focal};
      double* row = jacobian + static_cast<std::ptrdiff_t>(i - begin) * unknowns;
      for (int a = 0; a < unknowns; ++a) row[a] = root_weight * full[columns_[a]];
    }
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
  int threads_ = 1;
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
  const internal::SnoopingOutcome outcome =
      internal::RunDataSnooping(problem, options.snooping_alpha, options.snooping_level,
                                options.max_blunders, reporter, "paraboloid fit");

  ParaboloidFit fit;
  fit.paraboloid = problem.Current();
  fit.estimated = problem.Free();
  fit.observations = outcome.state.used;
  fit.redundancy = outcome.redundancy_total;
  fit.sigma0 = outcome.Sigma0();
  fit.test_alpha = outcome.test_alpha;
  fit.critical_value = outcome.critical_value;
  fit.iterations = outcome.iterations;
  fit.cancelled = outcome.cancelled;
  for (int i : outcome.set_aside) fit.blunders.push_back(points[i].id);
  const std::vector<int>& columns = problem.Columns();
  fit.weighted_by_point_covariances = problem.Weighted();
  Eigen::Matrix<double, 6, 6> solver_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  solver_covariance(columns, columns) = fit.sigma0 * fit.sigma0 * outcome.state.cofactor;
  // Into the dish frame of the result, turned about its axis to the data's azimuth: the vertex
  // displacements and the tilt rotation vector (x, y) turn by the same rotation about z.
  fit.paraboloid = WithDataAzimuth(fit.paraboloid);
  const Eigen::Matrix3d turn =
      fit.paraboloid.data_from_dish.transpose() * problem.Current().data_from_dish;
  Eigen::Matrix<double, 6, 6> to_dish = problem.ToDishFrame();
  Eigen::Matrix<double, 6, 6> azimuth = Eigen::Matrix<double, 6, 6>::Identity();
  azimuth.topLeftCorner<3, 3>() = turn;
  azimuth.block<2, 2>(kTiltX, kTiltX) = turn.topLeftCorner<2, 2>();
  to_dish = azimuth * to_dish;
  fit.covariance = to_dish * solver_covariance * to_dish.transpose();
  AssignLarge(fit.points, points.size());
  ParallelFor(problem.Threads(), points.size(), [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      ParaboloidPointResult& result = fit.points[i];
      result.id = points[i].id;
      result.deviation = DeviationFrom(fit.paraboloid, problem.Position(static_cast<int>(i)));
      result.weight = problem.Weight(static_cast<int>(i));
      result.redundancy = outcome.redundancy[i];
      result.test_value = outcome.test_values[i];
      result.blunder = !outcome.active[i];
    }
  });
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
