#include "rtcal/surface/error_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"

#include "surface/iso_lines.h"
#include "surface/thin_plate_spline.h"

namespace rtcal::surface {
namespace {

// Above this many fitted points the spline is built on bin averages (see BinScatteredPoints).
constexpr int kMaxSplineNodes = 2000;
// More iso-levels than this make an unreadable picture and point to an interval in the wrong unit.

void CheckFinite(const ErrorMapPoint& point, std::size_t index, const char* field, double value) {
  if (!std::isfinite(value)) {
    throw InvalidArgumentError(fmt::format("points[{}].{} (id '{}')", index, field, point.id),
                               "a finite number", fmt::format("{}", value));
  }
}

void CheckPointsFinite(const std::vector<ErrorMapPoint>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    CheckFinite(points[k], k, "x_m", points[k].x_m);
    CheckFinite(points[k], k, "y_m", points[k].y_m);
    CheckFinite(points[k], k, "deviation_m", points[k].deviation_m);
  }
}

void CheckOptions(const ErrorMapOptions& o) {
  const OptionCheck require("ErrorMapOptions");
  require(std::isfinite(o.iso_interval_m) && o.iso_interval_m > 0.0, "iso_interval_m",
          "> 0 m and finite", fmt::format("{} m", o.iso_interval_m));
  require(std::isfinite(o.aperture_radius_m) && o.aperture_radius_m >= 0.0, "aperture_radius_m",
          ">= 0 m and finite (0: from the points)", fmt::format("{} m", o.aperture_radius_m));
  require(MetresPer(o.display_unit) > 0.0, "display_unit", "one of the LengthUnit values",
          static_cast<int>(o.display_unit));
  require(o.image_size_px >= 200 && o.image_size_px <= 8000, "image_size_px", "in [200, 8000] px",
          o.image_size_px);
  require(o.grid_size >= 11 && o.grid_size <= 2001, "grid_size", "in [11, 2001] nodes per side",
          o.grid_size);
  require(std::isfinite(o.smoothing) && o.smoothing >= 0.0, "smoothing", ">= 0 and finite",
          o.smoothing);
}

// The spline needs the points to span the plane: the smaller principal spread of the positions
// must not vanish against the larger (or against the aperture, for points all at one place).
void CheckSpread(const std::vector<Eigen::Vector2d>& positions_m, double aperture_radius_m) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : positions_m) mean += p;
  mean /= static_cast<double>(positions_m.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : positions_m) scatter += (p - mean) * (p - mean).transpose();
  scatter /= static_cast<double>(positions_m.size());
  const Eigen::Vector2d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter)
                                     .eigenvalues()
                                     .cwiseMax(0.0)
                                     .cwiseSqrt();  // ascending
  constexpr double kRelative = 1e-6;
  if (!(spread(0) > kRelative * std::max(spread(1), aperture_radius_m))) {
    throw GeometryError(fmt::format(
        "error-map points lie on one line (spread across it {:.3g} m, along it {:.3g} m): the "
        "deviations cannot be interpolated over the aperture; expected points spread in two "
        "directions",
        spread(0), spread(1)));
  }
}

}  // namespace

