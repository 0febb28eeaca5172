#include "rtcal/camera/interior_orientation.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::camera {

namespace {

struct TransformEntry {
  const char* name;
  int parameters;
};

// Indexed by FiducialTransform (a value outside it: "unknown", 0 parameters).
constexpr TransformEntry kTransforms[] = {
    {"auto", 0}, {"similarity", 4}, {"affine", 6}, {"projective", 8}};
static_assert(std::size(kTransforms) ==
                  static_cast<std::size_t>(FiducialTransform::kProjective) + 1,
              "one entry per FiducialTransform");

int MinimumFiducials(FiducialTransform transform) {
  return FiducialTransformParameterCount(transform) / 2;
}

// Centres the comparator coordinates and scales them to unit RMS distance, so that the design
// matrix of the linear fits is well conditioned whatever the comparator's origin. Returns the
// normalising matrix N (normalised = N · comparator).
Eigen::Matrix3d Normaliser(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& point : points) centroid += point;
  centroid /= static_cast<double>(points.size());
  double sum_sq = 0.0;
  for (const auto& point : points) sum_sq += (point - centroid).squaredNorm();
  const double rms = std::sqrt(sum_sq / static_cast<double>(points.size()));
  if (!(rms > 0.0)) {
    throw GeometryError("interior orientation: the measured fiducials all coincide");
  }
  Eigen::Matrix3d normaliser = Eigen::Matrix3d::Identity();
  normaliser.topLeftCorner<2, 2>() /= rms;
  normaliser.topRightCorner<2, 1>() = -centroid / rms;
  return normaliser;
}

// Linear least squares for the similarity or affine image_from_normalised; throws on a rank
// defect (collinear fiducials leave the affine shear undetermined).
Eigen::Matrix3d FitLinear(FiducialTransform transform, const std::vector<Eigen::Vector2d>& from,
                          const std::vector<Eigen::Vector2d>& to) {
  const bool affine = transform == FiducialTransform::kAffine;
  const Eigen::Index n = static_cast<Eigen::Index>(from.size());
  const int unknowns = affine ? 6 : 4;
  Eigen::MatrixXd design = Eigen::MatrixXd::Zero(2 * n, unknowns);
  Eigen::VectorXd observed(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = from[i].x();
    const double y = from[i].y();
    if (affine) {  // x' = a·x + b·y + e,  y' = c·x + d·y + f
      design.row(2 * i) << x, y, 0, 0, 1, 0;
      design.row(2 * i + 1) << 0, 0, x, y, 0, 1;
    } else {  // x' = a·x − b·y + e,  y' = b·x + a·y + f
      design.row(2 * i) << x, -y, 1, 0;
      design.row(2 * i + 1) << y, x, 0, 1;
    }
    observed.segment<2>(2 * i) = to[i];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < unknowns) {
    throw GeometryError(fmt::format(
        "interior orientation: the {} measured fiducials are collinear, the {} transformation is "
        "undetermined",
        n, FiducialTransformName(transform)));
  }
  const Eigen::VectorXd solution = qr.solve(observed);
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  if (affine) {
    matrix << solution[0], solution[1], solution[4], solution[2], solution[3], solution[5], 0, 0, 1;
  } else {
    matrix << solution[0], -solution[1], solution[2], solution[1], solution[0], solution[3], 0, 0,
        1;
  }
  return matrix;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& matrix, const Eigen::Vector2d& point) {
  return (matrix * point.homogeneous()).hnormalized();
}

