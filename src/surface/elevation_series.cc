#include "rtcal/surface/elevation_series.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"

#include "paraboloid_model.h"

namespace rtcal::surface {
namespace {

using internal::TiltRotation;

constexpr double kDistinctElevation_rad = 1e-4;  // about 20″: closer surveys are one elevation
constexpr double kTiltStep_rad = 1e-6;  // central differences: error ~ step², far below σ

// The elevation an option or survey gives, checked.
void CheckElevation(double elevation_rad, const std::string& what) {
  if (!std::isfinite(elevation_rad) || elevation_rad < 0 || elevation_rad > kPi / 2 + 1e-12) {
    throw InvalidArgumentError(what, "within 0 … 90°", fmt::format("{}°", elevation_rad / kDegree));
  }
}

// Tilts (x, y) of an axis given in some axes: a = Ry(ty) Rx(tx) ẑ.
Eigen::Vector2d TiltsOf(const Eigen::Vector3d& axis) {
  return {std::atan2(-axis.y(), std::hypot(axis.x(), axis.z())), std::atan2(axis.x(), axis.z())};
}

std::vector<double> DistinctElevations(const std::vector<ElevationSurvey>& surveys) {
  std::vector<double> all;
  for (const auto& s : surveys) all.push_back(s.elevation_rad);
  std::sort(all.begin(), all.end());
  std::vector<double> distinct;
  for (double e : all) {
    if (distinct.empty() || e - distinct.back() > kDistinctElevation_rad) distinct.push_back(e);
  }
  return distinct;
}

std::string Degrees(const std::vector<double>& elevations_rad) {
  std::vector<std::string> shown;
  for (double e : elevations_rad) shown.push_back(fmt::format("{:g}°", e / kDegree));
  return fmt::format("{}", fmt::join(shown, ", "));
}

ElevationModel ResolveModel(ElevationModel asked, const std::vector<double>& distinct,
                            std::size_t surveys, std::vector<std::string>& warnings) {
  const int have = static_cast<int>(distinct.size());
  if (asked == ElevationModel::kAuto) {
    if (have >= 3) return ElevationModel::kHomologous;
    if (have == 2) {
      warnings.push_back(
          "two elevations only: the linear model p_r + a (sin ε − sin ε_r) is fitted; the "
          "homologous model needs a third elevation to separate the gravity components along and "
          "across the axis");
      return ElevationModel::kLinear;
    }
    throw GeometryError(fmt::format(
        "the elevation dependence is undetermined: the series has {} survey{} at one elevation "
        "({}); survey at least 1 more elevation for the linear model, 2 more for the homologous "
        "one (or ask for the constant model)",
        surveys, surveys == 1 ? "" : "s", Degrees(distinct)));
  }
  const int need = CoefficientsOf(asked);
  if (have < need) {
    throw GeometryError(fmt::format(
        "the {} model has {} coefficients per parameter and needs surveys at {} distinct "
        "elevations; the series has {} ({}): survey {} more elevation{}",
        ElevationModelName(asked), need, need, have, Degrees(distinct), need - have,
        need - have == 1 ? "" : "s"));
  }
  return asked;
}

// Inverse of a symmetric positive-definite block, or nothing when it is not.
std::optional<Eigen::MatrixXd> InverseOf(const Eigen::MatrixXd& m) {
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) return std::nullopt;
  Eigen::MatrixXd inverse = llt.solve(Eigen::MatrixXd::Identity(m.rows(), m.cols()));
  if (!inverse.allFinite()) return std::nullopt;
  return inverse;
}

// The RMS² model's basis at ε.
Eigen::Vector4d RmsBasis(double elevation_rad, double rigging_rad) {
  const double ds = std::sin(elevation_rad) - std::sin(rigging_rad);
  const double dc = std::cos(elevation_rad) - std::cos(rigging_rad);
  return {1.0, ds * ds, 2 * ds * dc, dc * dc};
}

double UpperTail(double chi_square, int redundancy) {
  return redundancy > 0 ? 1.0 - ChiSquareCdf(chi_square, redundancy) : 1.0;
}

void FitFamily(const std::vector<ElevationSurvey>& input, ElevationSeries& series) {
  ElevationFamily& family = series.family;
  const int m = CoefficientsOf(family.model);
  std::vector<int> fitted;
  for (int k = 0; k < kParaboloidParameters; ++k) {
    family.fitted[k] =
        std::all_of(series.surveys.begin(), series.surveys.end(),
                    [&](const SurveyResult& s) { return s.parameters.estimated[k]; });
    if (family.fitted[k]) fitted.push_back(k);
  }
  if (fitted.empty()) {
    throw GeometryError(
        "no paraboloid parameter is estimated by every survey: the family is undetermined");
  }
  const int p = static_cast<int>(fitted.size());
  const int unknowns = p * m;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  std::vector<Eigen::MatrixXd> weights, designs;
  std::vector<Eigen::VectorXd> observations;
  for (std::size_t i = 0; i < series.surveys.size(); ++i) {
    const SurveyResult& s = series.surveys[i];
    const Eigen::VectorXd q = s.parameters.values(fitted);
    const auto w = InverseOf(s.parameters.covariance(fitted, fitted));
    if (!w) {
      throw GeometryError(fmt::format(
          "survey '{}' at {:g}°: the covariance of its paraboloid parameters is singular, so it "
          "cannot weight the family fit",
          s.id, input[i].elevation_rad / kDegree));
    }
    const Eigen::Vector3d x =
        ElevationBasis(family.model, s.elevation_rad, series.rigging_elevation_rad);
    Eigen::MatrixXd design = Eigen::MatrixXd::Zero(p, unknowns);
    for (int a = 0; a < p; ++a) design.block(a, a * m, 1, m) = x.head(m).transpose();
    normal += design.transpose() * *w * design;
    rhs += design.transpose() * *w * q;
    weights.push_back(*w);
    designs.push_back(design);
    observations.push_back(q);
  }
  const auto cofactor = InverseOf(normal);
  if (!cofactor) {
    throw GeometryError(
        fmt::format("the {} family's normal equations are singular: the "
                    "surveys' elevations ({}) do not determine its coefficients",
                    ElevationModelName(family.model), Degrees(DistinctElevations(input))));
  }
  const Eigen::VectorXd beta = *cofactor * rhs;
  // The unknowns run parameter by parameter, m coefficients each; the family's rows hold 3.
  std::vector<int> index;
  for (int a = 0; a < p; ++a) {
    for (int j = 0; j < m; ++j) {
      family.coefficients(fitted[a], j) = beta[a * m + j];
      index.push_back(3 * fitted[a] + j);
    }
  }
  family.covariance(index, index) = *cofactor;
  family.chi_square = 0.0;
  for (std::size_t i = 0; i < series.surveys.size(); ++i) {
    const Eigen::VectorXd v = observations[i] - designs[i] * beta;
    series.surveys[i].family_chi_square = v.dot(weights[i] * v);
    family.chi_square += series.surveys[i].family_chi_square;
  }
  family.redundancy = static_cast<int>(series.surveys.size()) * p - unknowns;
  family.sigma0 = family.redundancy > 0 ? std::sqrt(family.chi_square / family.redundancy) : 0.0;
  family.p_value = UpperTail(family.chi_square, family.redundancy);
  if (family.redundancy == 0) {
    series.warnings.push_back(
        "the family fit has no redundancy (as many distinct elevations as coefficients): it "
        "passes through the surveys and σ0 is not determined; a further elevation would check it");
  } else if (family.p_value < 0.001) {
    series.warnings.push_back(fmt::format(
        "the family fit's σ0 is {:.2f} (χ² {:.1f} on {} degrees of freedom, p = {:.2g}): the {} "
        "model, or the surveys' σ, do not hold",
        family.sigma0, family.chi_square, family.redundancy, family.p_value,
        ElevationModelName(family.model)));
  }
}

void FitRms(ElevationSeries& series) {
  RmsModel& model = series.rms;
  model.rigging_elevation_rad = series.rigging_elevation_rad;
  if (series.distinct_elevations < 4) return;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (const SurveyResult& s : series.surveys) {
    const double sigma = 2 * s.refocused_rms.rms_m * s.refocused_rms.sigma_m;
    if (!(sigma > 0)) {
      series.warnings.push_back(fmt::format(
          "survey '{}' has no σ of its RMS (too few points): the RMS model is not fitted", s.id));
      return;
    }
    const Eigen::Vector4d x = RmsBasis(s.elevation_rad, series.rigging_elevation_rad);
    const double w = 1.0 / (sigma * sigma);
    normal += w * x * x.transpose();
    rhs += w * x * (s.refocused_rms.rms_m * s.refocused_rms.rms_m);
  }
  const auto cofactor = InverseOf(normal);
  if (!cofactor) {
    series.warnings.push_back("the RMS model's normal equations are singular: not fitted");
    return;
  }
  model.covariance = *cofactor;
  model.coefficients = model.covariance * rhs;
  for (const SurveyResult& s : series.surveys) {
    const double sigma = 2 * s.refocused_rms.rms_m * s.refocused_rms.sigma_m;
    const double v =
        s.refocused_rms.rms_m * s.refocused_rms.rms_m -
        RmsBasis(s.elevation_rad, series.rigging_elevation_rad).dot(model.coefficients);
    model.chi_square += v * v / (sigma * sigma);
  }
  model.redundancy = static_cast<int>(series.surveys.size()) - 4;
  model.sigma0 = model.redundancy > 0 ? std::sqrt(model.chi_square / model.redundancy) : 0.0;
  model.fitted = true;
}

}  // namespace

