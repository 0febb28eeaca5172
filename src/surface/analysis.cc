#include "rtcal/surface/analysis.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"

#include "data_snooping.h"
#include "plane_fit.h"

namespace rtcal::surface {
namespace {

void CheckSameSize(const std::vector<SurfaceDeviation>& deviations, const MeasuredPoints& points) {
  if (deviations.size() != points.size()) {
    throw InvalidArgumentError("deviations", fmt::format("one per point ({})", points.size()),
                               fmt::format("{}", deviations.size()));
  }
}

// (4π ε / λ)², the exponent of Ruze's formula.
double RuzeExponent(double rms_half_path_m, double frequency_hz) {
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz) || !(rms_half_path_m >= 0) ||
      !std::isfinite(rms_half_path_m)) {
    throw InvalidArgumentError("Ruze gain loss", "a finite frequency > 0 Hz and RMS >= 0 m",
                               fmt::format("{} Hz, {} m", frequency_hz, rms_half_path_m));
  }
  const double phase = 4 * kPi * rms_half_path_m * frequency_hz / kSpeedOfLight;
  return phase * phase;
}

}  // namespace

Paraboloid AxesFromRim(const MeasuredPoints& points, const std::vector<std::string>& rim_ids,
                       double design_focal_length_m) {
  if (!(design_focal_length_m > 0)) {
    throw InvalidArgumentError("design focal length", "> 0 m",
                               fmt::format("{} m", design_focal_length_m));
  }
  std::map<std::string, Eigen::Vector3d> by_id;
  Eigen::Vector3d centroid_all = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    by_id[p.id] = p.position_m;
    centroid_all += p.position_m;
  }
  centroid_all /= std::max<size_t>(1, points.size());
  if (rim_ids.size() < 3) {
    throw GeometryError(
        fmt::format("the rim plane needs at least 3 rim points, got {}", rim_ids.size()));
  }
  std::vector<Eigen::Vector3d> rim;
  for (const auto& id : rim_ids) {
    const auto it = by_id.find(id);
    if (it == by_id.end()) {
      throw InvalidArgumentError("rim point id", "one of the measured points",
                                 fmt::format("'{}'", id));
    }
    rim.push_back(it->second);
  }
  const internal::PlaneFit plane =
      internal::FitPlane(rim, "the rim points are collinear: they do not define a plane");
  const Eigen::Vector3d& centroid = plane.centroid;
  Eigen::Matrix3d frame = plane.frame;
  // The axis points from the dish's interior points towards the rim plane (the open side).
  if (frame.col(2).dot(centroid - centroid_all) < 0) frame.col(2) = -frame.col(2);
  if (frame.determinant() < 0) frame.col(1) = -frame.col(1);
  // The plane fit's x and y are the rim's principal directions, an azimuth of no meaning.
  frame = WithDataAzimuth(Paraboloid{Eigen::Vector3d::Zero(), frame, 1.0}).data_from_dish;

  // Circle x² + y² + a x + b y + c = 0 through the rim points in the plane (linear least squares).
  Eigen::MatrixXd design(rim.size(), 3);
  Eigen::VectorXd rhs(rim.size());
  for (size_t i = 0; i < rim.size(); ++i) {
    const Eigen::Vector3d q = frame.transpose() * (rim[i] - centroid);
    design.row(i) << q.x(), q.y(), 1.0;
    rhs[i] = -(q.x() * q.x() + q.y() * q.y());
  }
  const Eigen::Vector3d circle = design.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector2d centre_2d(-circle[0] / 2, -circle[1] / 2);
  const double radius2 = centre_2d.squaredNorm() - circle[2];
  if (!(radius2 > 0)) throw GeometryError("the rim points do not lie on a circle");

  const Eigen::Vector3d rim_centre =
      centroid + frame * Eigen::Vector3d(centre_2d.x(), centre_2d.y(), 0);
  return {rim_centre - frame.col(2) * radius2 / (4 * design_focal_length_m), frame,
          design_focal_length_m};
}

std::vector<SurfaceDeviation> DeviationsFrom(const Paraboloid& design,
                                             const MeasuredPoints& points) {
  std::vector<SurfaceDeviation> deviations;
  deviations.reserve(points.size());
  for (const auto& p : points) deviations.push_back(DeviationFrom(design, p.position_m));
  return deviations;
}

double VertexHeightOffset(const std::vector<SurfaceDeviation>& deviations,
                          const MeasuredPoints& points, const std::set<std::string>& exclude) {
  CheckSameSize(deviations, points);
  std::vector<double> axial;
  for (size_t i = 0; i < deviations.size(); ++i)
    if (!exclude.count(points[i].id)) axial.push_back(deviations[i].axial_m);
  return Median(std::move(axial));
}

