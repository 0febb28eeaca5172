#include "rtcal/surface/quadric_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"
#include "rtcal/core/parallel.h"
#include "rtcal/core/statistics.h"
#include "rtcal/surface/paraboloid.h"

#include "data_snooping.h"
#include "quadric_distance.h"

namespace rtcal::surface {
namespace {

using Matrix10d = Eigen::Matrix<double, 10, 10>;
using Vector10d = Eigen::Matrix<double, 10, 1>;

// The geometric refinement in the normalised frame p' = scale · (p − centroid): residual
// f(p')/‖∇f(p')‖ of the unit-norm coefficients c, steps in the sphere's tangent space (Ceres'
// SphereManifold<10>, so that the covariance is in the coordinates Ceres would use).
class QuadricProblem : public internal::SnoopableProblem {
 public:
  // `positions` are the points' positions, copied contiguously (NormalisedMomentsOf): each pass
  // then reads 24 bytes a point instead of a MeasuredPoint's cache lines.
  QuadricProblem(const MeasuredPoints& points, const std::vector<Eigen::Vector3d>& positions,
                 const Eigen::Vector3d& centroid, double scale, const Vector10d& start, int threads)
      : points_(points),
        positions_(positions),
        centroid_(centroid),
        scale_(scale),
        threads_(threads) {
    SetParameters(start);
  }

  int Size() const override { return static_cast<int>(points_.size()); }
  int Unknowns() const override { return 9; }  // 10 coefficients less the fixed norm
  std::string Name(int i) const override { return points_[static_cast<std::size_t>(i)].id; }
  // Unweighted distances in the normalised frame (`scale_` per metre).
  std::string DescribeSigma0(double sigma0) const override {
    return fmt::format("RMS distance {:.4g} mm", sigma0 / scale_ * 1e3);
  }
  std::vector<std::string> ParameterNames() const override {
    std::vector<std::string> names;
    for (int k = 1; k <= 9; ++k) names.push_back(fmt::format("tangent direction {}", k));
    return names;
  }
  std::string What() const override { return "quadric"; }
  std::string RankDefectRemedy() const override {
    return "the points do not determine a general quadric (too few, or on a plane or conic)";
  }
  int Threads() const override { return threads_; }
  Eigen::VectorXd Parameters() const override { return coefficients_; }
  void SetParameters(const Eigen::VectorXd& c) override {
    coefficients_ = c.normalized();
    ceres::SphereManifold<10> sphere;
    Eigen::Matrix<double, 10, 9, Eigen::RowMajor> plus_jacobian;
    sphere.PlusJacobian(coefficients_.data(), plus_jacobian.data());
    basis_ = plus_jacobian;
  }
  bool Plus(const Eigen::VectorXd& step) override {
    Vector10d next;
    ceres::SphereManifold<10>().Plus(coefficients_.data(), step.data(), next.data());
    if (!next.allFinite()) return false;
    SetParameters(next);
    return true;
  }

  const Vector10d& Coefficients() const { return coefficients_; }
  // Basis of the sphere's tangent space at the current coefficients.
  const Eigen::Matrix<double, 10, 9>& TangentBasis() const { return basis_; }
  // Robust cost of the current coefficients: the median absolute distance.
  double MedianDistance() const {
    std::vector<double> d;
    internal::Residuals(*this, &d);
    for (double& r : d) r = std::abs(r);
    return Median(std::move(d));
  }

  // The distance and, when asked, its derivative (QuadricDistanceWithDerivative) times the
  // tangent basis.
  void Linearise(int begin, int end, double* residuals, double* jacobian) const override {
    Vector10d ambient;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d p = scale_ * (positions_[static_cast<std::size_t>(i)] - centroid_);
      residuals[i - begin] = internal::QuadricDistanceWithDerivative(
          coefficients_, p, jacobian == nullptr ? nullptr : &ambient);
      if (jacobian == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, 1, 9>>(jacobian + std::ptrdiff_t{i - begin} * 9) =
          ambient.transpose() * basis_;
    }
  }