// In the order of ElevationModel.
const char* ElevationModelName(ElevationModel model) {
  static constexpr const char* kNames[] = {"auto", "homologous", "linear", "constant"};
  return EnumName<ElevationModel::kConstant>(kNames, model, "unknown");
}

int CoefficientsOf(ElevationModel model) {
  static constexpr int kCoefficients[] = {0, 3, 2, 1};
  const auto k = static_cast<std::size_t>(model);
  return k < std::size(kCoefficients) ? kCoefficients[k] : 0;
}

Paraboloid ReferenceAxesOf(const Paraboloid& reference_fit) {
  return WithDataAzimuth(reference_fit);
}

SeriesVector ParametersInAxes(const Paraboloid& paraboloid, const Paraboloid& reference_axes) {
  const Eigen::Matrix3d& r = reference_axes.data_from_dish;
  SeriesVector q;
  q.head<3>() = r.transpose() * (paraboloid.vertex_m - reference_axes.vertex_m);
  q.segment<2>(kTiltX) = TiltsOf(r.transpose() * paraboloid.Axis());
  q[kFocalLength] = paraboloid.focal_length_m;
  return q;
}

double SeriesParameters::StandardError(int parameter) const {
  return std::sqrt(std::max(0.0, covariance(parameter, parameter)));
}

