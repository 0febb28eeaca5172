#pragma once

// A simulated elevation series with known truth: a dish whose best-fit paraboloid drifts with
// elevation by the homologous model of rtcal/surface/elevation_series.h, each survey's points in
// the one antenna-fixed data frame (synthetic_dish.h's generator).

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/surface/elevation_series.h"

#include "synthetic_dish.h"

namespace rtcal::testing {

struct ElevationTruth {
  DishScenario dish;  // the paraboloid at the rigging elevation, and the points' noise
  double rigging_elevation_rad = 45 * kDegree;
  // Per parameter (ParaboloidParameter order), in the data frame: the change per unit of
  // sin ε − sin ε_r (column 0) and of cos ε − cos ε_r (column 1); metres and radians.
  Eigen::Matrix<double, 6, 2> drift = (Eigen::Matrix<double, 6, 2>() <<  //
                                           0.2e-3,
                                       -0.3e-3,          // vertex x
                                       1.0e-3, -4.0e-3,  // vertex y: lateral sag
                                       -3.0e-3, 1.0e-3,  // vertex z: axial sag
                                       1.0e-4, -3.0e-4,  // tilt x
                                       0.0, 5.0e-5,      // tilt y
                                       3.0e-3, -2.0e-3)  // focal length
                                          .finished();
  std::vector<double> elevations_deg{15, 25, 35, 45, 60, 75, 90};
};

inline ElevationTruth DefaultElevationTruth() {
  ElevationTruth truth;
  truth.dish.points = 400;
  truth.dish.noise_m = 0.5e-3;
  truth.dish.tilt_x_rad = 2e-3;
  truth.dish.tilt_y_rad = -1e-3;
  return truth;
}

// The dish at elevation ε.
inline DishScenario DishAt(const ElevationTruth& truth, double elevation_rad) {
  const double ds = std::sin(elevation_rad) - std::sin(truth.rigging_elevation_rad);
  const double dc = std::cos(elevation_rad) - std::cos(truth.rigging_elevation_rad);
  const Eigen::Matrix<double, 6, 1> change = truth.drift.col(0) * ds + truth.drift.col(1) * dc;
  DishScenario dish = truth.dish;
  dish.vertex_m += change.head<3>();
  dish.tilt_x_rad += change[3];
  dish.tilt_y_rad += change[4];
  dish.focal_length_m += change[5];
  return dish;
}

inline surface::SurfaceAnalysisOptions ElevationAnalysisOptions(const ElevationTruth& truth) {
  surface::SurfaceAnalysisOptions options;
  options.design_focal_length_m = truth.dish.focal_length_m;
  options.fit_general_quadric = false;
  options.best_fit.num_threads = 1;
  return options;
}

// One analysed survey per elevation, each with its own noise from `rng`.
inline std::vector<surface::ElevationSurvey> SimulateElevationSeries(const ElevationTruth& truth,
                                                                     std::mt19937& rng) {
  std::vector<surface::ElevationSurvey> surveys;
  for (double degrees : truth.elevations_deg) {
    surface::ElevationSurvey survey;
    survey.id = "E" + std::to_string(static_cast<int>(degrees));
    survey.elevation_rad = degrees * kDegree;
    const MeasuredPoints points = MakeDish(DishAt(truth, survey.elevation_rad), rng);
    survey.analysis = surface::AnalyseSurface(points, ElevationAnalysisOptions(truth));
    surveys.push_back(std::move(survey));
  }
  return surveys;
}

// The true family in the series' reference axes: the true paraboloids' parameters in those axes
// at the surveys' elevations, fitted (unweighted, exactly: they follow the model to first order)
// with the homologous basis. Row: parameter; columns p_r, a, b.
inline Eigen::Matrix<double, 6, 3> TrueFamilyIn(const ElevationTruth& truth,
                                                const surface::Paraboloid& reference_axes) {
  const int n = static_cast<int>(truth.elevations_deg.size());
  Eigen::MatrixXd design(n, 3);
  Eigen::MatrixXd values(n, 6);
  for (int i = 0; i < n; ++i) {
    const double e = truth.elevations_deg[i] * kDegree;
    design.row(i) = surface::ElevationBasis(surface::ElevationModel::kHomologous, e,
                                            truth.rigging_elevation_rad)
                        .transpose();
    values.row(i) =
        surface::ParametersInAxes(TruthOf(DishAt(truth, e)), reference_axes).transpose();
  }
  const Eigen::MatrixXd solved = design.colPivHouseholderQr().solve(values);  // 3 × 6
  return solved.transpose();
}

// A fresh directory under /tmp named `prefix`-XXXXXX (empty when it cannot be made).
inline std::filesystem::path MakeTemporaryDirectory(const std::string& prefix) {
  std::string pattern = "/tmp/" + prefix + "-XXXXXX";
  return mkdtemp(pattern.data()) ? std::filesystem::path(pattern) : std::filesystem::path();
}

// The whole text of a file ("" when it cannot be read).
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The series as files in `directory`: per survey `<id>/points.csv` (mm, σ per axis) and
// `<id>/surface.yaml`, and `series.yaml` naming them (homologous model, rigging 45°).
inline void WriteElevationSeries(const ElevationTruth& truth, std::mt19937& rng,
                                 const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  std::ofstream series(directory / "series.yaml");
  series << "rtcal_elevation_series: 1\nname: simulated 12 m dish\n"
         << "rigging_elevation: {value: 45, unit: deg}\nmodel: homologous\n"
         << "output: {directory: elevation}\nsurveys:\n";
  for (double degrees : truth.elevations_deg) {
    const std::string id = fmt::format("E{:g}", degrees);
    std::filesystem::create_directories(directory / id);
    std::ofstream points(directory / id / "points.csv");
    points << "point,x_mm,y_mm,z_mm,sx_mm,sy_mm,sz_mm\n";
    const double sigma_mm = 1e3 * truth.dish.noise_m;
    for (const MeasuredPoint& p : MakeDish(DishAt(truth, degrees * kDegree), rng)) {
      points << fmt::format("{},{:.4f},{:.4f},{:.4f},{:g},{:g},{:g}\n", p.id,
                            1e3 * p.position_m.x(), 1e3 * p.position_m.y(), 1e3 * p.position_m.z(),
                            sigma_mm, sigma_mm, sigma_mm);
    }
    std::ofstream job(directory / id / "surface.yaml");
    job << "rtcal_surface: 1\nname: " << id << "\npoints: {file: points.csv}\n"
        << fmt::format("design: {{focal_length: {{value: {}, unit: m}}}}\n",
                       truth.dish.focal_length_m)
        << "general_quadric: false\n";
    series << fmt::format(
        "  - {{id: {}, elevation: {{value: {:g}, unit: deg}}, surface: "
        "{}/surface.yaml}}\n",
        id, degrees, id);
  }
}

}  // namespace rtcal::testing
