// report.md and report.html: one list of sections, tables and figures, rendered twice.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rtcal/camera/omega_phi_kappa.h"
#include "rtcal/core/units.h"
#include "rtcal/core/version.h"
#include "rtcal/surface/paraboloid.h"

#include "report_internal.h"

namespace rtcal::report::detail {
namespace {

/// The pictures the report shows, as SVG documents (inlined into the HTML).
struct Pictures {
  const std::string& error_map;
  const std::string& residuals;
};

using camera::CollinearityModel;

std::string Dash() { return "–"; }

/// Value with its standard error, the value to the σ's second significant digit.
std::string WithSigma(double value, double sigma) {
  if (!std::isfinite(value)) return Dash();
  if (!(std::isfinite(sigma) && sigma > 0)) return fmt::format("{:.6g}", value);
  const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), 0, 12);
  return fmt::format("{:.{}f} ± {:.{}f}", value, decimals, sigma, decimals);
}

std::string Fixed(double value, int decimals) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : Dash();
}

std::string Sig(double value, int digits = 3) {
  return std::isfinite(value) ? fmt::format("{:.{}g}", value, digits) : Dash();
}

std::string Um(double metres) { return Fixed(metres / kMicrometre, 2); }

/// Decimals that resolve a micrometre in the output unit.
int LengthDecimals(const Context& c) {
  return std::clamp(static_cast<int>(std::ceil(std::log10(c.metres_per_unit / kMicrometre) - 1e-9)),
                    0, 9);
}

Section Summary(const Context& c) {
  const auto& run = c.Run();
  const auto& s = run.adjustment.statistics;
  Section section{"Summary", 2, {}};
  std::string text = fmt::format(
      "Project **{}**, written by rtcal {}. {} camera(s), {} image(s), {} adjusted point(s); "
      "{} observations, {} unknowns, redundancy {}. Datum: {}.",
      c.Project().name.empty() ? c.title : c.Project().name, VersionString(),
      run.adjustment.cameras.size(), run.adjustment.images.size(), run.adjustment.points.size(),
      s.observations, s.unknowns, s.redundancy,
      run.adjustment.datum.empty() ? std::string("(not stated)") : run.adjustment.datum);
  section.Paragraph(text);
  section.Paragraph(
      fmt::format("Lengths in {} unless a column says otherwise; image residuals in µm. Standard "
                  "errors are {}.",
                  c.unit_symbol,
                  c.aposteriori ? "a posteriori (a-priori ones × σ0)"
                                : "a priori (what the stated observation sigmas predict, σ0 = 1)"));
  if (run.cancelled) section.Paragraph("**The run was cancelled**: later stages are missing.");
  for (const auto& w : run.warnings) section.Paragraph("Warning: " + w);
  return section;
}

