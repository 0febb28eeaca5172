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
#include "text_format.h"

namespace rtcal::report::detail {
namespace {

using camera::CollinearityModel;

std::string Um(double metres) { return Fixed(metres / kMicrometre, 2); }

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
  for (const auto& w : run.warnings) section.Warning(w);
  return section;
}

// The photographs' automatic measurement (a field with dots): one row per image, at most
// kMaxImageRows (the images with the lowest share of matched dots first beyond that), and the
// totals.
std::optional<Section> AutomaticMeasurement(const Context& c) {
  const auto& m = c.Run().dot_measurement;
  if (!m) return std::nullopt;
  constexpr std::size_t kMaxImageRows = 50;
  Section section{"Automatic measurement", 2, {}};
  int found = 0, near = 0, matched = 0, ambiguous = 0, unmatched = 0, coded = 0, driven = 0;
  int rejected = 0;
  for (const auto& i : m->images) {
    rejected += i.blobs_rejected;
    found += i.dots_found;
    near += i.dots_near_tags;
    matched += i.matched;
    ambiguous += i.ambiguous;
    unmatched += i.unmatched;
    coded += i.coded_points;
    driven += i.oriented_by == "driveback";
  }
  section.Paragraph(fmt::format(
      "{} photograph(s): {} coded target point(s) measured, {} blob(s) rejected by the dot "
      "detector, {} dot(s) found, {} left out as inside "
      "or near a tag, {} matched ({:.1f} %) into {} named point(s), {} held back as ambiguous, {} "
      "unmatched. {} image(s) oriented by driveback (from matched dots).",
      m->images.size(), coded, rejected, found, near, matched,
      found > near ? 100.0 * matched / (found - near) : 0.0, m->points, ambiguous, unmatched,
      driven));
  section.Paragraph(fmt::format(
      "Eccentricity correction (ellipse centre → image of the circle's centre): RMS {} px, "
      "largest {} px, over {} measurement(s); {} left as measured.",
      Fixed(m->eccentricity_rms_px, 3), Fixed(m->eccentricity_largest_px, 3),
      m->eccentricity_corrected, m->eccentricity_skipped));
  std::vector<const measure::ImageMatches*> rows;
  for (const auto& i : m->images) rows.push_back(&i);
  std::string caption = "Dots per photograph";
  if (rows.size() > kMaxImageRows) {
    auto share = [](const measure::ImageMatches* i) {
      const int usable = i->dots_found - i->dots_near_tags;
      return usable > 0 ? static_cast<double>(i->matched) / usable : 0.0;
    };
    std::stable_sort(rows.begin(), rows.end(),
                     [&](const auto* a, const auto* b) { return share(a) < share(b); });
    rows.resize(kMaxImageRows);
    caption = fmt::format("Dots per photograph: the {} of {} with the lowest share matched",
                          kMaxImageRows, m->images.size());
  }
  Table t{caption,
          {"image", "coded points", "blobs rejected", "dots found", "near tags", "matched",
           "ambiguous", "unmatched", "oriented by"}};
  for (const auto* i : rows) {
    t.rows.push_back({i->image_id, std::to_string(i->coded_points),
                      std::to_string(i->blobs_rejected), std::to_string(i->dots_found),
                      std::to_string(i->dots_near_tags), std::to_string(i->matched),
                      std::to_string(i->ambiguous), std::to_string(i->unmatched),
                      i->oriented_by.empty() ? "not oriented" : i->oriented_by});
  }
  section.Add(t);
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
  const double sigma_point = s.rms_point_sigma_m * c.sigma_scale;
  t.rows.push_back({"RMS point standard error per coordinate, 3-D (" + c.unit_symbol + ")",
                    Sig(c.L(sigma_point), 3) + ", " + Sig(c.L(sigma_point * std::sqrt(3.0)), 3)});
  t.rows.push_back({"object size (m)", Fixed(s.object_size_m, 3)});
  t.rows.push_back({"relative precision: object size / RMS σ per coordinate",
                    OneIn(s.relative_precision / c.sigma_scale)});
  t.rows.push_back({"relative precision: object size / RMS 3-D σ (√(σx² + σy² + σz²))",
                    OneIn(s.relative_precision / c.sigma_scale / std::sqrt(3.0))});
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
  const int d = DecimalsResolving(kMicrometre, c.metres_per_unit, 9);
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
    for (int k = 0; k < CollinearityModel::kNumParameters; ++k) {
      // Every term in millimetres, as camera files and calibration certificates give them: c, x0,
      // y0 in mm, K1…K3 in mm⁻², mm⁻⁴, mm⁻⁶, P1, P2 in mm⁻¹ (the model holds them in metres).
      const bool length = k <= CollinearityModel::kY0;
      const auto parameter = static_cast<CollinearityModel::Parameter>(k);
      const double scale = CollinearityModel::MillimetreScale(parameter);
      const double value = camera.model.parameters()[static_cast<size_t>(k)];
      std::string adjusted = length ? Fixed(value * scale, 4) : Sig(value * scale, 6);
      const int f = FreeIndex(camera, k);
      if (f >= 0 && f < sigma.size()) {
        adjusted = length ? WithSigma(value * scale, sigma[f] * scale)
                          : fmt::format("{} ± {}", Sig(value * scale, 6), Sig(sigma[f] * scale, 2));
      }
      std::string file = Dash();
      if (calibration) {
        const double v = calibration->model.parameters()[static_cast<size_t>(k)];
        file = length ? Fixed(v * scale, 4) : Sig(v * scale, 6);
      }
      t.rows.push_back({CollinearityModel::ParameterName(parameter),
                        CollinearityModel::MillimetreUnit(parameter), file, adjusted,
                        f >= 0 ? "yes" : "no"});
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
  const int d = DecimalsResolving(kMicrometre, c.metres_per_unit, 9);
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

Section Residuals(const Context& c, const std::string& residuals_svg) {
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
             residuals_svg});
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
  t.rows.push_back(
      {"reduced system of the statistics", s.statistics_form.empty() ? Dash() : s.statistics_form});
  t.rows.push_back({"solve / covariance time (s)",
                    fmt::format("{:.3f} / {:.3f}", s.solve_seconds, s.covariance_seconds)});
  section.Add(t);
  return section;
}

}  // namespace

Document ProjectDocument(const Context& c, const std::vector<Section>& surface_sections,
                         const std::string& residuals_svg) {
  Document doc{c.title, {}};
  doc.sections.push_back(Summary(c));
  for (const Section& s : surface_sections) doc.sections.push_back(s);
  if (auto s = AutomaticMeasurement(c)) doc.sections.push_back(*s);
  doc.sections.push_back(Quality(c));
  doc.sections.push_back(Blunders(c));
  if (auto s = VarianceComponents(c)) doc.sections.push_back(*s);
  if (auto s = CheckPoints(c)) doc.sections.push_back(*s);
  if (auto s = Interior(c)) doc.sections.push_back(*s);
  doc.sections.push_back(Exterior(c, ImagePointResiduals(c.Run())));
  doc.sections.push_back(Cameras(c));
  doc.sections.push_back(Residuals(c, residuals_svg));
  doc.sections.push_back(Solver(c));
  return doc;
}

}  // namespace rtcal::report::detail