 private:
  const MeasuredPoints& points_;
  const std::vector<Eigen::Vector3d>& positions_;
  Eigen::Vector3d centroid_;
  double scale_;  // normalised coordinates per metre
  int threads_;
  Vector10d coefficients_;
  Eigen::Matrix<double, 10, 9> basis_;
};

// The quadric x² + y² − 4f z = 0 of a paraboloid in its dish frame, expressed in the data frame.
Quadric QuadricOf(const Paraboloid& paraboloid) {
  const Eigen::Matrix3d& r = paraboloid.data_from_dish;
  const Eigen::Vector3d& v = paraboloid.vertex_m;
  const Eigen::Matrix3d m = r * Eigen::Vector3d(1, 1, 0).asDiagonal() * r.transpose();
  const Eigen::Vector3d b_dish(0, 0, -4 * paraboloid.focal_length_m);
  const Eigen::Vector3d b = r * b_dish - 2 * m * v;
  Quadric q;
  q.coefficients << m(0, 0), m(1, 1), m(2, 2), 2 * m(0, 1), 2 * m(0, 2), 2 * m(1, 2), b.x(), b.y(),
      b.z(), v.dot(m * v) - b_dish.dot(r.transpose() * v);
  return q;
}

// The linear map of coefficients under p' = scale · (p − origin) (Quadric::InFrame), as a matrix.
Matrix10d FrameChange(const Eigen::Vector3d& origin, double scale) {
  Matrix10d t;
  for (int k = 0; k < 10; ++k) {
    Quadric unit;
    unit.coefficients = Vector10d::Unit(k);
    t.col(k) = unit.InFrame(origin, scale).coefficients;
  }
  return t;
}

// Classification of λ (eigenvalues of M), b' = Vᵀ b and J, with `zero[i]` marking eigenvalues
// taken as zero. See any text on quadric surfaces (e.g. Dresden 1948, as Ockert cites).
QuadricType TypeOf(const Eigen::Vector3d& lambda, const std::array<bool, 3>& zero,
                   const Eigen::Vector3d& b, double j, double tolerance) {
  double k = j;
  int nonzero = 0, positive = 0;
  bool linear_left = false;
  for (int i = 0; i < 3; ++i) {
    if (zero[i]) {
      if (std::abs(b[i]) > tolerance) linear_left = true;
      continue;
    }
    ++nonzero;
    k -= b[i] * b[i] / (4 * lambda[i]);
  }
  const bool k_zero = std::abs(k) <= tolerance;
  // Signs of λ_i relative to −k (Σ λ_i u_i² = −k), or to the first non-zero λ when k = 0.
  const double reference = k_zero || linear_left ? 1.0 : -k;
  for (int i = 0; i < 3; ++i)
    if (!zero[i] && lambda[i] * reference > 0) ++positive;
  const int negative = nonzero - positive;
  switch (nonzero) {
    case 3:
      if (k_zero)
        return positive == 3 || negative == 3 ? QuadricType::kDegenerate : QuadricType::kCone;
      if (positive == 3) return QuadricType::kEllipsoid;
      if (positive == 2) return QuadricType::kHyperboloidOneSheet;
      if (positive == 1) return QuadricType::kHyperboloidTwoSheets;
      return QuadricType::kImaginaryEllipsoid;
    case 2:
      if (linear_left) {
        return positive == 1 ? QuadricType::kHyperbolicParaboloid
                             : QuadricType::kEllipticParaboloid;
      }
      if (k_zero) return QuadricType::kDegenerate;
      if (positive == 2) return QuadricType::kEllipticCylinder;
      if (positive == 1) return QuadricType::kHyperbolicCylinder;
      return QuadricType::kDegenerate;  // imaginary cylinder
    case 1:
      return linear_left ? QuadricType::kParabolicCylinder : QuadricType::kDegenerate;
    default:
      return QuadricType::kDegenerate;
  }
}

// The normalisation of step 1 and the scatter Σ m(p') m(p')ᵀ of the monomials of the normalised
// points p' = scale · (p − centroid), from one pass over the points: the scatter of the monomials
// of q = p − o about a provisional origin o (the mean of a sample of the points, so that the
// moments stay small) holds the centroid and the spread too, and m(p') = Aᵀ m(q) for the
// coefficient map A from the normalised frame to q's (FrameChange), so Σ m(p') m(p')ᵀ = Aᵀ S A.
// The same pass copies the positions into `positions`, for the passes that follow.
struct NormalisedMoments {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double scale = 1;
  Matrix10d scatter = Matrix10d::Zero();
};

NormalisedMoments NormalisedMomentsOf(const MeasuredPoints& points, int threads,
                                      std::vector<Eigen::Vector3d>* positions) {
  const int n = static_cast<int>(points.size());
  ResizeLarge(*positions, points.size());
  const int stride = std::max(1, n / 1024);
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int sampled = 0;
  for (int i = 0; i < n; i += stride, ++sampled)
    origin += points[static_cast<std::size_t>(i)].position_m;
  origin /= sampled;
  Matrix10d about_origin =
      internal::SumOverChunks<Matrix10d>(n, threads, Matrix10d::Zero(), [&](int begin, int end) {
        Matrix10d part = Matrix10d::Zero();
        // Blocks of monomials on the stack, one row per monomial, each pair of rows added as a
        // dot product (Eigen's rank update packed the block first, a third of the pass).
        constexpr int kBlock = 128;
        Eigen::Matrix<double, 10, kBlock, Eigen::RowMajor> monomials =
            Eigen::Matrix<double, 10, kBlock, Eigen::RowMajor>::Zero();
        for (int first = begin; first < end; first += kBlock) {
          const int count = std::min(kBlock, end - first);
          for (int k = 0; k < count; ++k) {
            const auto i = static_cast<std::size_t>(first + k);
            (*positions)[i] = points[i].position_m;
            monomials.col(k) = QuadricMonomials<double>(points[i].position_m - origin);
          }
          if (count < kBlock) monomials.rightCols(kBlock - count).setZero();
          for (int a = 0; a < 10; ++a) {
            for (int b = 0; b <= a; ++b) part(a, b) += monomials.row(a).dot(monomials.row(b));
          }
        }
        return part;
      });
  about_origin.triangularView<Eigen::StrictlyUpper>() = about_origin.transpose();
  if (!about_origin.allFinite()) {
    internal::CheckPositionsFinite(points);
    throw InvalidArgumentError("point positions",
                               "coordinates below 1e75 m (their fourth powers are summed)",
                               "larger ones");
  }
  // Row 9 of the scatter is Σ m(q) · 1: the sums of x², y², z², …, x, y, z and the count.
  const Eigen::Vector3d offset = about_origin.block<3, 1>(6, 9) / n;  // centroid − origin
  const double spread = about_origin.block<3, 1>(0, 9).sum() - n * offset.squaredNorm();
  NormalisedMoments out;
  out.centroid = origin + offset;
  out.scale = 1 / std::sqrt(spread / n);
  if (!std::isfinite(out.scale) || !(spread > 0)) throw GeometryError("all points coincide");
  const Matrix10d to_origin_frame = FrameChange(-out.scale * offset, 1 / out.scale);
  out.scatter = to_origin_frame.transpose() * about_origin * to_origin_frame;
  return out;
}

}  // namespace

const char* QuadricTypeName(QuadricType type) {
  // In the order of QuadricType.
  static constexpr const char* kNames[] = {"ellipsoid",
                                           "imaginary ellipsoid",
                                           "hyperboloid of one sheet",
                                           "hyperboloid of two sheets",
                                           "cone",
                                           "elliptic paraboloid",
                                           "hyperbolic paraboloid",
                                           "elliptic cylinder",
                                           "hyperbolic cylinder",
                                           "parabolic cylinder",
                                           "degenerate"};
  return EnumName<QuadricType::kDegenerate>(kNames, type, "unknown");
}

QuadricClassification ClassifyQuadric(const Quadric& quadric, const Matrix10d& covariance,
                                      double sigmas) {
  const double norm = quadric.coefficients.norm();
  if (!(norm > 0) || !quadric.coefficients.allFinite()) {
    throw InvalidArgumentError("quadric coefficients", "finite and not all zero", "otherwise");
  }
  const Vector10d c = quadric.coefficients / norm;
  const Matrix10d cov = covariance / (norm * norm);
  Quadric unit;
  unit.coefficients = c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(unit.QuadraticForm());
  // Order: the two largest magnitudes ascending, then the smallest magnitude (the paper's order).
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::abs(eigen.eigenvalues()[a]) > std::abs(eigen.eigenvalues()[b]);
  });
  if (eigen.eigenvalues()[order[0]] > eigen.eigenvalues()[order[1]]) std::swap(order[0], order[1]);

  QuadricClassification out;
  for (int k = 0; k < 3; ++k) {
    out.eigenvalues[k] = eigen.eigenvalues()[order[k]];
    const Eigen::Vector3d v = eigen.eigenvectors().col(order[k]);
    out.axes.col(k) = v;
    // ∂λ/∂c = vᵀ (∂M/∂c) v: v_x², v_y², v_z², v_x v_y, v_x v_z, v_y v_z, then 0 for G … J.
    Vector10d g = Vector10d::Zero();
    g << v.x() * v.x(), v.y() * v.y(), v.z() * v.z(), v.x() * v.y(), v.x() * v.z(), v.y() * v.z(),
        0, 0, 0, 0;
    out.eigenvalue_standard_errors[k] = std::sqrt(std::max(0.0, g.dot(cov * g)));
  }
  if (out.axes.determinant() < 0) out.axes.col(1) = -out.axes.col(1);
  const Eigen::Vector3d b = out.axes.transpose() * unit.LinearPart();
  const double largest = out.eigenvalues.cwiseAbs().maxCoeff();
  const double tolerance = 1e-9 * std::max(largest, 1e-300);

  std::array<bool, 3> zero{};
  std::array<std::vector<int>, 3> choices;  // −1, 0, +1 per eigenvalue
  for (int k = 0; k < 3; ++k) {
    const double bound = std::max(tolerance, sigmas * out.eigenvalue_standard_errors[k]);
    zero[k] = std::abs(out.eigenvalues[k]) <= tolerance;
    if (out.eigenvalue_standard_errors[k] > 0 && std::abs(out.eigenvalues[k]) <= bound) {
      choices[k] = {-1, 0, 1};
    } else if (zero[k]) {
      choices[k] = {0};
    } else {
      choices[k] = {out.eigenvalues[k] > 0 ? 1 : -1};
    }
  }
  out.type = TypeOf(out.eigenvalues, zero, b, c[9], tolerance);
  for (int s0 : choices[0]) {
    for (int s1 : choices[1]) {
      for (int s2 : choices[2]) {
        const int signs[] = {s0, s1, s2};
        Eigen::Vector3d lambda;
        std::array<bool, 3> z{};
        for (int k = 0; k < 3; ++k) {
          z[k] = signs[k] == 0;
          // A sign flip within the uncertainty keeps the magnitude of the estimate.
          lambda[k] = signs[k] * std::max(std::abs(out.eigenvalues[k]), tolerance * 10);
        }
        const QuadricType type = TypeOf(lambda, z, b, c[9], tolerance);
        if (std::find(out.consistent_types.begin(), out.consistent_types.end(), type) ==
            out.consistent_types.end()) {
          out.consistent_types.push_back(type);
        }
      }
    }
  }
  // The type as estimated comes first.
  auto it = std::find(out.consistent_types.begin(), out.consistent_types.end(), out.type);
  if (it == out.consistent_types.end()) {
    out.consistent_types.insert(out.consistent_types.begin(), out.type);
  } else {
    std::rotate(out.consistent_types.begin(), it, it + 1);
  }
  out.centre = quadric.Centre(1e-12);
  return out;
}