Section Surface(const Context& c, const Pictures& pictures) {
  const auto& run = c.Run();
  const auto& a = run.surface->analysis;
  const auto& fit = a.best_fit;
  const double f = fit.paraboloid.focal_length_m;
  const double sf = fit.standard_errors[surface::kFocalLength];
  const std::optional<io::ProjectSurface>& options = c.Project().surface;
  const double design =
      options ? options->analysis.design_focal_length_m : a.best_fit_axes.design.focal_length_m;
  Section section{"Reflector surface", 2, {}};
  Table focal{"Focal length", {"", "m", "ft"}};
  focal.rows.push_back(
      {"best-fit paraboloid (axes B)", WithSigma(f, sf), WithSigma(f / kFoot, sf / kFoot)});
  focal.rows.push_back({"design", Fixed(design, 4), Fixed(design / kFoot, 3)});
  if (options && options->reference_focal_length_m) {
    const double reference = *options->reference_focal_length_m;
    const std::string& source = options->reference_source;
    focal.rows.push_back({source.empty() ? std::string("published") : "published: " + source,
                          Fixed(reference, 4), Fixed(reference / kFoot, 3)});
    focal.rows.push_back({"best fit − published", WithSigma(f - reference, sf),
                          WithSigma((f - reference) / kFoot, sf / kFoot)});
  }
  focal.rows.push_back({"best fit − design", WithSigma(f - design, sf),
                        WithSigma((f - design) / kFoot, sf / kFoot)});
  const auto& fl = a.focal_lengths;
  if (fl.points > 0) {
    focal.rows.push_back({fmt::format("mean of p/4 = r²/4z over {} points", fl.points),
                          WithSigma(fl.mean_m, fl.standard_error_m),
                          WithSigma(fl.mean_m / kFoot, fl.standard_error_m / kFoot)});
    for (const auto& z : fl.zones) {
      if (z.points == 0) continue;
      focal.rows.push_back({fmt::format("  zone r = {:.2f}–{:.2f} m ({} points)", z.inner_radius_m,
                                        z.outer_radius_m, z.points),
                            WithSigma(z.mean_m, z.standard_error_m),
                            WithSigma(z.mean_m / kFoot, z.standard_error_m / kFoot)});
    }
  }
  section.Add(focal);

  const std::string u = c.unit_symbol;
  const int d = std::max(2, LengthDecimals(c) - 1);
  Table rms{
      "Surface RMS: deviations from the design paraboloid",
      {"axes", "points", "RMS axial (" + u + ")", "RMS normal (" + u + ")",
       "RMS half-path (" + u + ")", "half-path, taper-weighted (" + u + ")", "D (m)", "D/RMS"}};
  auto add = [&](const std::string& name, const surface::AxesDeviations& axes) {
    const auto& g = axes.figures;
    rms.rows.push_back({name, std::to_string(g.points), Fixed(c.L(g.rms_axial_m), d),
                        Fixed(c.L(g.rms_normal_m), d), Fixed(c.L(g.rms_half_path_m), d),
                        Fixed(c.L(g.rms_half_path_weighted_m), d), Fixed(g.diameter_m, 3),
                        Fixed(g.diameter_over_rms, 0)});
  };
  add("B: best-fit axes", a.best_fit_axes);
  if (a.construction_axes) add("A: construction axes", *a.construction_axes);
  section.Add(rms);

  if (!a.ruze.empty()) {
    Table ruze{"Ruze gain loss (half-path RMS on the best-fit axes)",
               {"frequency (GHz)", "λ (mm)", "G/G₀", "loss (dB)"}};
    for (const auto& r : a.ruze) {
      ruze.rows.push_back({Sig(r.frequency_hz / 1e9, 4),
                           Sig(299792458.0 / r.frequency_hz / kMillimetre, 4),
                           Fixed(r.gain_factor, 4), Fixed(r.loss_db, 3)});
    }
    section.Add(ruze);
  }
  const bool weighted = !run.surface->points.empty() && run.surface->points.front().covariance_m2 &&
                        fit.observations > 0;
  const surface::ParaboloidFitOptions& fit_options = c.Project().surface->analysis.best_fit;
  const std::string level =
      fit.test_alpha <= 0 ? std::string("off")
      : fit_options.snooping_level == SnoopingLevel::kFamily
          ? fmt::format(
                "α = {:g} for all tests together, {:.3g} per test (Šidák), critical |t| = "
                "{:.2f}",
                fit_options.snooping_alpha, fit.test_alpha, fit.critical_value)
          : fmt::format("α = {:g} per test, critical |t| = {:.2f}", fit.test_alpha,
                        fit.critical_value);
  section.Paragraph(fmt::format(
      "Best fit: σ0 = {} over {} points (redundancy {}); points set aside by its data snooping "
      "({}): {}.",
      weighted ? Sig(fit.sigma0, 3) + " (variance factor against the points' covariances)"
               : Sig(c.L(fit.sigma0), 3) + " " + u,
      fit.observations, fit.redundancy, level,
      fit.blunders.empty() ? "none" : std::to_string(fit.blunders.size())));
  if (!fit.blunders.empty()) {
    Table t{"Surface points set aside by the best fit's data snooping",
            {"point", "test value", "axial deviation (" + u + ")"}};
    for (const auto& p : fit.points) {
      if (!p.blunder) continue;
      t.rows.push_back({p.id, Fixed(p.test_value, 2), Fixed(c.L(p.deviation.axial_m), d)});
    }
    section.Add(t);
  }
  section.Add(Figure{"error-map.svg", "error-map",
                     "Error map: axial deviation from the design surface (error-map.svg, .png).",
                     pictures.error_map});
  return section;
}

