#include "rtcal/surface/quadric_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <memory>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/surface/paraboloid.h"

#include "data_snooping.h"
#include "small_solve.h"

namespace rtcal::surface {
namespace {

using Matrix10d = Eigen::Matrix<double, 10, 10>;
using Vector10d = Eigen::Matrix<double, 10, 1>;

// f(p)/‖∇f(p)‖ for a point in the normalised frame; the coefficients live on the unit sphere.
struct QuadricDistanceError {
  explicit QuadricDistanceError(const Eigen::Vector3d& point) : p_(point) {}

  template <typename T>
  bool operator()(const T* c, T* residual) const {
    using std::sqrt;
    const double x = p_.x(), y = p_.y(), z = p_.z();
    const T f = c[0] * x * x + c[1] * y * y + c[2] * z * z + c[3] * x * y + c[4] * x * z +
                c[5] * y * z + c[6] * x + c[7] * y + c[8] * z + c[9];
    const T gx = T(2) * c[0] * x + c[3] * y + c[4] * z + c[6];
    const T gy = T(2) * c[1] * y + c[3] * x + c[5] * z + c[7];
    const T gz = T(2) * c[2] * z + c[4] * x + c[5] * y + c[8];
    const T gradient = sqrt(gx * gx + gy * gy + gz * gz + T(1e-300));
    residual[0] = f / gradient;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& point) {
    return new ceres::AutoDiffCostFunction<QuadricDistanceError, 1, 10>(
        new QuadricDistanceError(point));
  }

  Eigen::Vector3d p_;
};

class QuadricProblem : public internal::SnoopableProblem {
 public:
  QuadricProblem(const MeasuredPoints& points, const std::vector<Eigen::Vector3d>& normalised,
                 double scale, const Vector10d& start)
      : points_(points), normalised_(normalised), scale_(scale), coefficients_(start) {}

  int Size() const override { return static_cast<int>(normalised_.size()); }
  int Unknowns() const override { return 9; }  // 10 coefficients less the fixed norm
  std::string Name(int i) const override { return points_[i].id; }
  // Unweighted distances in the normalised frame (`scale_` per metre).
  std::string DescribeSigma0(double sigma0) const override {
    return fmt::format("RMS distance {:.4g} mm", sigma0 / scale_ * 1e3);
  }
  const Vector10d& Coefficients() const { return coefficients_; }
  // Basis of the sphere's tangent space at the current coefficients (Ceres' own, so that the
  // covariance is in the same coordinates the solver used).
  Eigen::Matrix<double, 10, 9> TangentBasis() const {
    ceres::SphereManifold<10> sphere;
    Eigen::Matrix<double, 10, 9, Eigen::RowMajor> plus_jacobian;
    sphere.PlusJacobian(coefficients_.data(), plus_jacobian.data());
    return plus_jacobian;
  }
  // Robust cost of the current coefficients: the median absolute distance.
  double MedianDistance() const {
    const internal::LeastSquaresState s = Evaluate(std::vector<bool>(normalised_.size(), true));
    std::vector<double> d;
    for (double r : s.residuals) d.push_back(std::abs(r));
    return Median(std::move(d));
  }
  void SetCoefficients(const Vector10d& c) { coefficients_ = c.normalized(); }

  int Solve(const std::vector<bool>& active, double cauchy_scale) override {
    ceres::Problem problem;
    for (int i = 0; i < Size(); ++i) {
      if (!active[i]) continue;
      problem.AddResidualBlock(QuadricDistanceError::Create(normalised_[i]),
                               cauchy_scale > 0 ? new ceres::CauchyLoss(cauchy_scale) : nullptr,
                               coefficients_.data());
    }
    problem.SetManifold(coefficients_.data(), new ceres::SphereManifold<10>());
    const int iterations = internal::SolveSmallProblem(problem, "quadric fit");
    coefficients_.normalize();
    return iterations;
  }

  // Residuals and tangent-space Jacobian rows at the current coefficients.
  internal::LeastSquaresState Evaluate(const std::vector<bool>& active) const override {
    const Eigen::Matrix<double, 10, 9> basis = TangentBasis();
    std::vector<std::string> names;
    for (int k = 1; k <= 9; ++k) names.push_back(fmt::format("tangent direction {}", k));
    return internal::EvaluateObservations(
        active, names, "quadric",
        "the points do not determine a general quadric (too few, or on a plane or conic)",
        [&](int i, double* residual, Eigen::VectorXd* row) {
          const std::unique_ptr<ceres::CostFunction> cost(
              QuadricDistanceError::Create(normalised_[i]));
          const double* parameters[] = {coefficients_.data()};
          Eigen::Matrix<double, 1, 10> ambient;
          double* jacobians[] = {ambient.data()};
          cost->Evaluate(parameters, residual, jacobians);
          *row = (ambient * basis).transpose();
        });
  }