double FamilyPrediction::StandardError(int parameter) const {
  return std::sqrt(std::max(0.0, covariance(parameter, parameter)));
}

SeriesParameters ParametersInAxes(const ParaboloidFit& fit, const Paraboloid& reference_axes) {
  SeriesParameters out;
  out.values = ParametersInAxes(fit.paraboloid, reference_axes);
  // The fit's covariance is in its own dish frame (ParaboloidFit::covariance): vertex
  // displacements along the fitted axes R, tilts rotating them as R Ry Rx, both from zero.
  const Eigen::Matrix3d& fitted = fit.paraboloid.data_from_dish;
  const Eigen::Matrix3d to_axes = reference_axes.data_from_dish.transpose() * fitted;
  SeriesCovariance jacobian = SeriesCovariance::Zero();
  jacobian.block<3, 3>(0, 0) = to_axes;
  for (int t = 0; t < 2; ++t) {
    const double step[2] = {t == 0 ? kTiltStep_rad : 0.0, t == 1 ? kTiltStep_rad : 0.0};
    const Eigen::Vector2d up = TiltsOf(to_axes * TiltRotation(step[0], step[1]).col(2));
    const Eigen::Vector2d down = TiltsOf(to_axes * TiltRotation(-step[0], -step[1]).col(2));
    jacobian.block<2, 1>(kTiltX, kTiltX + t) = (up - down) / (2 * kTiltStep_rad);
  }
  jacobian(kFocalLength, kFocalLength) = 1.0;
  out.covariance = jacobian * fit.covariance * jacobian.transpose();
  const auto& e = fit.estimated;
  const bool vertex = e[kVertexX] && e[kVertexY] && e[kVertexZ];
  const bool tilts = e[kTiltX] && e[kTiltY];
  out.estimated = {vertex, vertex, vertex, tilts, tilts, e[kFocalLength]};
  return out;
}

RmsEstimate RefocusedRmsOf(const SurfaceAnalysis& analysis) {
  const auto& deviations = analysis.refocused.deviations;
  const auto& points = analysis.best_fit.points;
  double m2 = 0.0, m4 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < deviations.size(); ++i) {
    if (i < points.size() && points[i].blunder) continue;
    const double d2 = deviations[i].half_path_m * deviations[i].half_path_m;
    m2 += d2;
    m4 += d2 * d2;
    ++n;
  }
  RmsEstimate out;
  out.points = n;
  if (n == 0) return out;
  m2 /= n;
  m4 /= n;
  out.rms_m = std::sqrt(m2);
  out.sigma_m = n > 1 && m2 > 0 ? std::sqrt(std::max(0.0, m4 - m2 * m2) / n) / (2 * out.rms_m) : 0;
  return out;
}