Section Quality(const Context& c) {
  const auto& run = c.Run();
  const auto& s = run.adjustment.statistics;
  Section section{"Bundle adjustment", 2, {}};
  Table t{"Quality of the adjustment", {"figure", "value"}};
  t.rows.push_back({"σ0 (a posteriori, unit weight)", Fixed(s.sigma0, 3)});
  t.rows.push_back({"χ² = vᵀPv", Fixed(s.chi_square, 1)});
  t.rows.push_back(
      {fmt::format("χ² acceptance interval (α = {:g})", s.chi_square_alpha),
       fmt::format("[{}, {}]", Fixed(s.chi_square_lower, 1), Fixed(s.chi_square_upper, 1))});
  t.rows.push_back({"χ² test", s.chi_square_passed
                                   ? "passed: residuals agree with the a-priori sigmas"
                                   : (s.chi_square > s.chi_square_upper
                                          ? "FAILED: residuals larger than the sigmas predict"
                                          : "FAILED: residuals smaller than the sigmas predict")});
  t.rows.push_back({"observations / unknowns / redundancy",
                    fmt::format("{} / {} / {}", s.observations, s.unknowns, s.redundancy)});
  t.rows.push_back({"RMS point standard error (" + c.unit_symbol + ")",
                    Sig(c.L(s.rms_point_sigma_m * c.sigma_scale), 3)});
  t.rows.push_back({"object size (m)", Fixed(s.object_size_m, 3)});
  t.rows.push_back(
      {"relative precision", RelativePrecisionText(s.relative_precision / c.sigma_scale)});
  section.Add(t);
  return section;
}

Section Blunders(const Context& c) {
  const auto& run = c.Run();
  const auto& snooping = c.Project().adjustment.data_snooping;
  const double critical = run.adjustment.statistics.w_critical;
  Section section{"Blunders", 2, {}};
  if (snooping.enabled) {
    section.Paragraph(
        snooping.level == adjust::SnoopingLevel::kFamily
            ? fmt::format("Data snooping (Baarda): α = {:g} for the family of all w-tests, {:.3g} "
                          "per test (Šidák), critical |w| = {:.2f}, power {:g}.",
                          snooping.alpha, run.adjustment.statistics.w_alpha, critical,
                          snooping.power)
            : fmt::format(
                  "Data snooping (Baarda): α = {:g} per test, critical |w| = {:.2f}, power {:g}.",
                  snooping.alpha, critical, snooping.power));
  } else {
    section.Paragraph(fmt::format(
        "Data snooping was off; observations with |w| > {:.2f} (α = {:g}) are listed as flagged.",
        critical, snooping.alpha));
  }
  if (run.adjustment.removed.empty()) {
    section.Paragraph("Removed by data snooping: none.");
  } else {
    Table t{"Removed by data snooping, in the order found", {"observation", "w"}};
    for (const auto& r : run.adjustment.removed) {
      t.rows.push_back({r.description, Fixed(r.standardised, 2)});
    }
    section.Add(t);
  }
  Table flagged{"Flagged: still in the adjustment with |w| beyond the critical value",
                {"observation", "residual", "w", "redundancy r"}};
  for (const auto& r : run.adjustment.residuals) {
    if (!(std::abs(r.standardised) > critical)) continue;
    const auto i = static_cast<size_t>(r.index);
    std::string what = fmt::format("{} #{}", adjust::ObservationKindName(r.kind), r.index);
    std::string residual = Sig(r.residual, 3);
    if (r.kind == adjust::ObservationKind::kImagePoint && i < run.network.image_points.size()) {
      what = fmt::format("image point {} in {} ({})", run.network.image_points[i].point_id,
                         run.network.image_points[i].image_id, r.component == 0 ? "x" : "y");
      residual = Um(r.residual) + " µm";
    } else if (r.kind == adjust::ObservationKind::kControl && i < run.network.control.size()) {
      what = fmt::format("control {} {}", run.network.control[i].point_id, "xyz"[r.component % 3]);
      residual = Sig(c.L(r.residual), 3) + " " + c.unit_symbol;
    }
    flagged.rows.push_back({what, residual, Fixed(r.standardised, 2), Fixed(r.redundancy, 2)});
  }
  if (flagged.rows.empty()) {
    section.Paragraph("Flagged: none.");
  } else {
    section.Add(flagged);
  }
  return section;
}