ErrorMap ComputeErrorMap(const std::vector<ErrorMapPoint>& points, const ErrorMapOptions& options) {
  CheckOptions(options);
  CheckPointsFinite(points);

  std::vector<Eigen::Vector2d> positions_m;
  std::vector<double> values_m;
  double max_radius_m = 0.0;
  for (const ErrorMapPoint& point : points) {
    max_radius_m = std::max(max_radius_m, std::hypot(point.x_m, point.y_m));
    if (point.flagged) continue;
    positions_m.emplace_back(point.x_m, point.y_m);
    values_m.push_back(point.deviation_m);
  }
  if (positions_m.size() < 3) {
    throw GeometryError(fmt::format(
        "error map needs at least 3 points that are not flagged, got {} ({} given, {} flagged)",
        positions_m.size(), points.size(), points.size() - positions_m.size()));
  }

  ErrorMap map;
  map.options = options;
  map.points = points;
  const double radius_m =
      options.aperture_radius_m > 0.0 ? options.aperture_radius_m : max_radius_m;
  if (!(radius_m > 0.0)) {
    throw GeometryError(
        "error-map aperture radius resolves to 0 m: every point lies at (0, 0); expected points "
        "spread over the aperture or ErrorMapOptions::aperture_radius_m > 0");
  }
  map.options.aperture_radius_m = radius_m;
  CheckSpread(positions_m, radius_m);

  map.fitted_point_count = static_cast<int>(positions_m.size());
  std::vector<Eigen::Vector2d> nodes_m = positions_m;
  std::vector<double> node_values_m = values_m;
  internal::BinScatteredPoints(nodes_m, node_values_m, kMaxSplineNodes);
  map.spline_node_count = static_cast<int>(nodes_m.size());
  const internal::ThinPlateSpline spline(nodes_m, node_values_m, radius_m, options.smoothing);

  double sum_squared = 0.0;
  for (std::size_t k = 0; k < positions_m.size(); ++k) {
    const double residual = values_m[k] - spline.Evaluate(positions_m[k]);
    sum_squared += residual * residual;
  }
  map.spline_rms_residual_m = std::sqrt(sum_squared / static_cast<double>(positions_m.size()));

  const int n = options.grid_size;
  map.grid_spacing_m = 2.0 * radius_m / (n - 1);
  map.grid_deviation_m.assign(static_cast<std::size_t>(n) * n, 0.0);
  map.grid_inside.assign(static_cast<std::size_t>(n) * n, 0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d node(map.NodeX(i), map.NodeY(j));
      const double value = spline.Evaluate(node);
      if (!std::isfinite(value)) {
        throw SolveError(fmt::format("thin-plate spline is not finite at ({:.6g}, {:.6g}) m",
                                     node.x(), node.y()));
      }
      const std::size_t index = static_cast<std::size_t>(j) * n + i;
      map.grid_deviation_m[index] = value;
      // A node counts as inside up to rounding of its coordinates.
      if (node.norm() <= radius_m * (1.0 + 1e-12)) {
        map.grid_inside[index] = 1;
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
    }
  }
  map.min_deviation_m = lo;
  map.max_deviation_m = hi;

  double interval = options.iso_interval_m;
  if (options.coarsen_iso_interval && std::isfinite(hi - lo) &&
      (hi - lo) / interval > kMaxIsoLines - 2) {
    // The smallest 1-2-5 step with at most kMaxIsoLines multiples in [lo, hi].
    const double needed = (hi - lo) / (kMaxIsoLines - 2);
    const double decade = std::pow(10.0, std::floor(std::log10(needed)));
    interval = 10.0 * decade;
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      if (mantissa * decade >= needed) {
        interval = mantissa * decade;
        break;
      }
    }
    map.requested_iso_interval_m = options.iso_interval_m;
    map.options.iso_interval_m = interval;
  }
  const double first = std::ceil(lo / interval);
  const double last = std::floor(hi / interval);
  if (!std::isfinite(first) || !std::isfinite(last) || last - first + 1 > kMaxIsoLines) {
    throw InvalidArgumentError(
        "ErrorMapOptions::iso_interval_m",
        fmt::format("large enough for at most {} iso-lines over the deviations {:.6g} .. {:.6g} m "
                    "(>= {:.3g} m)",
                    kMaxIsoLines, lo, hi, (hi - lo) / (kMaxIsoLines - 1)),
        fmt::format("{} m", interval));
  }
  const internal::SquareGrid grid{map.grid_deviation_m, n, -radius_m, map.grid_spacing_m};
  // Counted in integers: a double stepping by 1 stalls beyond 2^53.
  const auto level_count = static_cast<std::int64_t>(last - first) + 1;
  for (std::int64_t step = 0; step < level_count; ++step) {
    const double k = first + static_cast<double>(step);
    map.levels.push_back({k * interval, internal::TraceIsoLines(grid, k * interval, radius_m)});
  }
  return map;
}

}  // namespace rtcal::surface