FocalLengths FocalLengthsFrom(const Paraboloid& axes, const MeasuredPoints& points,
                              const FocalLengthOptions& options) {
  if (options.zones < 1 || options.zones > kMaxFocalZones) {
    throw InvalidArgumentError("focal zones", fmt::format("1 … {}", kMaxFocalZones),
                               fmt::format("{}", options.zones));
  }
  FocalLengths out;
  std::vector<Eigen::Vector3d> dish;
  double max_radius = 0;
  for (const auto& p : points) {
    dish.push_back(axes.ToDish(p.position_m));
    max_radius = std::max(max_radius, std::hypot(dish.back().x(), dish.back().y()));
  }
  if (!(max_radius > 0)) {
    throw GeometryError("every point lies on the axis: p = r²/z cannot give a focal length");
  }
  out.zones.resize(options.zones);
  for (int z = 0; z < options.zones; ++z) {
    out.zones[z].inner_radius_m = max_radius * z / options.zones;
    out.zones[z].outer_radius_m = max_radius * (z + 1) / options.zones;
  }
  std::vector<std::vector<double>> zone_values(options.zones);
  std::vector<double> all;
  for (size_t i = 0; i < points.size(); ++i) {
    const double r = std::hypot(dish[i].x(), dish[i].y());
    const bool usable = !options.exclude.count(points[i].id) && dish[i].z() > 0 &&
                        r >= options.min_radius_fraction * max_radius;
    if (!usable) {
      out.per_point_m.emplace_back();
      continue;
    }
    const double f = r * r / dish[i].z() / 4;
    out.per_point_m.emplace_back(f);
    all.push_back(f);
    const int zone = std::min(options.zones - 1, static_cast<int>(r / max_radius * options.zones));
    zone_values[zone].push_back(f);
  }
  auto mean_and_error = [](const std::vector<double>& v, double* mean, double* error) {
    *mean = *error = 0;
    if (v.empty()) return;
    for (double x : v) *mean += x;
    *mean /= v.size();
    if (v.size() < 2) return;
    double ss = 0;
    for (double x : v) ss += (x - *mean) * (x - *mean);
    *error = std::sqrt(ss / (v.size() - 1) / v.size());
  };
  mean_and_error(all, &out.mean_m, &out.standard_error_m);
  out.points = static_cast<int>(all.size());
  for (int z = 0; z < options.zones; ++z) {
    out.zones[z].points = static_cast<int>(zone_values[z].size());
    mean_and_error(zone_values[z], &out.zones[z].mean_m, &out.zones[z].standard_error_m);
  }
  return out;
}

SurfaceFigures FiguresOf(const std::vector<SurfaceDeviation>& deviations,
                         const MeasuredPoints& points, const IlluminationTaper& taper,
                         const std::set<std::string>& exclude) {
  CheckSameSize(deviations, points);
  taper.Validate();
  SurfaceFigures figures;
  double max_radius = 0;
  for (const auto& d : deviations) max_radius = std::max(max_radius, d.radius_m);
  const double aperture = taper.aperture_radius_m > 0 ? taper.aperture_radius_m : max_radius;
  double axial = 0, normal = 0, half = 0, weighted = 0, weights = 0;
  for (size_t i = 0; i < deviations.size(); ++i) {
    if (exclude.count(points[i].id)) continue;
    const SurfaceDeviation& d = deviations[i];
    axial += d.axial_m * d.axial_m;
    normal += d.normal_m * d.normal_m;
    half += d.half_path_m * d.half_path_m;
    const double w = aperture > 0 ? taper.Amplitude(d.radius_m, aperture) : 1.0;
    weighted += w * d.half_path_m * d.half_path_m;
    weights += w;
    ++figures.points;
  }
  if (figures.points == 0) return figures;
  figures.rms_axial_m = std::sqrt(axial / figures.points);
  figures.rms_normal_m = std::sqrt(normal / figures.points);
  figures.rms_half_path_m = std::sqrt(half / figures.points);
  figures.rms_half_path_weighted_m = weights > 0 ? std::sqrt(weighted / weights) : 0;
  figures.diameter_m = 2 * max_radius;
  figures.diameter_over_rms =
      figures.rms_half_path_m > 0 ? figures.diameter_m / figures.rms_half_path_m : 0;
  return figures;
}

double RuzeGainFactor(double rms_half_path_m, double frequency_hz) {
  return std::exp(-RuzeExponent(rms_half_path_m, frequency_hz));
}

double RuzeLossDb(double rms_half_path_m, double frequency_hz) {
  return 10 * std::log10(std::exp(1.0)) * RuzeExponent(rms_half_path_m, frequency_hz);
}

double TaperEfficiency(const IlluminationTaper& taper) {
  taper.Validate();
  if (taper.IsUniform()) return 1.0;
  // On the unit aperture (η does not depend on a): Simpson's rule for ∫E u du and ∫E² u du.
  constexpr int kIntervals = 2000;
  double field = 0, power = 0;
  for (int k = 0; k <= kIntervals; ++k) {
    const double u = static_cast<double>(k) / kIntervals;
    const double w = (k == 0 || k == kIntervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const double e = taper.Amplitude(u, 1.0);
    field += w * e * u;
    power += w * e * e * u;
  }
  const double h = 1.0 / (3.0 * kIntervals);
  field *= h;
  power *= h;
  return power > 0 ? field * field / (0.5 * power) : 0.0;
}

}  // namespace rtcal::surface