Eigen::Vector3d ElevationBasis(ElevationModel model, double elevation_rad,
                               double rigging_elevation_rad) {
  const int m = CoefficientsOf(model);
  return {1.0, m >= 2 ? std::sin(elevation_rad) - std::sin(rigging_elevation_rad) : 0.0,
          m >= 3 ? std::cos(elevation_rad) - std::cos(rigging_elevation_rad) : 0.0};
}

double ElevationFamily::StandardError(int parameter, int coefficient) const {
  const int i = 3 * parameter + coefficient;
  return std::sqrt(std::max(0.0, covariance(i, i)));
}

FamilyPrediction ElevationFamily::Predict(double elevation_rad) const {
  const Eigen::Vector3d x = ElevationBasis(model, elevation_rad, rigging_elevation_rad);
  Eigen::Matrix<double, 6, 18> design = Eigen::Matrix<double, 6, 18>::Zero();
  for (int k = 0; k < kParaboloidParameters; ++k) design.block<1, 3>(k, 3 * k) = x.transpose();
  return {elevation_rad, coefficients * x, design * covariance * design.transpose()};
}

double RmsModel::Predict(double elevation_rad, double* sigma_m) const {
  const Eigen::Vector4d x = RmsBasis(elevation_rad, rigging_elevation_rad);
  const double square = x.dot(coefficients);
  const double rms = square > 0 ? std::sqrt(square) : 0.0;
  if (sigma_m) {
    const double sigma_square = std::sqrt(std::max(0.0, x.dot(covariance * x)));
    *sigma_m = rms > 0 ? sigma_square / (2 * rms) : std::sqrt(sigma_square);
  }
  return rms;
}

ElevationSeries AnalyseElevationSeries(const std::vector<ElevationSurvey>& surveys,
                                       const ElevationSeriesOptions& options) {
  CheckElevation(options.rigging_elevation_rad, "rigging elevation");
  if (surveys.empty()) {
    throw GeometryError("an elevation series needs surveys: it has none");
  }
  std::set<std::string> ids;
  for (const ElevationSurvey& s : surveys) {
    CheckElevation(s.elevation_rad, fmt::format("elevation of survey '{}'", s.id));
    if (!ids.insert(s.id).second) {
      throw InvalidArgumentError("survey id", "distinct ids", "'" + s.id + "' twice");
    }
  }
  ElevationSeries series;
  series.rigging_elevation_rad = options.rigging_elevation_rad;
  const std::vector<double> distinct = DistinctElevations(surveys);
  series.distinct_elevations = static_cast<int>(distinct.size());
  series.family.model = ResolveModel(options.model, distinct, surveys.size(), series.warnings);
  series.family.rigging_elevation_rad = options.rigging_elevation_rad;

  auto reference = surveys.begin();
  if (!options.reference_id.empty()) {
    reference = std::find_if(surveys.begin(), surveys.end(), [&](const ElevationSurvey& s) {
      return s.id == options.reference_id;
    });
    if (reference == surveys.end()) {
      throw InvalidArgumentError("reference survey", "the id of a survey of the series",
                                 "'" + options.reference_id + "'");
    }
  } else {
    reference = std::min_element(
        surveys.begin(), surveys.end(), [&](const ElevationSurvey& a, const ElevationSurvey& b) {
          return std::abs(a.elevation_rad - options.rigging_elevation_rad) <
                 std::abs(b.elevation_rad - options.rigging_elevation_rad);
        });
  }
  series.reference_id = reference->id;
  series.reference_axes = ReferenceAxesOf(reference->analysis.best_fit.paraboloid);

  for (const ElevationSurvey& s : surveys) {
    SurveyResult result;
    result.id = s.id;
    result.elevation_rad = s.elevation_rad;
    result.parameters = ParametersInAxes(s.analysis.best_fit, series.reference_axes);
    result.refocused_rms = RefocusedRmsOf(s.analysis);
    result.rms_normal_m = s.analysis.refocused.figures.rms_normal_m;
    result.sigma0 = s.analysis.best_fit.sigma0;
    result.blunders = static_cast<int>(s.analysis.best_fit.blunders.size());
    series.surveys.push_back(std::move(result));
  }
  FitFamily(surveys, series);
  FitRms(series);
  return series;
}

}  // namespace rtcal::surface