// The projective fit: the normalised DLT (Hartley & Zisserman, Multiple View Geometry, 2nd ed.,
// algorithm 4.2) for a start, then Gauss–Newton on the image-frame residuals, which is the
// least-squares criterion the residuals and their RMS report. Written on Eigen's SVD and QR rather
// than taken from cv::findHomography because OpenCV converts the points to 32-bit floats, which
// caps the fit at about 1e-7 of the plate size (nanometres to tens of nanometres), no longer
// negligible beside a noise-free check or a well-measured plate.
Eigen::Matrix3d FitProjective(const std::vector<Eigen::Vector2d>& from,
                              const std::vector<Eigen::Vector2d>& to) {
  const Eigen::Index n = static_cast<Eigen::Index>(from.size());
  const Eigen::Matrix3d to_normaliser = Normaliser(to);
  Eigen::MatrixXd design(2 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = from[i].x();
    const double y = from[i].y();
    const Eigen::Vector2d target = Apply(to_normaliser, to[i]);
    design.row(2 * i) << 0, 0, 0, -x, -y, -1, target.y() * x, target.y() * y, target.y();
    design.row(2 * i + 1) << x, y, 1, 0, 0, 0, -target.x() * x, -target.x() * y, -target.x();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeFullV);
  const Eigen::VectorXd& singular = svd.singularValues();
  // A second (near-)null vector: the fiducials do not fix a unique projective transformation.
  if (!(singular[7] > 1e-10 * singular[0])) {
    throw GeometryError(
        fmt::format("interior orientation: the {} measured fiducials do not determine a projective "
                    "transformation (three of four collinear?)",
                    n));
  }
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d matrix;
  matrix << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8];
  matrix = to_normaliser.inverse() * matrix;
  matrix /= matrix(2, 2);

  // Gauss–Newton in the eight parameters with h33 = 1; from the DLT start it converges in a few
  // steps.
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::MatrixXd jacobian(2 * n, 8);
    Eigen::VectorXd residual(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x = from[i].x();
      const double y = from[i].y();
      const Eigen::Vector3d mapped = matrix * Eigen::Vector3d(x, y, 1.0);
      const double w = mapped.z();
      const double u = mapped.x() / w;
      const double v = mapped.y() / w;
      residual.segment<2>(2 * i) = Eigen::Vector2d(u, v) - to[i];
      jacobian.row(2 * i) << x / w, y / w, 1 / w, 0, 0, 0, -u * x / w, -u * y / w;
      jacobian.row(2 * i + 1) << 0, 0, 0, x / w, y / w, 1 / w, -v * x / w, -v * y / w;
    }
    const Eigen::VectorXd step = jacobian.colPivHouseholderQr().solve(-residual);
    for (int k = 0; k < 8; ++k) matrix(k / 3, k % 3) += step[k];
    if (step.norm() <= 1e-15 * matrix.norm()) break;
  }
  if (!matrix.allFinite()) {
    throw GeometryError("interior orientation: the projective fit diverged");
  }
  return matrix;
}

}  // namespace

const char* FiducialTransformName(FiducialTransform transform) noexcept {
  const auto k = static_cast<std::size_t>(transform);
  return k < std::size(kTransforms) ? kTransforms[k].name : "unknown";
}

int FiducialTransformParameterCount(FiducialTransform transform) noexcept {
  const auto k = static_cast<std::size_t>(transform);
  return k < std::size(kTransforms) ? kTransforms[k].parameters : 0;
}

FiducialTransform ChooseFiducialTransform(int fiducial_count) {
  if (fiducial_count < 2) {
    throw GeometryError(fmt::format(
        "interior orientation needs at least 2 measured fiducials, got {}", fiducial_count));
  }
  if (fiducial_count < 4) return FiducialTransform::kSimilarity;
  if (fiducial_count < 6) return FiducialTransform::kAffine;
  return FiducialTransform::kProjective;
}

