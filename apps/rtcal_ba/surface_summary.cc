#include "surface_summary.h"

#include <fmt/format.h>

namespace rtcal::app {

std::string ShowLength(double metres, LengthUnit unit, int decimals) {
  return fmt::format("{:.{}f} {}", metres / MetresPer(unit), decimals, LengthUnitSymbol(unit));
}

void PrintSurfaceFigures(const surface::SurfaceAnalysis& analysis, LengthUnit unit) {
  auto figures = [&](const char* name, const surface::AxesDeviations& d) {
    fmt::print("  {:<24}RMS axial {}, normal {}, half-path {}; D/RMS {:.0f}\n", name,
               ShowLength(d.figures.rms_axial_m, unit), ShowLength(d.figures.rms_normal_m, unit),
               ShowLength(d.figures.rms_half_path_m, unit), d.figures.diameter_over_rms);
  };
  figures("design, best-fit axes", analysis.best_fit_axes);
  if (analysis.construction_axes) figures("design, construction", *analysis.construction_axes);
  for (const auto& r : analysis.ruze) {
    fmt::print("  Ruze at {:>6.2f} GHz       gain loss {:.2f} dB\n", r.frequency_hz / 1e9,
               r.loss_db);
  }
}

}  // namespace rtcal::app