std::optional<Section> VarianceComponents(const Context& c) {
  const auto& v = c.Run().adjustment.variance_components;
  if (v.empty()) return std::nullopt;
  Section section{"Variance components", 2, {}};
  Table t{"Estimated σ0 of each observation group against its a-priori sigmas",
          {"group", "observations", "redundancy", "factor"}};
  for (const auto& g : v) {
    t.rows.push_back(
        {g.group, std::to_string(g.observations), Fixed(g.redundancy, 1), Fixed(g.factor, 3)});
  }
  section.Add(t);
  return section;
}

std::optional<Section> Interior(const Context& c) {
  const auto& run = c.Run();
  Table summary{"Fiducial fit per plate",
                {"image", "transform", "fiducials", "RMS (µm)", "σ0 (µm)", "redundancy"}};
  Table residuals{"Fiducial residuals (transformed measurement − calibrated)",
                  {"image", "fiducial", "vx (µm)", "vy (µm)", "|v| (µm)"}};
  for (const auto& r : run.interior) {
    if (!r.fiducial_fit) continue;
    const auto& fit = *r.fiducial_fit;
    summary.rows.push_back({r.image_id, camera::FiducialTransformName(fit.transform()),
                            std::to_string(fit.residuals().size()), Um(fit.rms_m()),
                            fit.sigma0_m() ? Um(*fit.sigma0_m()) : Dash(),
                            std::to_string(fit.redundancy())});
    for (const auto& v : fit.residuals()) {
      residuals.rows.push_back(
          {r.image_id, v.id, Um(v.residual_m.x()), Um(v.residual_m.y()), Um(v.residual_m.norm())});
    }
  }
  if (summary.rows.empty()) return std::nullopt;
  Section section{"Interior orientation of the plates", 2, {}};
  section.Add(summary);
  section.Add(residuals);
  return section;
}

Section Exterior(const Context& c, const std::vector<ImagePointResidual>& image_residuals) {
  const auto& run = c.Run();
  const std::string u = c.unit_symbol;
  const int d = LengthDecimals(c);
  Section section{"Exterior orientation", 2, {}};
  Table t{"Projection centres (site frame) and rotations cam_from_world",
          {"image", "X (" + u + ")", "Y (" + u + ")", "Z (" + u + ")", "σX, σY, σZ (" + u + ")",
           "σ rotation about camera x, y, z (″)", "quaternion w, x, y, z", "ω, φ, κ (°)",
           "σω, σφ, σκ (″)", "points", "RMS residual (µm)"}};
  for (const auto& image : run.adjustment.images) {
    const Eigen::Vector3d centre = image.centre_in_world();
    std::string sc = Dash(), sr = Dash(), sa = Dash();
    const Eigen::Quaterniond q = image.cam_from_world.rotation.normalized();
    if (image.has_covariance) {
      const Eigen::Matrix<double, 6, 1> s =
          image.covariance.diagonal().cwiseMax(0.0).cwiseSqrt() * c.sigma_scale;
      sc = fmt::format("{}, {}, {}", Sig(c.L(s[3])), Sig(c.L(s[4])), Sig(c.L(s[5])));
      sr = fmt::format("{}, {}, {}", Sig(s[0] / kArcSecond), Sig(s[1] / kArcSecond),
                       Sig(s[2] / kArcSecond));
    }
    if (const std::optional<Eigen::Vector3d> angle_sigmas = OmegaPhiKappaSigmas(c, image)) {
      const Eigen::Vector3d arc_seconds = *angle_sigmas / kArcSecond;
      sa = fmt::format("{}, {}, {}", Sig(arc_seconds[0]), Sig(arc_seconds[1]), Sig(arc_seconds[2]));
    }
    const camera::OmegaPhiKappa angles = camera::OmegaPhiKappaOf(q);
    const ImageResidualFigures figures = ImageResidualsOf(image_residuals, image.id);
    t.rows.push_back(
        {image.id, Fixed(c.L(centre.x()), d), Fixed(c.L(centre.y()), d), Fixed(c.L(centre.z()), d),
         sc, sr, fmt::format("{:.8f}, {:.8f}, {:.8f}, {:.8f}", q.w(), q.x(), q.y(), q.z()),
         fmt::format("{:.6f}, {:.6f}, {:.6f}", angles.omega_rad / kDegree, angles.phi_rad / kDegree,
                     angles.kappa_rad / kDegree),
         sa, std::to_string(figures.points), figures.rms_m ? Um(*figures.rms_m) : Dash()});
  }
  section.Add(t);
  section.Paragraph(
      "ω, φ, κ: world_from_photo = Rx(ω)·Ry(φ)·Rz(κ), the photo frame x right, y up, z towards "
      "the back of the camera (the camera frame turned 180° about x); a vertical photograph "
      "with its x along the site's x has ω = φ = κ = 0. The quaternion is cam_from_world with "
      "the camera frame x right, y down, z into the scene (COLMAP's and OpenCV's).");
  return section;
}