InteriorOrientation InteriorOrientation::Fit(const std::vector<Fiducial>& calibrated,
                                             const std::vector<FiducialObservation>& measured,
                                             const InteriorOrientationOptions& options) {
  std::map<std::string, Eigen::Vector2d> calibrated_by_id;
  for (const auto& fiducial : calibrated) {
    if (!calibrated_by_id.emplace(fiducial.id, fiducial.point_in_image).second) {
      throw InvalidArgumentError(
          fmt::format("calibrated fiducial id '{}' appears twice", fiducial.id));
    }
  }
  std::vector<Eigen::Vector2d> from;
  std::vector<Eigen::Vector2d> to;
  std::set<std::string> seen;
  for (const auto& observation : measured) {
    const auto found = calibrated_by_id.find(observation.id);
    if (found == calibrated_by_id.end()) {
      throw InvalidArgumentError(fmt::format("fiducial '{}'", observation.id),
                                 "one of the calibrated fiducials", "an unknown id");
    }
    if (!seen.insert(observation.id).second) {
      throw InvalidArgumentError(fmt::format("fiducial '{}' is measured twice", observation.id));
    }
    if (!observation.point_in_comparator.allFinite()) {
      throw InvalidArgumentError(
          fmt::format("fiducial '{}' comparator coordinates", observation.id), "finite",
          "a non-finite value");
    }
    from.push_back(observation.point_in_comparator);
    to.push_back(found->second);
  }

  const int n = static_cast<int>(measured.size());
  InteriorOrientation result;
  result.transform_ = options.transform == FiducialTransform::kAuto ? ChooseFiducialTransform(n)
                                                                    : options.transform;
  if (n < MinimumFiducials(result.transform_)) {
    throw GeometryError(fmt::format(
        "interior orientation: a {} transformation needs at least {} measured fiducials, got {}",
        FiducialTransformName(result.transform_), MinimumFiducials(result.transform_), n));
  }

  const Eigen::Matrix3d normaliser = Normaliser(from);
  std::vector<Eigen::Vector2d> normalised;
  normalised.reserve(from.size());
  for (const auto& point : from) normalised.push_back(Apply(normaliser, point));
  Eigen::Matrix3d image_from_normalised;
  if (result.transform_ == FiducialTransform::kProjective) {
    image_from_normalised = FitProjective(normalised, to);
  } else {
    image_from_normalised = FitLinear(result.transform_, normalised, to);
  }
  result.image_from_comparator_ = image_from_normalised * normaliser;
  result.image_from_comparator_ /= result.image_from_comparator_(2, 2);

  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d residual = Apply(result.image_from_comparator_, from[i]) - to[i];
    result.residuals_.push_back({measured[i].id, residual});
    sum_sq += residual.squaredNorm();
  }
  result.rms_m_ = std::sqrt(sum_sq / n);
  result.redundancy_ = 2 * n - FiducialTransformParameterCount(result.transform_);
  if (result.redundancy_ > 0) result.sigma0_m_ = std::sqrt(sum_sq / result.redundancy_);

  // The largest residual is the likeliest blunder; name that one.
  if (options.tolerance_m && n > 0) {
    const auto worst = std::max_element(
        result.residuals_.begin(), result.residuals_.end(), [](const auto& a, const auto& b) {
          return a.residual_m.squaredNorm() < b.residual_m.squaredNorm();
        });
    const double length = worst->residual_m.norm();
    if (length > *options.tolerance_m) {
      const std::string source =
          options.tolerance_source.empty() ? "" : " of " + options.tolerance_source;
      throw InputError(
          fmt::format("fiducial '{}' residual {:.4f} mm after the {} interior orientation exceeds "
                      "the tolerance {:.4f} mm (plate.fiducial_tolerance{}); is the mark "
                      "misidentified or mismeasured?",
                      worst->id, length * 1e3, FiducialTransformName(result.transform_),
                      *options.tolerance_m * 1e3, source),
          InputLocation{options.measurement_source, 0, 0, "fiducial " + worst->id});
    }
  }
  return result;
}

Eigen::Vector2d InteriorOrientation::ImageFromComparator(
    const Eigen::Vector2d& point_in_comparator) const {
  return Apply(image_from_comparator_, point_in_comparator);
}

Eigen::Vector2d InteriorOrientation::ComparatorFromImage(
    const Eigen::Vector2d& point_in_image) const {
  return Apply(image_from_comparator_.inverse(), point_in_image);
}

}  // namespace rtcal::camera
