// The surface part of the reports (surface_report.h): the tables, maps and per-point CSV of a
// reflector analysis, built once for the project report and the surface job's.

#include "rtcal/report/surface_report.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/version.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/error_map_figure.h"
#include "rtcal/report/panel_files.h"
#include "rtcal/surface/error_map.h"

#include "panel_section.h"
#include "text_format.h"

namespace rtcal::report {
namespace {

using detail::Dash;
using detail::Fixed;
using detail::Sig;
using detail::WithSigma;

constexpr double kArcSec = kArcSecond;

/// Lengths in the report's unit.
struct Units {
  LengthUnit unit;
  double per_metre() const { return 1.0 / MetresPer(unit); }
  std::string symbol() const { return LengthUnitSymbol(unit); }
  double L(double metres) const { return metres * per_metre(); }
  /// Decimals that resolve 10 µm in this unit (2 in mm, 5 in m).
  int Decimals() const { return detail::DecimalsResolving(1e-5, MetresPer(unit), 9); }
};

std::string Verdict(const surface::FocalLengthComparison& c) {
  if (!(c.sigma_m > 0)) return c.consistent ? "equal" : "differs (no σ to judge by)";
  return c.consistent ? fmt::format("consistent ({:.2f} ≤ {:.2f})", c.test_value, c.critical_value)
                      : fmt::format("differs ({:.2f} > {:.2f})", c.test_value, c.critical_value);
}

Section FocalLengthSection(const SurfaceReportInput& in) {
  const surface::SurfaceAnalysis& a = in.analysis;
  const double design = a.best_fit_axes.design.focal_length_m;  // the design f the analysis used
  Section section{"Focal length", 3, {}};
  Table t{"",
          {"", "m", "ft", "|d|/σ", "verdict"},
          {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kLeft}};
  // A focal length (or a comparison's difference of two) with its σ, in metres and in feet.
  const auto row = [&](std::string name, double value, double sigma, std::string test = "",
                       std::string verdict = "") {
    t.rows.push_back({std::move(name), WithSigma(value, sigma),
                      WithSigma(value / kFoot, sigma / kFoot), std::move(test),
                      std::move(verdict)});
  };
  const auto comparison = [&](std::string name, const surface::FocalLengthComparison& c) {
    row(std::move(name), c.difference_m, c.sigma_m, Fixed(c.test_value, 2), Verdict(c));
  };
  row("best-fit paraboloid (axes B)", a.best_fit.paraboloid.focal_length_m,
      a.best_fit.standard_errors[surface::kFocalLength]);
  t.rows.push_back({"design", Fixed(design, 4), Fixed(design / kFoot, 3), "", ""});
  comparison("best fit − design", a.focal_length_vs_design);
  if (const auto& published = in.options.published_focal_length) {
    row(published->source.empty() ? std::string("published") : "published: " + published->source,
        published->focal_length_m, published->sigma_m);
    if (const auto& c = a.focal_length_vs_published) {
      comparison("best fit − published (σ combined)", *c);
    }
  }
  const auto& fl = a.focal_lengths;
  if (fl.points > 0) {
    row(fmt::format("mean of p/4 = r²/4z over {} points", fl.points), fl.mean_m,
        fl.standard_error_m);
    for (const auto& z : fl.zones) {
      if (z.points == 0) continue;
      row(fmt::format("  zone r = {:.2f}–{:.2f} m ({} points)", z.inner_radius_m, z.outer_radius_m,
                      z.points),
          z.mean_m, z.standard_error_m);
    }
  }
  section.Add(t);
  section.Paragraph(fmt::format(
      "Verdict: |d|/σ against the two-sided normal critical value at α = {:g}; a published value "
      "given without σ is compared with the fit's σ alone.",
      in.options.comparison_alpha));
  return section;
}

std::optional<Section> FeedSection(const SurfaceReportInput& in, const Units& u) {
  if (!in.analysis.feed) return std::nullopt;
  const surface::FeedPosition& feed = *in.analysis.feed;
  const int d = u.Decimals();
  Section section{"What to do with the feed", 3, {}};
  section.Paragraph(
      "The best-fit paraboloid (axes B) against the design axes (the construction axes A: x, y "
      "lateral, z along the design axis towards the focus, origin at the design vertex, with the "
      "design focal length). The σ are the best fit's; the design axes are taken as exact.");
  Table t{"In the design axes",
          {"figure", "x", "y", "z", "σx, σy, σz"},
          {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight}};
  auto vector_row = [&](const std::string& name, const surface::Estimate<3>& e) {
    const Eigen::Vector3d s = e.Sigmas();
    t.rows.push_back({name + " (" + u.symbol() + ")", Fixed(u.L(e.value.x()), d),
                      Fixed(u.L(e.value.y()), d), Fixed(u.L(e.value.z()), d),
                      fmt::format("{}, {}, {}", Fixed(u.L(s.x()), d), Fixed(u.L(s.y()), d),
                                  Fixed(u.L(s.z()), d))});
  };
  vector_row("vertex shift, best fit − design", feed.vertex_shift);
  const Eigen::Vector2d tilt_sigma = feed.axis_tilt.Sigmas();
  t.rows.push_back({"axis tilt towards +x, +y (″)", Fixed(feed.axis_tilt.value.x() / kArcSec, 1),
                    Fixed(feed.axis_tilt.value.y() / kArcSec, 1), "",
                    fmt::format("{}, {}", Fixed(tilt_sigma.x() / kArcSec, 1),
                                Fixed(tilt_sigma.y() / kArcSec, 1))});
  vector_row("focus shift, best fit − design", feed.focus_shift);
  section.Add(t);
  const double lateral_tilt =
      std::max(std::abs(feed.correlation(0, 3)), std::abs(feed.correlation(1, 4)));
  if (lateral_tilt > 0.95) {
    section.Note(fmt::format(
        "Lateral shift and tilt are correlated up to {:.3f}: the points hardly tell them apart, so "
        "both carry large σ and the lateral part of the feed's move is uncertain; the axial part "
        "(z) is not affected. Holding the tilts or the lateral shift (best_fit: fix_tilts, "
        "fix_lateral_shift) separates them when one is known.",
        lateral_tilt));
  }
  const Eigen::Vector3d& move = feed.focus_shift.value;
  const Eigen::Vector3d move_sigma = feed.focus_shift.Sigmas();
  section.Paragraph(fmt::format(
      "**Move the feed's phase centre by ({}, {}, {}) ± ({}, {}, {}) {}** (design axes) to put "
      "it at the focus of the surface as built; the residuals about that paraboloid (the "
      "refocused surface below) are what remains. The focal length changes by {} {}.",
      Fixed(u.L(move.x()), d), Fixed(u.L(move.y()), d), Fixed(u.L(move.z()), d),
      Fixed(u.L(move_sigma.x()), d), Fixed(u.L(move_sigma.y()), d), Fixed(u.L(move_sigma.z()), d),
      u.symbol(),
      WithSigma(u.L(feed.focal_length_change.value[0]), u.L(feed.focal_length_change.Sigmas()[0])),
      u.symbol()));

  Table correlation{"Correlations of these figures", {""}};
  static constexpr const char* kShort[8] = {"vx", "vy", "vz", "tilt x", "tilt y", "fx", "fy", "fz"};
  for (const char* name : kShort) correlation.header.emplace_back(name);
  for (int r = 0; r < 8; ++r) {
    std::vector<std::string> row{fmt::format("{} ({})", kShort[r], surface::FeedFigureName(r))};
    for (int c = 0; c < 8; ++c) row.push_back(Fixed(feed.correlation(r, c), 2));
    correlation.rows.push_back(row);
  }
  section.Add(correlation);

  Table site{"In the site frame (the points' frame)",
             {"", "X", "Y", "Z", "σX, σY, σZ"},
             {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight}};
  auto site_row = [&](const std::string& name, const Eigen::Vector3d& v,
                      const std::optional<Eigen::Vector3d>& s) {
    site.rows.push_back({name + " (" + u.symbol() + ")", Fixed(u.L(v.x()), d), Fixed(u.L(v.y()), d),
                         Fixed(u.L(v.z()), d),
                         s ? fmt::format("{}, {}, {}", Fixed(u.L(s->x()), d), Fixed(u.L(s->y()), d),
                                         Fixed(u.L(s->z()), d))
                           : Dash()});
  };
  site_row("best-fit vertex", feed.vertex_site.value, feed.vertex_site.Sigmas());
  site_row("best-fit focus", feed.focus_site.value, feed.focus_site.Sigmas());
  site_row("design focus", feed.design_focus_site, std::nullopt);
  site_row("focus shift", feed.focus_shift_site.value, feed.focus_shift_site.Sigmas());
  site.rows.push_back({"best-fit axis (unit vector)", Fixed(feed.axis_site.x(), 6),
                       Fixed(feed.axis_site.y(), 6), Fixed(feed.axis_site.z(), 6), Dash()});
  section.Add(site);
  return section;
}

std::string Sigma0Text(const surface::ParaboloidFit& fit, const Units& u) {
  return fit.weighted_by_point_covariances
             ? fmt::format(
                   "σ0 = {} (dimensionless variance factor: the residuals against the "
                   "points' own covariances along the normal, ≈ 1 when those are right)",
                   Sig(fit.sigma0, 3))
             : fmt::format(
                   "σ0 = {} {} (RMS normal residual with unit weights, the σ of each "
                   "point)",
                   Fixed(u.L(fit.sigma0), u.Decimals()), u.symbol());
}

Section RmsSection(const SurfaceReportInput& in, const Units& u) {
  const surface::SurfaceAnalysis& a = in.analysis;
  const int d = u.Decimals();
  const std::string s = u.symbol();
  Section section{"Surface RMS", 3, {}};
  Table rms{"",
            {"surface", "points", "RMS axial (" + s + ")", "RMS normal (" + s + ")",
             "RMS half-path (" + s + ")", "half-path, taper-weighted (" + s + ")", "D (m)",
             "D / RMS half-path"}};
  auto add = [&](const std::string& name, const surface::SurfaceFigures& g) {
    rms.rows.push_back({name, std::to_string(g.points), Fixed(u.L(g.rms_axial_m), d),
                        Fixed(u.L(g.rms_normal_m), d), Fixed(u.L(g.rms_half_path_m), d),
                        Fixed(u.L(g.rms_half_path_weighted_m), d), Fixed(g.diameter_m, 3),
                        Fixed(g.diameter_over_rms, 0)});
  };
  add("refocused: about the best-fit paraboloid", a.refocused.figures);
  if (a.construction_axes) add("A: design on the construction axes", a.construction_axes->figures);
  add("B: design on the best-fit axes", a.best_fit_axes.figures);
  section.Add(rms);
  const double df = a.best_fit.paraboloid.focal_length_m - a.best_fit_axes.design.focal_length_m;
  section.Paragraph(fmt::format(
      "The **refocused** surface is what remains once the feed sits at the best-fit focus: it "
      "sets the gain. A and B measure the surface against the design focal length. B puts the "
      "design f on the best-fit vertex and axis, so it also holds the focus error of the design "
      "(best fit − design = {} {}); A estimates its vertex height for the design f{}, which "
      "absorbs part of that error, so B can exceed A. Axial: along the axis; normal: along the "
      "surface normal; half-path: the reflected path's half-length change (normal × cos(ψ/2)), "
      "Ruze's ε. All RMS are about zero, unweighted, blunders excluded; the taper-weighted column "
      "weights by the illumination amplitude.",
      Fixed(u.L(df), d), s,
      a.construction_axes
          ? fmt::format(" (offset {} {})",
                        Fixed(u.L(a.construction_axes->vertex_height_offset_m), d), s)
          : std::string()));
  const auto& fit = a.best_fit;
  section.Paragraph(fmt::format("Best fit: {} over {} points (redundancy {}).", Sigma0Text(fit, u),
                                fit.observations, fit.redundancy));
  return section;
}

std::optional<Section> RuzeSection(const SurfaceReportInput& in, const Units& u) {
  const surface::SurfaceAnalysis& a = in.analysis;
  if (a.ruze.empty()) return std::nullopt;
  Section section{"Gain: Ruze's formula on the refocused surface", 3, {}};
  const double eps = a.refocused.figures.rms_half_path_m;
  section.Paragraph(fmt::format(
      "G/G₀ = exp(−(4π ε/λ)²) with ε = {} {}, the refocused half-path RMS (Ruze 1966). The formula "
      "is a small-error result: it is given where ε ≤ λ/(4π) (a loss of at most 4.34 dB), and "
      "not beyond. Aperture efficiency = taper efficiency {} × G/G₀ (spillover, blockage and feed "
      "losses not included).",
      Fixed(u.L(eps), u.Decimals()), u.symbol(), Fixed(a.refocused.taper_efficiency, 3)));
  Table t{
      "",
      {"frequency (GHz)", "λ (mm)", "λ/ε", "G/G₀", "loss (dB)", "aperture efficiency", "formula"},
      {Align::kRight, Align::kRight, Align::kRight, Align::kRight, Align::kRight, Align::kRight,
       Align::kLeft}};
  for (const auto& r : a.ruze) {
    const double ratio = eps > 0 ? r.wavelength_m / eps : INFINITY;
    t.rows.push_back(
        {Sig(r.frequency_hz / 1e9, 4), Sig(r.wavelength_m / kMillimetre, 4),
         std::isfinite(ratio) ? Fixed(ratio, 1) : Dash(),
         r.valid ? Fixed(r.gain_factor, 3) : Dash(), r.valid ? Fixed(r.loss_db, 2) : Dash(),
         r.valid ? Fixed(r.aperture_efficiency, 3) : Dash(),
         r.valid ? std::string("holds")
                 : fmt::format("not valid: ε > λ/4π = {} {}",
                               Fixed(u.L(r.wavelength_m / (4 * kPi)), u.Decimals()), u.symbol())});
  }
  section.Add(t);
  return section;
}

std::optional<Section> BlunderSection(const SurfaceReportInput& in, const Units& u) {
  const auto& fit = in.analysis.best_fit;
  const std::string level =
      fit.test_alpha <= 0 ? std::string("off")
      : in.options.best_fit.snooping_level == SnoopingLevel::kFamily
          ? fmt::format(
                "α = {:g} for all tests together, {:.3g} per test (Šidák), critical |t| "
                "= {:.2f}",
                in.options.best_fit.snooping_alpha, fit.test_alpha, fit.critical_value)
          : fmt::format("α = {:g} per test, critical |t| = {:.2f}", fit.test_alpha,
                        fit.critical_value);
  Section section{"Points set aside", 3, {}};
  section.Paragraph(fmt::format("Data snooping of the best fit ({}): {}.", level,
                                fit.blunders.empty()
                                    ? std::string("none set aside")
                                    : fmt::format("{} set aside", fit.blunders.size())));
  if (fit.blunders.empty()) return section;
  Table t{"",
          {"point", "test value", "normal deviation from best fit (" + u.symbol() + ")",
           "axial deviation from design, B (" + u.symbol() + ")"}};
  for (size_t i = 0; i < fit.points.size(); ++i) {
    const auto& p = fit.points[i];
    if (!p.blunder) continue;
    t.rows.push_back({p.id, Fixed(p.test_value, 2), Fixed(u.L(p.deviation.normal_m), u.Decimals()),
                      Fixed(u.L(in.analysis.best_fit_axes.deviations[i].axial_m), u.Decimals())});
  }
  section.Add(t);
  return section;
}

/// The most points the per-point table lists in full; beyond it, the flagged points and the
/// largest test values (the CSV has them all).
constexpr size_t kFullTable = 150;
constexpr size_t kLargest = 20;

Section PointSection(const SurfaceReportInput& in, const Units& u) {
  const surface::SurfaceAnalysis& a = in.analysis;
  const auto& fit = a.best_fit;
  Section section{"Refocused deviations per point", 3, {}};
  std::vector<size_t> rows(fit.points.size());
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = i;
  if (rows.size() > kFullTable) {
    std::vector<size_t> order = rows;
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
      return std::abs(fit.points[x].test_value) > std::abs(fit.points[y].test_value);
    });
    std::set<size_t> keep(order.begin(), order.begin() + std::min(kLargest, order.size()));
    for (size_t i = 0; i < fit.points.size(); ++i) {
      if (fit.points[i].blunder) keep.insert(i);
    }
    rows.assign(keep.begin(), keep.end());
    section.Paragraph(fmt::format(
        "{} points: the table shows the {} with the largest |test value| and every point set "
        "aside; deviations.csv has them all.",
        fit.points.size(), std::min(kLargest, fit.points.size())));
  }
  const std::string s = u.symbol();
  const int d = u.Decimals();
  Table t{"",
          {"point", "r (m)", "deviation (" + s + ")", "σ (" + s + ")", "test value", "set aside"}};
  for (size_t i : rows) {
    const auto& p = fit.points[i];
    t.rows.push_back({p.id, Fixed(p.deviation.radius_m, 3), Fixed(u.L(p.deviation.normal_m), d),
                      Fixed(u.L(a.refocused.sigma_m[i]), d), Fixed(p.test_value, 2),
                      p.blunder ? "yes" : ""});
  }
  section.Add(t);
  section.Paragraph(
      "Deviation: along the normal from the best-fit paraboloid, positive towards the focus. σ: "
      "the measurement's standard error along the normal, from the point's covariance (the fit's "
      "σ0 for points without one). Test value: the best fit's studentised residual.");
  return section;
}

