#include "rtcal/surface/feed.h"

#include <cmath>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"

#include "paraboloid_model.h"

namespace rtcal::surface {
namespace {

constexpr int kFigures = 8;
using Figures = Eigen::Matrix<double, kFigures, 1>;

/// The best-fit paraboloid moved by `delta` in its own dish-frame parameters, as the fit's
/// covariance defines them: vertex along the dish axes, small rotations about dish x then y.
Paraboloid Moved(const Paraboloid& fitted, const Eigen::Matrix<double, 6, 1>& delta) {
  Paraboloid moved = fitted;
  moved.vertex_m += fitted.data_from_dish * delta.head<3>();
  moved.data_from_dish =
      fitted.data_from_dish * internal::TiltRotation(delta[kTiltX], delta[kTiltY]);
  moved.focal_length_m += delta[kFocalLength];
  return moved;
}

Eigen::Vector3d Focus(const Paraboloid& p) { return p.vertex_m + p.focal_length_m * p.Axis(); }

/// [vertex shift, axis tilt, focus shift] of `p` in the design axes.
Figures InDesignAxes(const Paraboloid& p, const Paraboloid& design) {
  const Eigen::Matrix3d to_design = design.data_from_dish.transpose();
  const Eigen::Vector3d axis = to_design * p.Axis();
  Figures out;
  out.head<3>() = to_design * (p.vertex_m - design.vertex_m);
  out[3] = std::atan2(axis.x(), axis.z());
  out[4] = std::atan2(axis.y(), axis.z());
  out.tail<3>() = to_design * (Focus(p) - Focus(design));
  return out;
}

template <int N>
Estimate<N> Part(const Figures& value, const Eigen::Matrix<double, kFigures, kFigures>& covariance,
                 int first) {
  return {value.segment<N>(first), covariance.block<N, N>(first, first)};
}

}  // namespace

const char* FeedFigureName(int index) {
  static constexpr const char* kNames[kFigures] = {
      "vertex shift x",      "vertex shift y", "vertex shift z", "axis tilt towards x",
      "axis tilt towards y", "focus shift x",  "focus shift y",  "focus shift z"};
  return index >= 0 && index < kFigures ? kNames[index] : "?";
}

FeedPosition FeedPositionFrom(const ParaboloidFit& fit, const Paraboloid& design) {
  if (!(design.focal_length_m > 0) || !std::isfinite(design.focal_length_m)) {
    throw InvalidArgumentError("design focal length", "> 0 m",
                               fmt::format("{} m", design.focal_length_m));
  }
  const Paraboloid& p = fit.paraboloid;
  if (!(p.Axis().dot(design.Axis()) > 0)) {
    throw InvalidArgumentError(
        "best-fit axis", "within 90° of the design axis",
        fmt::format("an angle of {:.1f}°",
                    std::acos(std::clamp(p.Axis().dot(design.Axis()), -1.0, 1.0)) * 180 / M_PI));
  }
  // The Jacobian by central differences: the figures are smooth closed forms of the six
  // parameters, and differencing the one function that defines them keeps the σ consistent with
  // the values (an analytic form would repeat every convention above once more).
  Eigen::Matrix<double, kFigures, 6> jacobian;
  Eigen::Matrix<double, 3, 6> vertex_jacobian, focus_jacobian;
  for (int k = 0; k < 6; ++k) {
    const double h = k == kTiltX || k == kTiltY ? 1e-7 : 1e-7 * std::max(1.0, p.focal_length_m);
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
    delta[k] = h;
    const Paraboloid plus = Moved(p, delta), minus = Moved(p, -delta);
    jacobian.col(k) = (InDesignAxes(plus, design) - InDesignAxes(minus, design)) / (2 * h);
    vertex_jacobian.col(k) = (plus.vertex_m - minus.vertex_m) / (2 * h);
    focus_jacobian.col(k) = (Focus(plus) - Focus(minus)) / (2 * h);
  }
  FeedPosition out;
  const Figures value = InDesignAxes(p, design);
  out.covariance = jacobian * fit.covariance * jacobian.transpose();
  out.vertex_shift = Part<3>(value, out.covariance, 0);
  out.axis_tilt = Part<2>(value, out.covariance, 3);
  out.focus_shift = Part<3>(value, out.covariance, 5);
  for (int a = 0; a < kFigures; ++a) {
    for (int b = 0; b < kFigures; ++b) {
      const double d = std::sqrt(std::max(0.0, out.covariance(a, a) * out.covariance(b, b)));
      out.correlation(a, b) = a == b ? 1.0 : (d > 0 ? out.covariance(a, b) / d : 0.0);
    }
  }
  out.focal_length_change.value[0] = p.focal_length_m - design.focal_length_m;
  out.focal_length_change.covariance(0, 0) = fit.covariance(kFocalLength, kFocalLength);

  out.vertex_site.value = p.vertex_m;
  out.vertex_site.covariance = vertex_jacobian * fit.covariance * vertex_jacobian.transpose();
  out.focus_site.value = Focus(p);
  out.focus_site.covariance = focus_jacobian * fit.covariance * focus_jacobian.transpose();
  out.focus_shift_site.value = Focus(p) - Focus(design);
  out.focus_shift_site.covariance = out.focus_site.covariance;
  out.axis_site = p.Axis();
  out.design_focus_site = Focus(design);
  return out;
}

FocalLengthComparison CompareFocalLengths(double focal_m, double sigma_m, double other_m,
                                          double other_sigma_m, double alpha) {
  if (!(sigma_m >= 0) || !std::isfinite(sigma_m) || !(other_sigma_m >= 0) ||
      !std::isfinite(other_sigma_m)) {
    throw InvalidArgumentError("focal length standard errors", "finite and >= 0",
                               fmt::format("{} m and {} m", sigma_m, other_sigma_m));
  }
  if (!(alpha > 0 && alpha < 1)) {
    throw InvalidArgumentError("significance level", "in (0, 1)", fmt::format("{}", alpha));
  }
  FocalLengthComparison out;
  out.difference_m = focal_m - other_m;
  out.sigma_m = std::hypot(sigma_m, other_sigma_m);
  out.critical_value = NormalCriticalValue(alpha);
  out.test_value = out.sigma_m > 0 ? std::abs(out.difference_m) / out.sigma_m : 0.0;
  out.consistent = out.sigma_m > 0 ? out.test_value <= out.critical_value : out.difference_m == 0.0;
  return out;
}

}  // namespace rtcal::surface