Section Cameras(const Context& c) {
  const auto& run = c.Run();
  Section section{"Camera calibration", 2, {}};
  for (const auto& camera : run.adjustment.cameras) {
    const camera::CameraCalibration* calibration = c.Calibration(camera.id);
    Table t{fmt::format("Camera {}{}", camera.id,
                        calibration ? " (" + calibration->source + ")" : std::string()),
            {"parameter", "unit", "calibration file", "adjusted", "free"}};
    const Eigen::VectorXd sigma = camera.has_covariance
                                      ? Eigen::VectorXd(camera.StandardErrors() * c.sigma_scale)
                                      : Eigen::VectorXd();
    for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
      // c, x0, y0 in mm (the unit camera files and engineers use); the distortion terms in SI.
      const bool length = k <= camera::CollinearityModel::kY0;
      const double scale = length ? 1.0 / kMillimetre : 1.0;
      const char* units[] = {"mm", "mm", "mm", "m⁻²", "m⁻⁴", "m⁻⁶", "m⁻¹", "m⁻¹", "1", "1"};
      const double value = camera.model.parameters()[static_cast<size_t>(k)];
      std::string adjusted = length ? Fixed(value * scale, 4) : Sig(value, 6);
      const int f = FreeIndex(camera, k);
      if (f >= 0 && f < sigma.size()) {
        adjusted = length ? WithSigma(value * scale, sigma[f] * scale)
                          : fmt::format("{} ± {}", Sig(value, 6), Sig(sigma[f], 2));
      }
      std::string file = Dash();
      if (calibration) {
        const double v = calibration->model.parameters()[static_cast<size_t>(k)];
        file = length ? Fixed(v * scale, 4) : Sig(v, 6);
      }
      t.rows.push_back(
          {CollinearityModel::ParameterName(static_cast<CollinearityModel::Parameter>(k)), units[k],
           file, adjusted, f >= 0 ? "yes" : "no"});
    }
    section.Add(t);
    if (const AdjustedCameraFile* file = c.CameraFile(camera.id)) {
      section.Paragraph(
          file->text.empty()
              ? fmt::format("The adjusted calibration of camera {} could not be written as a "
                            "camera file: {}",
                            camera.id, file->problem)
              : fmt::format("The adjusted calibration of camera {} is `{}` (an rtcal-camera "
                            "file, the adjusted parameters' status calibrated).",
                            camera.id, file->path));
    }
    if (camera.has_covariance && camera.free_parameters.size() > 1) {
      const Eigen::MatrixXd r = camera.Correlation();
      Table corr{fmt::format("Correlations of camera {}'s free parameters", camera.id), {""}};
      for (const auto p : camera.free_parameters)
        corr.header.push_back(CollinearityModel::ParameterName(p));
      for (Eigen::Index i = 0; i < r.rows(); ++i) {
        std::vector<std::string> row{
            CollinearityModel::ParameterName(camera.free_parameters[static_cast<size_t>(i)])};
        for (Eigen::Index j = 0; j < r.cols(); ++j) row.push_back(j <= i ? Fixed(r(i, j), 2) : "");
        corr.rows.push_back(row);
      }
      section.Add(corr);
    }
  }
  if (run.adjustment.cameras.empty()) section.Paragraph("No cameras adjusted.");
  return section;
}

