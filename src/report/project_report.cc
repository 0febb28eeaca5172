#include "rtcal/report/project_report.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/omega_phi_kappa.h"
#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/core/output_directory.h"
#include "rtcal/core/version.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/error_map_figure.h"
#include "rtcal/report/surface_report.h"
#include "rtcal/surface/error_map.h"

#include "report_internal.h"

namespace rtcal::report {
namespace fs = std::filesystem;

namespace detail {

std::string Context::Role(const std::string& point_id) const {
  const auto it = roles.find(point_id);
  return it == roles.end() ? "target" : it->second;
}

const camera::CameraCalibration* Context::Calibration(const std::string& camera_id) const {
  const io::ProjectCamera* camera = FindBy(Project().cameras, &io::ProjectCamera::id, camera_id);
  return camera ? &camera->calibration : nullptr;
}

const AdjustedCameraFile* Context::CameraFile(const std::string& camera_id) const {
  return FindBy(camera_files, &AdjustedCameraFile::camera_id, camera_id);
}

namespace {

// One file per camera of the run with free parameters and a calibration in the project, in the
// run's order: its calibration with the adjusted model, the adjusted parts' status calibrated,
// named after the camera id (characters a file name should not hold made '_', a repeat numbered).
std::vector<AdjustedCameraFile> AdjustedCameraFiles(const io::Project& project,
                                                    const pipeline::ProjectRun& run) {
  using camera::CollinearityModel;
  std::vector<AdjustedCameraFile> files;
  std::set<std::string> taken;
  for (const adjust::AdjustedCamera& adjusted : run.adjustment.cameras) {
    if (adjusted.free_parameters.empty()) continue;
    const io::ProjectCamera* in_project =
        FindBy(project.cameras, &io::ProjectCamera::id, adjusted.id);
    if (!in_project) continue;  // a run put together without its project
    AdjustedCameraFile file;
    file.camera_id = adjusted.id;
    file.path = "cameras/" + UniqueFileStem(adjusted.id, "camera", taken) + ".yaml";

    camera::CameraCalibration calibration = in_project->calibration;
    calibration.model = adjusted.model;
    std::string free;
    for (const CollinearityModel::Parameter p : adjusted.free_parameters) {
      free += (free.empty() ? "" : ", ") + std::string(CollinearityModel::ParameterName(p));
      if (p <= CollinearityModel::kY0) {
        calibration.interior_status = camera::ValueStatus::kCalibrated;
      } else {
        calibration.distortion_status = camera::ValueStatus::kCalibrated;
      }
    }
    calibration.description =
        fmt::format("{} self-calibrated by rtcal in project '{}' (adjusted: {}; the rest as in {})",
                    calibration.name, project.name, free, calibration.source);
    try {
      file.text = camera::CameraCalibrationYaml(calibration);
    } catch (const InvalidArgumentError& e) {
      file.problem = e.what();  // an adjusted model no camera file takes: said in the report
    }
    files.push_back(std::move(file));
  }
  return files;
}

}  // namespace

const adjust::Image* Context::NetworkImage(const std::string& image_id) const {
  return FindBy(Run().network.images, &adjust::Image::id, image_id);
}

Context MakeContext(const io::Project& project, const pipeline::ProjectRun& run,
                    const ReportOptions& options) {
  Context c;
  c.project = &run.StagesProject(project);
  c.run = &run;
  c.unit = options.output_unit.value_or(c.Project().output_unit);
  c.metres_per_unit = MetresPer(c.unit);
  c.unit_symbol = LengthUnitSymbol(c.unit);
  c.aposteriori = options.aposteriori_sigmas;
  const double sigma0 = run.adjustment.statistics.sigma0;
  c.sigma_scale = options.aposteriori_sigmas && std::isfinite(sigma0) && sigma0 > 0 ? sigma0 : 1.0;
  c.title = options.title.empty() ? c.Project().name : options.title;
  if (c.title.empty()) c.title = "rtcal calibration";
  c.camera_files = AdjustedCameraFiles(c.Project(), run);
  // A point that is weighted or fixed control anywhere is control; check-only otherwise.
  for (const auto& control : run.network.control) {
    auto& role = c.roles[control.point_id];
    if (!control.check_only) {
      role = "control";
    } else if (role.empty()) {
      role = "check";
    }
  }
  return c;
}

std::vector<ImagePointResidual> ImagePointResiduals(const pipeline::ProjectRun& run) {
  const auto& observations = run.network.image_points;
  std::vector<int> slot(observations.size(), -1);
  std::vector<ImagePointResidual> out;
  for (const auto& r : run.adjustment.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    if (r.index < 0 || static_cast<size_t>(r.index) >= observations.size() || r.component < 0 ||
        r.component > 1) {
      throw InvalidArgumentError("adjustment.residuals",
                                 fmt::format("image-point indices below {}", observations.size()),
                                 fmt::format("index {} component {}", r.index, r.component));
    }
    int& s = slot[static_cast<size_t>(r.index)];
    if (s < 0) {
      const auto& o = observations[static_cast<size_t>(r.index)];
      s = static_cast<int>(out.size());
      out.push_back({o.image_id, o.point_id, o.point_in_image_m, Eigen::Vector2d::Zero(),
                     Eigen::Vector2d::Zero()});
    }
    out[static_cast<size_t>(s)].residual_m[r.component] = r.residual;
    out[static_cast<size_t>(s)].standardised[r.component] = r.standardised;
  }
  return out;
}

ImageResidualFigures ImageResidualsOf(const std::vector<ImagePointResidual>& residuals,
                                      const std::string& image_id) {
  ImageResidualFigures out;
  double sum2 = 0;
  for (const auto& r : residuals) {
    if (r.image_id != image_id) continue;
    ++out.points;
    sum2 += r.residual_m.squaredNorm();
  }
  if (out.points > 0) out.rms_m = std::sqrt(sum2 / (2.0 * out.points));
  return out;
}

std::vector<KindResiduals> ResidualsByKind(const pipeline::ProjectRun& run) {
  const double critical = run.adjustment.statistics.w_critical;
  std::vector<KindResiduals> out;
  for (const auto kind : {adjust::ObservationKind::kImagePoint, adjust::ObservationKind::kControl,
                          adjust::ObservationKind::kDistance, adjust::ObservationKind::kDirection,
                          adjust::ObservationKind::kZenithAngle}) {
    KindResiduals k;
    k.kind = kind;
    double sum2 = 0, sumw2 = 0;
    for (const auto& r : run.adjustment.residuals) {
      if (r.kind != kind) continue;
      ++k.count;
      sum2 += r.residual * r.residual;
      sumw2 += r.standardised * r.standardised;
      k.redundancy += r.redundancy;
      k.max_abs_standardised = std::max(k.max_abs_standardised, std::abs(r.standardised));
      if (std::abs(r.standardised) > critical) ++k.beyond_critical;
    }
    if (k.count == 0) continue;
    k.rms_residual = std::sqrt(sum2 / k.count);
    k.rms_standardised = std::sqrt(sumw2 / k.count);
    out.push_back(k);
  }
  return out;
}

int FreeIndex(const adjust::AdjustedCamera& camera, int parameter) {
  const auto& free = camera.free_parameters;
  const auto it = std::find(free.begin(), free.end(), parameter);
  return it == free.end() ? -1 : static_cast<int>(it - free.begin());
}

std::optional<Eigen::Vector2d> FormatSize(const Context& context, const std::string& image_id) {
  const adjust::Image* image = context.NetworkImage(image_id);
  const camera::CameraCalibration* calibration =
      context.Calibration(image ? image->camera_id : std::string());
  if (!calibration) return std::nullopt;
  const Eigen::Vector2d size = calibration->format_size_m();
  if (size.x() > 0 && size.y() > 0 && size.allFinite()) return size;
  return std::nullopt;
}

}  // namespace detail

namespace {

// `value` to 12 significant digits; empty where it is not finite.
io::TableCell Number(double value) {
  return std::isfinite(value) ? io::TableCell::Digits(value, 12) : io::TableCell("");
}

std::string ResidualsCsvText(const detail::Context& c) {
  const adjust::Statistics& s = c.Run().adjustment.statistics;
  io::TableWriter csv(
      {"image", "point", "x_mm", "y_mm", "vx_um", "vy_um", "wx", "wy"}, ',',
      {fmt::format("rtcal {} image residuals: {}", VersionString(), c.title),
       "image frame of each image: x right, y down, origin the fiducial centre (plates) or",
       "the sensor centre (digital); x, y in mm; v = adjusted - measured, micrometres;",
       "w = v / (sigma sqrt(redundancy)), the standardised residual; 0 where the redundancy",
       fmt::format("is 0; beyond +-{:.3f} rejected by the w-test (alpha = {:g})", s.w_critical,
                   s.w_alpha)});
  for (const detail::ImagePointResidual& r : detail::ImagePointResiduals(c.Run())) {
    const Eigen::Vector2d xy = r.point_in_image_m / kMillimetre;
    const Eigen::Vector2d v = r.residual_m / kMicrometre;
    csv.Row({r.image_id, r.point_id, Number(xy.x()), Number(xy.y()), Number(v.x()), Number(v.y()),
             Number(r.standardised.x()), Number(r.standardised.y())});
  }
  return csv.text();
}

// The frame line of the points' and images' tables.
std::string FrameNote(const detail::Context& c, const char* what) {
  return fmt::format("{}the project's site (world) frame, right-handed{}", what,
                     c.Project().handedness == io::Handedness::kLeft
                         ? " (the project files are left-handed: y here is their -y)"
                         : "");
}

const char* SigmaKind(const detail::Context& c) {
  return c.aposteriori ? "a posteriori (a priori x sigma0)" : "a priori (sigma0 = 1)";
}

std::string PointsCsvText(const detail::Context& c) {
  const pipeline::ProjectRun& run = c.Run();
  const std::string& u = c.unit_symbol;
  std::vector<std::string> columns{"id"};
  for (const char* name : {"x", "y", "z", "sx", "sy", "sz", "a", "b", "c"})
    columns.push_back(fmt::format("{}_{}", name, u));
  columns.insert(columns.end(), {"images", "role"});
  io::TableWriter csv(
      columns, ',',
      {fmt::format("rtcal {} adjusted points: {}", VersionString(), c.title),
       FrameNote(c, "frame: ") + "; lengths in " + u,
       fmt::format("sx, sy, sz: standard errors; a >= b >= c: semi-axes of the 1-sigma error "
                   "ellipsoid; {}",
                   SigmaKind(c)),
       "datum: " + run.adjustment.datum});
  for (const auto& p : run.adjustment.points) {
    std::vector<io::TableCell> row{p.id};
    for (int k = 0; k < 3; ++k) row.push_back(Number(c.L(p.point_in_world[k])));
    if (p.has_covariance) {
      const Eigen::Vector3d s = p.StandardErrors() * c.sigma_scale;
      const Eigen::Vector3d axes = p.Ellipsoid().semi_axes_m * c.sigma_scale;
      for (const Eigen::Vector3d& v : {s, axes}) {
        for (int k = 0; k < 3; ++k) row.push_back(Number(c.L(v[k])));
      }
    } else {
      row.resize(row.size() + 6, io::TableCell(""));
    }
    row.insert(row.end(), {std::to_string(p.image_count), c.Role(p.id)});
    csv.Row(row);
  }
  return csv.text();
}

std::string ImagesCsvText(const detail::Context& c) {
  const std::string& u = c.unit_symbol;
  std::vector<std::string> columns{"image", "camera"};
  for (const char* name : {"X0", "Y0", "Z0", "sX0", "sY0", "sZ0"})
    columns.push_back(fmt::format("{}_{}", name, u));
  for (const char* name : {"qw", "qx", "qy", "qz", "omega_deg", "phi_deg", "kappa_deg",
                           "somega_deg", "sphi_deg", "skappa_deg"})
    columns.emplace_back(name);
  io::TableWriter csv(
      columns, ',',
      {fmt::format("rtcal {} adjusted image orientations: {}", VersionString(), c.title),
       FrameNote(c, "X0, Y0, Z0: projection centre in ") + ", " + u,
       "qw, qx, qy, qz: the unit quaternion (Hamilton) of cam_from_world, camera frame x right,",
       "y down, z into the scene (COLMAP's and OpenCV's)",
       "omega, phi, kappa: world_from_photo = Rx(omega) Ry(phi) Rz(kappa), photo frame x right,",
       "y up, z back (the camera frame turned 180 deg about x); degrees",
       fmt::format("s...: standard errors, {}; empty where held or undetermined", SigmaKind(c))});
  for (const adjust::AdjustedImage& image : c.Run().adjustment.images) {
    const adjust::Image* network_image = c.NetworkImage(image.id);
    std::vector<io::TableCell> row{image.id, network_image ? network_image->camera_id : ""};
    const Eigen::Vector3d centre = image.centre_in_world();
    for (int k = 0; k < 3; ++k) row.push_back(Number(c.L(centre[k])));
    const Eigen::Matrix<double, 6, 6> covariance =
        image.covariance * (c.sigma_scale * c.sigma_scale);
    for (int k = 0; k < 3; ++k) {
      row.push_back(image.has_covariance
                        ? Number(c.L(std::sqrt(std::max(0.0, covariance(3 + k, 3 + k)))))
                        : "");
    }
    const Eigen::Quaterniond q = image.cam_from_world.rotation.normalized();
    const camera::OmegaPhiKappa angles = camera::OmegaPhiKappaOf(q);
    const std::optional<Eigen::Vector3d> s = detail::OmegaPhiKappaSigmas(c, image);
    for (const double value : {q.w(), q.x(), q.y(), q.z(), angles.omega_rad / kDegree,
                               angles.phi_rad / kDegree, angles.kappa_rad / kDegree})
      row.push_back(Number(value));
    for (int k = 0; k < 3; ++k) row.push_back(s ? Number((*s)[k] / kDegree) : "");
    csv.Row(row);
  }
  return csv.text();
}

/// Rethrows `e` as the same kind of error with the output file it stopped named in front.
[[noreturn]] void RethrowNamingFile(const Error& e, const std::string& file) {
  const std::string message = fmt::format("{}: {}", file, e.what());
  switch (e.kind()) {
    case ErrorKind::kGeometry:
      throw GeometryError(message);
    case ErrorKind::kInvalidArgument:
      throw InvalidArgumentError(message);
    case ErrorKind::kSolve:
      throw SolveError(message);
    default:
      throw;
  }
}

std::vector<fs::path> WriteReportFiles(const detail::Context& context, const fs::path& temp) {
  const pipeline::ProjectRun& run = context.Run();
  std::vector<OutputFile> files{{"results.json", detail::ResultsJson(context)},
                                {"points.csv", PointsCsvText(context)},
                                {"images.csv", ImagesCsvText(context)},
                                {"residuals.csv", ResidualsCsvText(context)}};
  std::vector<Section> surface_sections;
  if (run.surface) {
    // A surface stage without the project's section (a run put together by hand): its defaults.
    const io::ProjectSurface s = context.Project().surface.value_or(io::ProjectSurface{});
    std::optional<SurfaceReport> surface;
    try {
      surface =
          MakeSurfaceReport({context.title, run.surface->points, run.surface->analysis, s.analysis,
                             s.error_map_interval_m, s.error_map_on_construction_axes, context.unit,
                             /*show_warnings=*/false});
    } catch (const Error& e) {
      RethrowNamingFile(e, "error-map.svg");
    }
    for (OutputFile& file : surface->files) files.push_back(std::move(file));
    surface_sections = std::move(surface->sections);
  }
  const std::string residuals_svg = detail::ResidualPlotSvg(context);
  files.push_back({"residuals.svg", residuals_svg});
  const Document document = detail::ProjectDocument(context, surface_sections, residuals_svg);
  files.push_back({"report.md", document.Markdown()});
  files.push_back({"report.html", document.Html()});
  for (OutputFile& file : detail::ExportFiles(context)) files.push_back(std::move(file));
  std::vector<fs::path> written;
  for (const detail::AdjustedCameraFile& file : context.camera_files) {
    if (!file.text.empty()) {
      files.push_back({(fs::path("cameras") / fs::path(file.path).filename()).string(), file.text});
    }
  }
  for (const fs::path& path : WriteFiles(temp, files)) {
    written.push_back(path.lexically_relative(temp));
  }
  return written;
}

}  // namespace

std::vector<fs::path> WriteProjectReport(const io::Project& project,
                                         const pipeline::ProjectRun& run, const fs::path& dir,
                                         const ReportOptions& options) {
  std::vector<fs::path> written;
  const OutputPolicy policy{options.force, io::ProjectInputFiles(project)};
  WriteOutputDirectory(dir, policy, [&](const fs::path& temporary) {
    try {
      for (const fs::path& name :
           WriteReportFiles(detail::MakeContext(project, run, options), temporary)) {
        written.push_back(dir / name);
      }
    } catch (const Error&) {
      throw;
    } catch (const fs::filesystem_error&) {
      throw;  // WriteOutputDirectory reports it as an output error
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw InternalError(fmt::format("writing the report into {}: {}", dir.string(), e.what()));
    }
  });
  return written;
}

std::string PointsCsv(const io::Project& project, const pipeline::ProjectRun& run,
                      const ReportOptions& options) {
  return PointsCsvText(detail::MakeContext(project, run, options));
}

std::string ResidualsCsv(const io::Project& project, const pipeline::ProjectRun& run,
                         const ReportOptions& options) {
  return ResidualsCsvText(detail::MakeContext(project, run, options));
}

std::optional<Eigen::Vector3d> detail::OmegaPhiKappaSigmas(const detail::Context& c,
                                                           const adjust::AdjustedImage& image) {
  if (!image.has_covariance) return std::nullopt;
  const Eigen::Vector3d sigmas = camera::OmegaPhiKappaSigmas(
      image.cam_from_world.rotation,
      image.covariance.topLeftCorner<3, 3>() * (c.sigma_scale * c.sigma_scale));
  if (!sigmas.allFinite()) return std::nullopt;
  return sigmas;
}

}  // namespace rtcal::report