void CheckSizes(const SurfaceReportInput& in) {
  const size_t n = in.points.size();
  if (in.analysis.best_fit.points.size() != n || in.analysis.refocused.sigma_m.size() != n ||
      in.analysis.refocused.deviations.size() != n ||
      in.analysis.best_fit_axes.deviations.size() != n) {
    throw InvalidArgumentError("surface analysis", fmt::format("one result per point ({})", n),
                               fmt::format("{}", in.analysis.best_fit.points.size()));
  }
}

}  // namespace

std::string SurfaceDeviationsCsv(const MeasuredPoints& points,
                                 const surface::SurfaceAnalysis& analysis,
                                 bool on_construction_axes, LengthUnit unit) {
  const bool construction = on_construction_axes && analysis.construction_axes.has_value();
  const surface::AxesDeviations& axes =
      construction ? *analysis.construction_axes : analysis.best_fit_axes;
  const size_t n = points.size();
  if (analysis.best_fit.points.size() != n || axes.deviations.size() != n ||
      analysis.refocused.sigma_m.size() != n) {
    throw InvalidArgumentError("surface analysis", fmt::format("one result per point ({})", n),
                               fmt::format("{}", analysis.best_fit.points.size()));
  }
  const std::string u = LengthUnitSymbol(unit);
  const double per_metre = 1.0 / MetresPer(unit);
  io::TableWriter csv(
      {"id", "x_" + u, "y_" + u, "r_" + u, "design_axial_" + u, "refocused_normal_" + u,
       "sigma_" + u, "test", "set_aside"},
      ',',
      {fmt::format("rtcal {} surface deviations, lengths in {}", VersionString(), u),
       fmt::format("x, y: in the aperture plane of the {} axes (right-handed; z along the axis "
                   "towards the focus, origin on the axis at the vertex); r: distance from that "
                   "axis",
                   construction ? "construction (A)" : "best-fit (B)"),
       "design_axial: axial deviation from the design paraboloid on those axes; "
       "refocused_normal: normal deviation from the best-fit paraboloid; both positive towards "
       "the focus",
       "sigma: standard error of refocused_normal; test: the best fit's studentised residual; "
       "set_aside: by its data snooping"});
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dish = axes.design.ToDish(points[i].position_m);
    const auto& p = analysis.best_fit.points[i];
    auto length = [&](double metres) { return io::TableCell::Digits(metres * per_metre, 9); };
    csv.Row({points[i].id, length(dish.x()), length(dish.y()),
             length(std::hypot(dish.x(), dish.y())), length(axes.deviations[i].axial_m),
             length(p.deviation.normal_m), length(analysis.refocused.sigma_m[i]),
             fmt::format("{:.4f}", p.test_value), p.blunder ? "true" : "false"});
  }
  return csv.text();
}