std::optional<Section> CheckPoints(const Context& c) {
  const auto& checks = c.Run().adjustment.check_points;
  if (checks.empty()) return std::nullopt;
  const std::string u = c.unit_symbol;
  Section section{"Check points", 2, {}};
  Table t{"Adjusted − known coordinates",
          {"point", "dx (" + u + ")", "dy (" + u + ")", "dz (" + u + ")", "σx, σy, σz (" + u + ")",
           "|d| (" + u + ")"}};
  const int d = LengthDecimals(c);
  for (const auto& p : checks) {
    const Eigen::Vector3d s = p.sigma_m * c.sigma_scale;
    t.rows.push_back({p.point_id, Fixed(c.L(p.difference_m.x()), d),
                      Fixed(c.L(p.difference_m.y()), d), Fixed(c.L(p.difference_m.z()), d),
                      fmt::format("{}, {}, {}", Sig(c.L(s.x())), Sig(c.L(s.y())), Sig(c.L(s.z()))),
                      Fixed(c.L(p.difference_m.norm()), d)});
  }
  section.Add(t);
  return section;
}

Section Residuals(const Context& c, const Pictures& pictures) {
  const auto& run = c.Run();
  Section section{"Residuals", 2, {}};
  Table t{"Residuals by observation kind", {"kind", "count", "RMS residual", "RMS w", "max |w|"}};
  for (const KindResiduals& k : ResidualsByKind(run)) {
    std::string rms_text;
    switch (k.kind) {
      case adjust::ObservationKind::kImagePoint:
        rms_text = Um(k.rms_residual) + " µm";
        break;
      case adjust::ObservationKind::kDirection:
      case adjust::ObservationKind::kZenithAngle:
        rms_text = Sig(k.rms_residual / kArcSecond) + "″";
        break;
      default:
        rms_text = Sig(c.L(k.rms_residual)) + " " + c.unit_symbol;
    }
    t.rows.push_back({adjust::ObservationKindName(k.kind), std::to_string(k.count), rms_text,
                      Fixed(k.rms_standardised, 2), Fixed(k.max_abs_standardised, 2)});
  }
  section.Add(t);
  section.Add(
      Figure{"residuals.svg", "residuals",
             "Image residuals per image, magnified, and the histogram of w (residuals.svg).",
             pictures.residuals});
  return section;
}

Section Solver(const Context& c) {
  const auto& s = c.Run().adjustment.solver;
  Section section{"Solver", 2, {}};
  Table t{"", {"", ""}};
  t.rows.push_back({"termination", s.termination.empty() ? Dash() : s.termination});
  t.rows.push_back({"converged", s.converged ? "yes" : "no"});
  t.rows.push_back(
      {"iterations (last solve) / solves", fmt::format("{} / {}", s.iterations.size(), s.solves)});
  t.rows.push_back({"cost initial → final",
                    fmt::format("{} → {}", Sig(s.initial_cost, 6), Sig(s.final_cost, 6))});
  t.rows.push_back({"linear solver", s.linear_solver.empty() ? Dash() : s.linear_solver});
  t.rows.push_back({"solve / covariance time (s)",
                    fmt::format("{:.3f} / {:.3f}", s.solve_seconds, s.covariance_seconds)});
  section.Add(t);
  return section;
}

}  // namespace

Document ProjectDocument(const Context& c, bool with_surface, const std::string& error_map_svg,
                         const std::string& residuals_svg) {
  const Pictures pictures{error_map_svg, residuals_svg};
  Document doc{c.title, {}};
  doc.sections.push_back(Summary(c));
  if (with_surface && c.Run().surface) doc.sections.push_back(Surface(c, pictures));
  if (auto s = with_surface ? PanelSection(c) : std::nullopt) doc.sections.push_back(*s);
  doc.sections.push_back(Quality(c));
  doc.sections.push_back(Blunders(c));
  if (auto s = VarianceComponents(c)) doc.sections.push_back(*s);
  if (auto s = CheckPoints(c)) doc.sections.push_back(*s);
  if (auto s = Interior(c)) doc.sections.push_back(*s);
  doc.sections.push_back(Exterior(c, ImagePointResiduals(c.Run())));
  doc.sections.push_back(Cameras(c));
  doc.sections.push_back(Residuals(c, pictures));
  doc.sections.push_back(Solver(c));
  return doc;
}

}  // namespace rtcal::report::detail
