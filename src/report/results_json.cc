// results.json, schema rtcal.results/1 (docs/results-format.md).

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rtcal/camera/omega_phi_kappa.h"
#include "rtcal/core/significance.h"
#include "rtcal/core/version.h"
#include "rtcal/io/json_arrays.h"
#include "rtcal/io/surface_results.h"
#include "rtcal/report/project_report.h"

#include "report_internal.h"

namespace rtcal::report {
namespace {

using nlohmann::json;

json JsonVector(const Eigen::Vector3d& v) { return io::JsonVector<json>(v); }
json JsonMatrix(const Eigen::MatrixXd& m) { return io::JsonMatrix<json>(m); }

constexpr const char* kCameraParameterUnits[camera::CollinearityModel::kNumParameters] = {
    "m", "m", "m", "m^-2", "m^-4", "m^-6", "m^-1", "m^-1", "1", "1"};

/// A number, or null where it is not finite (nlohmann would write null anyway; this says so).
json Finite(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json Project(const detail::Context& c) {
  const io::Project& p = c.Project();
  json out = {{"name", p.name},
              {"description", p.description},
              {"file", p.path.string()},
              {"file_handedness", io::HandednessName(p.handedness)},
              {"file_unit", LengthUnitSymbol(p.unit)},
              {"output_unit", c.unit_symbol},
              {"cameras", p.cameras.size()},
              {"images", p.images.size()},
              {"control_points", p.control.size()},
              {"distances", p.distances.size()}};
  if (p.site_origin) {
    out["site_origin"] = {{"latitude_rad", p.site_origin->latitude_rad},
                          {"longitude_rad", p.site_origin->longitude_rad},
                          {"height_m", p.site_origin->height_m}};
  } else {
    out["site_origin"] = nullptr;
  }
  return out;
}

json Statistics(const pipeline::ProjectRun& run, const detail::Context& c) {
  const adjust::Statistics& s = run.adjustment.statistics;
  const char* verdict = s.chi_square_passed
                            ? "passed: the residuals agree with the a-priori sigmas"
                            : (s.chi_square > s.chi_square_upper
                                   ? "failed: residuals larger than the a-priori sigmas predict"
                                   : "failed: residuals smaller than the a-priori sigmas predict");
  return {
      {"observations", s.observations},
      {"unknowns", s.unknowns},
      {"redundancy", s.redundancy},
      {"sigma0", Finite(s.sigma0)},
      {"chi_square", Finite(s.chi_square)},
      {"chi_square_lower", Finite(s.chi_square_lower)},
      {"chi_square_upper", Finite(s.chi_square_upper)},
      {"chi_square_alpha", s.chi_square_alpha},
      {"chi_square_passed", s.chi_square_passed},
      {"verdict", verdict},
      // Scaled with the other standard errors when a-posteriori figures are asked for.
      {"rms_point_sigma_m", Finite(s.rms_point_sigma_m * c.sigma_scale)},
      {"object_size_m", Finite(s.object_size_m)},
      {"relative_precision", Finite(s.relative_precision / c.sigma_scale)},
      {"relative_precision_text", OneIn(s.relative_precision / c.sigma_scale)},
      {"relative_precision_3d", Finite(s.relative_precision / c.sigma_scale / std::sqrt(3.0))},
      {"relative_precision_3d_text", OneIn(s.relative_precision / c.sigma_scale / std::sqrt(3.0))}};
}

json Orientations(const pipeline::ProjectRun& run, const detail::Context& c,
                  const std::vector<detail::ImagePointResidual>& residuals) {
  json out = json::array();
  for (const auto& image : run.adjustment.images) {
    const Eigen::Quaterniond q = image.cam_from_world.rotation.normalized();
    json row = {{"id", image.id},
                {"rotation_quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                {"rotation_matrix", JsonMatrix(q.toRotationMatrix())},
                {"translation_m", JsonVector(image.cam_from_world.translation)},
                {"projection_centre_m", JsonVector(image.centre_in_world())}};
    const camera::OmegaPhiKappa angles = camera::OmegaPhiKappaOf(q);
    row["omega_phi_kappa_rad"] = {angles.omega_rad, angles.phi_rad, angles.kappa_rad};
    const adjust::Image* in_network = c.NetworkImage(image.id);
    row["camera"] = in_network ? in_network->camera_id : std::string();
    row["fixed"] = in_network && in_network->fixed;
    if (image.has_covariance) {
      const Eigen::Matrix<double, 6, 6> cov = image.covariance * c.sigma_scale * c.sigma_scale;
      const Eigen::Matrix<double, 6, 1> s = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
      row["rotation_sigma_rad"] = JsonVector(s.head<3>());
      row["projection_centre_sigma_m"] = JsonVector(s.tail<3>());
      // Null at φ = ±90°, where ω and κ are one angle, as the field says.
      const std::optional<Eigen::Vector3d> angle_sigmas = detail::OmegaPhiKappaSigmas(c, image);
      row["omega_phi_kappa_sigma_rad"] = angle_sigmas ? JsonVector(*angle_sigmas) : json(nullptr);
      row["covariance"] = JsonMatrix(cov);
    } else {
      row["rotation_sigma_rad"] = nullptr;
      row["projection_centre_sigma_m"] = nullptr;
      row["omega_phi_kappa_sigma_rad"] = nullptr;
      row["covariance"] = nullptr;
    }
    const detail::ImageResidualFigures figures = detail::ImageResidualsOf(residuals, image.id);
    row["image_points"] = figures.points;
    row["rms_residual_m"] = figures.rms_m ? json(*figures.rms_m) : json(nullptr);
    out.push_back(row);
  }
  return out;
}

json Cameras(const pipeline::ProjectRun& run, const detail::Context& c) {
  json out = json::array();
  for (const auto& camera : run.adjustment.cameras) {
    const auto& values = camera.model.parameters();
    const Eigen::VectorXd sigma = camera.has_covariance
                                      ? Eigen::VectorXd(camera.StandardErrors() * c.sigma_scale)
                                      : Eigen::VectorXd();
    const camera::CameraCalibration* calibration = c.Calibration(camera.id);
    json parameters = json::object(), order = json::array();
    for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
      const char* name = camera::CollinearityModel::ParameterName(
          static_cast<camera::CollinearityModel::Parameter>(k));
      const int f = detail::FreeIndex(camera, k);
      json entry = {{"value", values[static_cast<size_t>(k)]},
                    {"unit", kCameraParameterUnits[k]},
                    {"free", f >= 0},
                    {"sigma", f >= 0 && f < sigma.size() ? Finite(sigma[f]) : json(nullptr)}};
      entry["calibration_value"] =
          calibration ? json(calibration->model.parameters()[static_cast<size_t>(k)])
                      : json(nullptr);
      parameters[name] = entry;
      order.push_back(name);
    }
    json free = json::array();
    for (const auto p : camera.free_parameters)
      free.push_back(camera::CollinearityModel::ParameterName(p));
    json row = {{"id", camera.id},
                {"parameters", parameters},
                {"parameter_order", order},
                {"free_parameters", free}};
    row["calibration_file"] = calibration ? json(calibration->source) : json(nullptr);
    const detail::AdjustedCameraFile* adjusted = c.CameraFile(camera.id);
    row["adjusted_calibration_file"] =
        adjusted && !adjusted->text.empty() ? json(adjusted->path) : json(nullptr);
    row["correlation"] = camera.has_covariance && !camera.free_parameters.empty()
                             ? JsonMatrix(camera.Correlation())
                             : json(nullptr);
    out.push_back(row);
  }
  return out;
}

json Points(const pipeline::ProjectRun& run, const detail::Context& c) {
  json out = json::array();
  for (const auto& p : run.adjustment.points) {
    json row = {{"id", p.id},
                {"role", c.Role(p.id)},
                {"position_m", JsonVector(p.point_in_world)},
                {"image_count", p.image_count}};
    if (p.has_covariance) {
      const adjust::ErrorEllipsoid e = p.Ellipsoid();
      row["sigma_m"] = JsonVector(p.StandardErrors() * c.sigma_scale);
      row["covariance_m2"] = JsonMatrix(p.covariance * c.sigma_scale * c.sigma_scale);
      row["ellipsoid"] = {{"semi_axes_m", JsonVector(e.semi_axes_m * c.sigma_scale)},
                          {"axes", JsonMatrix(e.axes)}};
    } else {
      row["sigma_m"] = nullptr;
      row["covariance_m2"] = nullptr;
      row["ellipsoid"] = nullptr;
    }
    out.push_back(row);
  }
  return out;
}

json ResidualSummary(const pipeline::ProjectRun& run) {
  json out = json::array();
  for (const detail::KindResiduals& k : detail::ResidualsByKind(run)) {
    out.push_back({{"kind", adjust::ObservationKindName(k.kind)},
                   {"unit", k.kind == adjust::ObservationKind::kDirection ||
                                    k.kind == adjust::ObservationKind::kZenithAngle
                                ? "rad"
                                : "m"},
                   {"count", k.count},
                   {"rms_residual", k.rms_residual},
                   {"rms_standardised", k.rms_standardised},
                   {"max_abs_standardised", k.max_abs_standardised},
                   {"redundancy", k.redundancy},
                   {"beyond_critical_value", k.beyond_critical}});
  }
  return out;
}

json Blunders(const pipeline::ProjectRun& run, const adjust::DataSnoopingOptions& snooping) {
  const double critical = run.adjustment.statistics.w_critical;
  json removed = json::array();
  for (const auto& r : run.adjustment.removed) {
    removed.push_back({{"kind", adjust::ObservationKindName(r.kind)},
                       {"index", r.index},
                       {"w", r.standardised},
                       {"description", r.description}});
  }
  json flagged = json::array();
  for (const auto& r : run.adjustment.residuals) {
    if (!(std::abs(r.standardised) > critical)) continue;
    flagged.push_back({{"kind", adjust::ObservationKindName(r.kind)},
                       {"index", r.index},
                       {"component", r.component},
                       {"w", r.standardised},
                       {"residual", r.residual},
                       {"description", adjust::DescribeResidual(run.network, r)}});
  }
  return {{"data_snooping",
           {{"enabled", snooping.enabled},
            {"alpha", snooping.alpha},
            {"level", SnoopingLevelName(snooping.level)},
            {"power", snooping.power},
            {"max_per_round", snooping.max_per_round}}},
          {"test_alpha", run.adjustment.statistics.w_alpha},
          {"critical_value", critical},
          {"removed", removed},
          {"flagged", flagged}};
}

json InteriorOrientations(const pipeline::ProjectRun& run) {
  json out = json::array();
  for (const auto& reduction : run.interior) {
    json row = {{"image", reduction.image_id},
                {"frame", io::MeasurementFrameName(reduction.frame)}};
    if (reduction.fiducial_fit) {
      const auto& fit = *reduction.fiducial_fit;
      json residuals = json::array();
      for (const auto& r : fit.residuals()) {
        residuals.push_back({{"fiducial", r.id},
                             {"residual_m", {r.residual_m.x(), r.residual_m.y()}},
                             {"length_m", r.residual_m.norm()}});
      }
      row["transform"] = camera::FiducialTransformName(fit.transform());
      row["image_from_comparator"] = JsonMatrix(fit.image_from_comparator());
      row["rms_m"] = fit.rms_m();
      row["redundancy"] = fit.redundancy();
      row["sigma0_m"] = fit.sigma0_m() ? json(*fit.sigma0_m()) : json(nullptr);
      row["residuals"] = residuals;
    } else {
      row["transform"] = nullptr;
    }
    out.push_back(row);
  }
  return out;
}

json Solver(const pipeline::ProjectRun& run) {
  const adjust::SolverSummary& s = run.adjustment.solver;
  json iterations = json::array();
  for (const auto& i : s.iterations) {
    iterations.push_back({{"iteration", i.iteration},
                          {"cost", i.cost},
                          {"step_norm", i.step_norm},
                          {"seconds", i.seconds}});
  }
  return {{"converged", s.converged},
          {"cancelled", s.cancelled},
          {"termination", s.termination},
          {"linear_solver", s.linear_solver},
          {"statistics_form", s.statistics_form},
          {"solves", s.solves},
          {"iterations", s.iterations.size()},
          {"initial_cost", Finite(s.initial_cost)},
          {"final_cost", Finite(s.final_cost)},
          {"solve_seconds", s.solve_seconds},
          {"covariance_seconds", s.covariance_seconds},
          {"iteration_log", iterations}};
}

json Surface(const pipeline::ProjectRun& run, const io::Project& project) {
  if (!run.surface) return nullptr;
  // The same object as surface.json's analysis part, from the one writer of it.
  json out = json::parse(io::SurfaceAnalysisJson(run.surface->points, run.surface->analysis));
  // A surface stage without the project's section (a run put together by hand): its defaults.
  const io::ProjectSurface s = project.surface.value_or(io::ProjectSurface{});
  out["design_focal_length_m"] = project.surface
                                     ? s.analysis.design_focal_length_m
                                     : run.surface->analysis.best_fit_axes.design.focal_length_m;
  out["exclude_points"] = s.exclude_points;
  const auto& published = s.analysis.published_focal_length;
  out["reference_focal_length"] = published ? json{{"focal_length_m", published->focal_length_m},
                                                   {"sigma_m", published->sigma_m},
                                                   {"source", published->source}}
                                            : json(nullptr);
  out["error_map"] = {
      {"interval_m", s.error_map_interval_m},
      {"axes", s.error_map_on_construction_axes && run.surface->analysis.construction_axes
                   ? "construction"
                   : "best_fit"}};
  return out;
}

// The photographs' dot matching per image and the eccentricity correction; null without dots.
json AutomaticMeasurement(const pipeline::ProjectRun& run) {
  if (!run.dot_measurement) return nullptr;
  const auto& m = *run.dot_measurement;
  json images = json::array();
  for (const auto& i : m.images) {
    images.push_back({{"id", i.image_id},
                      {"oriented_by", i.oriented_by},
                      {"coded_points", i.coded_points},
                      {"dots_found", i.dots_found},
                      {"dots_near_tags", i.dots_near_tags},
                      {"matched", i.matched},
                      {"ambiguous", i.ambiguous},
                      {"unmatched", i.unmatched},
                      {"blobs_rejected", i.blobs_rejected}});
  }
  return {{"points", m.points},
          {"images", images},
          {"eccentricity_correction_px",
           {{"rms", m.eccentricity_rms_px},
            {"largest", m.eccentricity_largest_px},
            {"corrected", m.eccentricity_corrected},
            {"skipped", m.eccentricity_skipped}}}};
}

}  // namespace

std::string ProjectResultsJson(const io::Project& project, const pipeline::ProjectRun& run,
                               const ReportOptions& options) {
  return detail::ResultsJson(detail::MakeContext(project, run, options));
}

std::string detail::ResultsJson(const detail::Context& c) {
  const pipeline::ProjectRun& run = c.Run();
  const auto residuals = detail::ImagePointResiduals(run);
  json doc;
  doc["schema"] = kResultsSchema;
  doc["rtcal_version"] = VersionString();
  doc["title"] = c.title;
  doc["units"] = {{"length", "m"},
                  {"angle", "rad"},
                  {"time", "s"},
                  {"frequency", "Hz"},
                  {"frame",
                   "the project's site (world) frame, right-handed; y negated against the "
                   "project files when they are left-handed"},
                  {"covariance",
                   c.aposteriori ? "a posteriori (a priori x sigma0^2)" : "a priori (sigma0 = 1)"}};
  doc["project"] = Project(c);
  doc["cancelled"] = run.cancelled;
  doc["warnings"] = run.warnings;
  doc["datum"] = {{"kind", io::DatumKeyword(c.Project().adjustment.datum.kind)},
                  {"description", run.adjustment.datum}};
  doc["statistics"] = Statistics(run, c);
  doc["orientations"] = Orientations(run, c, residuals);
  doc["cameras"] = Cameras(run, c);
  doc["points"] = Points(run, c);
  json components = json::array();
  for (const auto& v : run.adjustment.variance_components) {
    components.push_back({{"group", v.group},
                          {"observations", v.observations},
                          {"redundancy", v.redundancy},
                          {"factor", v.factor}});
  }
  doc["variance_components"] = components;
  doc["residuals"] = ResidualSummary(run);
  doc["blunders"] = Blunders(run, c.Project().adjustment.data_snooping);
  json checks = json::array();
  for (const auto& cp : run.adjustment.check_points) {
    checks.push_back({{"id", cp.point_id},
                      {"difference_m", JsonVector(cp.difference_m)},
                      {"sigma_m", JsonVector(cp.sigma_m * c.sigma_scale)},
                      {"distance_m", cp.difference_m.norm()}});
  }
  doc["check_points"] = checks;
  doc["interior_orientation"] = InteriorOrientations(run);
  doc["surface"] = Surface(run, c.Project());
  doc["automatic_measurement"] = AutomaticMeasurement(run);
  doc["solver"] = Solver(run);
  // Ids and names come from user files: invalid UTF-8 is replaced rather than thrown on.
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace rtcal::report