 private:
  const MeasuredPoints& points_;
  const std::vector<Eigen::Vector3d>& normalised_;
  double scale_;  // normalised coordinates per metre
  Vector10d coefficients_;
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
  const auto k = static_cast<std::size_t>(type);
  return k < std::size(kNames) ? kNames[k] : "unknown";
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
  internal::CheckPositionsFinite(points);
  // 1. Centre and scale to unit RMS radius.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p.position_m;
  centroid /= n;
  double spread = 0;
  for (const auto& p : points) spread += (p.position_m - centroid).squaredNorm();
  const double scale = 1 / std::sqrt(spread / n);
  if (!std::isfinite(scale)) throw GeometryError("all points coincide");
  std::vector<Eigen::Vector3d> normalised;
  normalised.reserve(points.size());
  for (const auto& p : points) normalised.push_back(scale * (p.position_m - centroid));

  // 2. Normalised algebraic fit: the smallest eigenvector of the monomials' scatter matrix.
  Matrix10d scatter = Matrix10d::Zero();
  for (const auto& p : normalised) {
    const Vector10d m = QuadricMonomials<double>(p);
    scatter.noalias() += m * m.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix10d> algebraic(scatter);
  const Eigen::VectorXd& values = algebraic.eigenvalues();
  if (values[1] - values[0] <= 1e-12 * values[9]) {
    throw GeometryError(
        "the points do not determine a general quadric: they lie on a plane, a conic or a line "
        "(the algebraic fit has several equally good solutions)");
  }
  const Vector10d start = algebraic.eigenvectors().col(0);
  QuadricProblem problem(points, normalised, scale, start);
  if (options.geometric_refinement && options.snooping_alpha > 0) {
    // The algebraic fit has no robustness: a group of blunders can turn it into another surface
    // altogether. A surface measured for calibration is usually a dish, so the robust
    // paraboloid-constrained fit is a second start; the one with the smaller median distance wins.
    try {
      ParaboloidFitOptions paraboloid_options;
      paraboloid_options.use_point_covariances = false;
      const Quadric candidate =
          QuadricOf(FitParaboloid(points, paraboloid_options).paraboloid).InFrame(centroid, scale);
      const double algebraic_cost = problem.MedianDistance();
      problem.SetCoefficients(candidate.coefficients);
      if (problem.MedianDistance() >= algebraic_cost) problem.SetCoefficients(start);
    } catch (const Error&) {
      // Not dish-like (e.g. a closed ellipsoid): the algebraic start stands.
    }
  }

  QuadricFit fit;
  Vector10d coefficients = start;
  Matrix10d covariance = Matrix10d::Zero();
  fit.distances_m.assign(points.size(), 0.0);
  fit.test_values.assign(points.size(), 0.0);
  if (options.geometric_refinement) {
    // 3.–4. Geometric refinement with data snooping.
    const internal::SnoopingOutcome outcome = internal::RunDataSnooping(
        problem, options.snooping_alpha, options.max_blunders, reporter, "quadric fit");
    coefficients = problem.Coefficients();
    fit.observations = outcome.state.used;
    fit.redundancy = outcome.redundancy_total;
    const double sigma0 =
        fit.redundancy > 0 ? std::sqrt(outcome.state.weighted_square_sum / fit.redundancy) : 0.0;
    covariance = sigma0 * sigma0 * problem.TangentBasis() * outcome.state.cofactor *
                 problem.TangentBasis().transpose();
    fit.sigma0_m = sigma0 / scale;
    fit.critical_value = outcome.critical_value;
    fit.cancelled = outcome.cancelled;
    for (int i = 0; i < n; ++i) {
      fit.distances_m[i] = outcome.state.residuals[i] / scale;
      fit.test_values[i] = outcome.test_values[i];
    }
    for (int i : outcome.set_aside) fit.blunders.push_back(points[i].id);
  } else {
    std::vector<bool> all(points.size(), true);
    const internal::LeastSquaresState state = problem.Evaluate(all);
    fit.observations = n;
    fit.redundancy = n - 9;
    for (int i = 0; i < n; ++i) fit.distances_m[i] = state.residuals[i] / scale;
    fit.sigma0_m = std::sqrt(state.weighted_square_sum / fit.redundancy) / scale;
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