QuadricFit FitQuadric(const MeasuredPoints& points, const QuadricFitOptions& options,
                      const Reporter& reporter) {
  const int n = static_cast<int>(points.size());
  if (n < 10) {
    throw GeometryError(
        fmt::format("a general quadric has 9 degrees of freedom: at least 10 points are needed, "
                    "got {}",
                    n));
  }
  internal::CheckSnoopingAlpha(options.snooping_alpha);
  // 1.–2. Centre, scale to unit RMS radius, and the scatter matrix of the monomials there.
  const int threads = ResolveThreads(options.num_threads);
  std::vector<Eigen::Vector3d> positions;
  const NormalisedMoments moments = NormalisedMomentsOf(points, threads, &positions);
  const Eigen::Vector3d& centroid = moments.centroid;
  const double scale = moments.scale;
  const Matrix10d& scatter = moments.scatter;
  const Eigen::SelfAdjointEigenSolver<Matrix10d> algebraic(scatter);
  const Eigen::VectorXd& values = algebraic.eigenvalues();
  if (values[1] - values[0] <= 1e-12 * values[9]) {
    throw GeometryError(
        "the points do not determine a general quadric: they lie on a plane, a conic or a line "
        "(the algebraic fit has several equally good solutions)");
  }
  const Vector10d start = algebraic.eigenvectors().col(0);
  QuadricProblem problem(points, positions, centroid, scale, start, threads);
  if (options.geometric_refinement && options.snooping_alpha > 0) {
    // The algebraic fit has no robustness: a group of blunders can turn it into another surface
    // altogether. A surface measured for calibration is usually a dish, so the robust
    // paraboloid-constrained fit is a second start; the one with the smaller median distance wins.
    try {
      ParaboloidFitOptions paraboloid_options;
      paraboloid_options.use_point_covariances = false;
      paraboloid_options.num_threads = threads;
      paraboloid_options.snooping_level = options.snooping_level;
      const Quadric candidate =
          QuadricOf(FitParaboloid(points, paraboloid_options).paraboloid).InFrame(centroid, scale);
      const double algebraic_cost = problem.MedianDistance();
      problem.SetParameters(candidate.coefficients);
      if (problem.MedianDistance() >= algebraic_cost) problem.SetParameters(start);
    } catch (const Error&) {
      // Not dish-like (e.g. a closed ellipsoid): the algebraic start stands.
    }
  }

  QuadricFit fit;
  Vector10d coefficients = start;
  Matrix10d covariance = Matrix10d::Zero();
  AssignLarge(fit.distances_m, points.size(), 0.0);
  if (options.geometric_refinement) {
    AssignLarge(fit.test_values, points.size(), 0.0);
    // 3.–4. Geometric refinement with data snooping.
    const internal::SnoopingOutcome outcome =
        internal::RunDataSnooping(problem, options.snooping_alpha, options.snooping_level,
                                  options.max_blunders, reporter, "quadric fit");
    coefficients = problem.Coefficients();
    fit.observations = outcome.state.used;
    fit.redundancy = outcome.redundancy_total;
    const double sigma0 = outcome.Sigma0();
    covariance = sigma0 * sigma0 * problem.TangentBasis() * outcome.state.cofactor *
                 problem.TangentBasis().transpose();
    fit.sigma0_m = sigma0 / scale;
    fit.test_alpha = outcome.test_alpha;
    fit.critical_value = outcome.critical_value;
    fit.cancelled = outcome.cancelled;
    for (int i = 0; i < n; ++i) {
      fit.distances_m[i] = outcome.state.residuals[i] / scale;
      fit.test_values[i] = outcome.test_values[i];
    }
    for (int i : outcome.set_aside) fit.blunders.push_back(points[i].id);
  } else {
    internal::Residuals(problem, &fit.distances_m);
    fit.observations = n;
    fit.redundancy = n - 9;
    double square_sum = 0;
    for (double& distance : fit.distances_m) {
      square_sum += distance * distance;
      distance /= scale;
    }
    fit.sigma0_m = std::sqrt(square_sum / fit.redundancy) / scale;
  }

  // 5. Classify in the normalised frame (well conditioned), then express in the input frame:
  //    p' = scale (p − centroid), i.e. p = centroid + p'/scale.
  Quadric normalised_quadric;
  normalised_quadric.coefficients = coefficients;
  fit.classification =
      ClassifyQuadric(normalised_quadric, covariance, options.classification_sigmas);
  const Matrix10d to_input = FrameChange(-scale * centroid, 1 / scale);
  Vector10d in_input = to_input * coefficients;
  const double length = in_input.norm();
  // Normalising u = v/‖v‖ has Jacobian (I − u uᵀ)/‖v‖.
  const Matrix10d normalise =
      (Matrix10d::Identity() - (in_input / length) * (in_input / length).transpose()) / length;
  fit.quadric.coefficients = in_input / length;
  fit.covariance = normalise * to_input * covariance * to_input.transpose() * normalise.transpose();
  // Centre and axes in the input frame (the eigenvalues stay those of the normalised frame).
  if (fit.classification.centre) {
    fit.classification.centre = centroid + *fit.classification.centre / scale;
  }
  return fit;
}

}  // namespace rtcal::surface