SurfaceReport MakeSurfaceReport(const SurfaceReportInput& in) {
  CheckSizes(in);
  const Units u{in.unit};
  SurfaceReport out;
  const surface::SurfaceErrorMap design =
      surface::ComputeSurfaceErrorMap(in.name, in.points, in.analysis, in.error_map_interval_m,
                                      in.error_map_on_construction_axes, in.unit);
  const surface::SurfaceErrorMap refocused = surface::ComputeRefocusedErrorMap(
      in.name, in.points, in.analysis, in.error_map_interval_m, in.unit);
  out.files.push_back({"deviations.csv", SurfaceDeviationsCsv(in.points, in.analysis,
                                                              design.construction_axes, in.unit)});
  const std::vector<OutputFile> design_files = ErrorMapPictureFiles(design.map, "error-map");
  const std::vector<OutputFile> refocused_files =
      ErrorMapPictureFiles(refocused.map, "error-map-refocused");
  out.files.insert(out.files.end(), design_files.begin(), design_files.end());
  out.files.insert(out.files.end(), refocused_files.begin(), refocused_files.end());

  Section top{"Reflector surface", 2, {}};
  top.Paragraph(fmt::format(
      "{} points analysed. Lengths in {} unless a column says otherwise. Deviations are positive "
      "towards the focus (the surface stands in front of the reference surface).",
      in.points.size(), u.symbol()));
  if (in.show_warnings) {
    for (const std::string& w : in.analysis.warnings) top.Warning(w);
  }
  out.sections.push_back(top);
  out.sections.push_back(FocalLengthSection(in));
  if (auto s = FeedSection(in, u)) out.sections.push_back(*s);
  out.sections.push_back(RmsSection(in, u));
  if (auto s = RuzeSection(in, u)) out.sections.push_back(*s);
  if (auto s = BlunderSection(in, u)) out.sections.push_back(*s);

  Section maps{"Error maps", 3, {}};

  maps.Add(std::vector<Figure>{
      Figure{"error-map.svg", "error-map",
             fmt::format("Axial deviation from the design surface on the {} axes, positive "
                         "(red) towards the focus (error-map.svg, .png).",
                         design.construction_axes ? "construction" : "best-fit"),
             design_files.front().content},  // front(): the SVG, before the PNG
      Figure{"error-map-refocused.svg", "error-map-refocused",
             "Refocused: normal deviation from the best-fit paraboloid, positive (red) towards the "
             "focus (error-map-refocused.svg, .png).",
             refocused_files.front().content}});
  out.sections.push_back(maps);
  out.sections.push_back(PointSection(in, u));
  if (const auto& panels = in.analysis.panels) {
    for (OutputFile& file : PanelFiles(*panels, in.name)) out.files.push_back(std::move(file));
    out.sections.push_back(detail::PanelSection(*panels, in.name));
  }
  return out;
}

