// The "Panels and adjusters" section of the surface reports (surface/panels.h).

#include "panel_section.h"

#include <fmt/format.h>

#include "rtcal/report/panel_files.h"

namespace rtcal::report::detail {
namespace {

constexpr double kMm = 1e3;
// Beyond this many adjusters the table stays in panel-corrections.csv alone.
constexpr std::size_t kMaxAdjusterRows = 60;

std::string MmWithSigma(double value_m, double sigma_m) {
  return fmt::format("{:+.3f} ± {:.3f}", value_m * kMm, sigma_m * kMm);
}

std::string Gain(bool valid, double factor) {
  return valid ? fmt::format("{:.4f}", factor) : std::string("— (ε > λ/4π)");
}

}  // namespace

Section PanelSection(const surface::PanelAnalysis& a, const std::string& title) {
  Section section{"Panels and adjusters", 3, {}};
  int determined = 0;
  for (const auto& fit : a.panels) determined += fit.determined;
  section.Paragraph(fmt::format(
      "{} panels{}, {} determined, fitted to the normal deviations from the **{}** paraboloid "
      "by piston and two tilts{} per panel; weights: {}. Corrections are along the reference's "
      "normal at each panel's centre, **positive towards the focus**, in mm; turns for a thread "
      "pitch of {:.3f} mm. Positions are in the dish frame of the layout axes (x the data "
      "frame's x projected onto the aperture plane).",
      a.panels.size(), a.layout_source.empty() ? "" : fmt::format(" (`{}`)", a.layout_source),
      determined, a.reference_kind == surface::PanelReference::kBestFit ? "best-fit" : "design",
      a.bending ? " and a bending term" : "",
      a.weighted_by_covariances
          ? "the points' covariances (σ0 a priori)"
          : fmt::format("unit, σ0 = {:.3f} mm pooled over the panels ({} redundancy)",
                        a.pooled_sigma0 * kMm, a.pooled_redundancy),
      a.thread_pitch_m * kMm));

  Table rms{"Panel points: RMS before and after the adjustment (mm)",
            {"", "points", "RMS normal", "RMS half path"},
            {Align::kLeft, Align::kRight, Align::kRight, Align::kRight}};
  const auto row = [&](const char* name, const surface::PanelFigures& f) {
    rms.rows.push_back(
        {name, fmt::format("{}", f.points),
         fmt::format("{:.4f} ± {:.4f}", f.rms_normal_m * kMm, f.sigma_rms_normal_m * kMm),
         fmt::format("{:.4f} ± {:.4f}", f.rms_half_path_m * kMm, f.sigma_rms_half_path_m * kMm)});
  };
  row("before (deviations from the reference)", a.before);
  row("residuals about the fitted panel motions", a.residual);
  row("predicted for a re-measurement after the adjustment", a.predicted);
  section.Add(rms);
  if (!a.ruze.empty()) {
    Table ruze{"Ruze gain factor G/G₀ before and after the adjustment",
               {"frequency (GHz)", "before", "after", "loss before (dB)", "loss after (dB)"},
               {Align::kRight, Align::kRight, Align::kRight, Align::kRight, Align::kRight}};
    for (const auto& r : a.ruze) {
      ruze.rows.push_back(
          {fmt::format("{:g}", r.frequency_hz / 1e9), Gain(r.valid_before, r.gain_factor_before),
           Gain(r.valid_after, r.gain_factor_after), fmt::format("{:.3f}", r.loss_db_before),
           fmt::format("{:.3f}", r.loss_db_after)});
    }
    section.Add(ruze);
  }

  Table fits{
      "Panel fits (panel-fits.csv): piston mm, tilts mm/m",
      {"panel", "points", "piston", "tilt x", "tilt y", "RMS residual (mm)"},
      {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight, Align::kRight}};
  for (const auto& fit : a.panels) {
    if (!fit.determined) {
      fits.rows.push_back({fit.panel_id, fmt::format("{}", fit.points),
                           "undetermined: " + fit.undetermined_reason, "", "", ""});
      continue;
    }
    fits.rows.push_back({fit.panel_id, fmt::format("{}", fit.points),
                         MmWithSigma(fit.parameters(0), fit.standard_errors[0]),
                         MmWithSigma(fit.parameters(1), fit.standard_errors[1]),
                         MmWithSigma(fit.parameters(2), fit.standard_errors[2]),
                         fmt::format("{:.3f}", fit.rms_residual_m * kMm)});
  }
  section.Add(fits);

  std::size_t adjusters = 0;
  for (const auto& fit : a.panels) adjusters += fit.adjusters.size();
  if (adjusters <= kMaxAdjusterRows) {
    Table settings{"Adjuster settings (panel-corrections.csv)",
                   {"panel", "adjuster", "correction (mm)", "turns"},
                   {Align::kLeft, Align::kLeft, Align::kRight, Align::kRight}};
    for (const auto& fit : a.panels) {
      for (const auto& s : fit.adjusters) {
        settings.rows.push_back({fit.panel_id, s.id, MmWithSigma(s.correction_m, s.sigma_m),
                                 fmt::format("{:+.2f} ± {:.2f}", s.turns, s.sigma_turns)});
      }
    }
    section.Add(settings);
  } else {
    section.Note(
        fmt::format("The settings of all {} adjusters are in `panel-corrections.csv`.", adjusters));
  }
  for (const std::string& warning : a.warnings) section.Warning(warning);
  section.Add(Figure{"panel-map.svg", "Panel map",
                     "Fitted piston per panel and adjuster corrections in mm (panel-map.svg).",
                     PanelMapSvg(a, title)});
  return section;
}

}  // namespace rtcal::report::detail