std::vector<std::filesystem::path> WriteSurfaceResults(
    const std::filesystem::path& directory, const io::SurfaceJob& job, const MeasuredPoints& points,
    const surface::SurfaceAnalysis& analysis, const std::optional<io::PaperModeResult>& paper) {
  const SurfaceReport surface =
      MakeSurfaceReport({job.name, points, analysis, job.analysis, job.error_map_interval_m,
                         job.error_map_on_construction_axes, job.output_unit});
  Document document{job.name.empty() ? std::string("Surface analysis") : job.name, {}};
  Section& summary = document.Add("Summary");
  summary.Paragraph(fmt::format(
      "Surface job `{}`, written by rtcal {}: {} points from `{}`{}. Design focal length {} m.",
      job.path.filename().string(), VersionString(), points.size(),
      job.points_file.filename().string(),
      job.points_options.scale_denominator != 1
          ? fmt::format(" (model scale 1:{:g})", job.points_options.scale_denominator)
          : std::string(),
      Fixed(job.analysis.design_focal_length_m, 4)));
  for (const Section& s : surface.sections) document.sections.push_back(s);
  if (analysis.quadric) {
    const auto& c = analysis.quadric->classification;
    std::string consistent;
    for (auto type : c.consistent_types) {
      consistent += (consistent.empty() ? "" : ", ") + std::string(surface::QuadricTypeName(type));
    }
    Section& q = document.Add("General quadric", 3);
    q.Paragraph(fmt::format(
        "The general quadric fit classifies the surface as **{}**{}.",
        surface::QuadricTypeName(c.type),
        c.Ambiguous() ? " (the shape cannot rule out: " + consistent + ")" : std::string()));
  }
  std::vector<OutputFile> files{
      {"surface.json", io::SurfaceResultsJson(job, points, analysis, paper)}};
  for (const OutputFile& f : surface.files) files.push_back(f);
  files.push_back({"report.md", document.Markdown()});
  files.push_back({"report.html", document.Html()});
  return WriteFiles(directory, files);
}

}  // namespace rtcal::report
