#include <fmt/format.h>

#include "commands.h"

namespace rtcal::app {

void AddInputFile(CLI::App* command, const std::string& name, std::string& path,
                  const std::string& description) {
  // No existence check here: a missing file is bad input (exit 3), which its reader reports
  // naming the file, not a usage error.
  command->add_option(name, path, description)->required();
}

void AddScenarioArguments(CLI::App* command, std::string& scenario, std::string& output,
                          bool& force, const std::string& description) {
  AddInputFile(command, "scenario", scenario, description);
  command->add_option("-o,--output", output,
                      "output directory (default: the scenario's path without .yaml)");
  AddForceFlag(command, force);
}

std::filesystem::path SimulationOutput(const std::string& output, const std::string& scenario) {
  if (!output.empty()) return output;
  const std::filesystem::path path(scenario);
  if (!path.has_extension()) return path.string() + "-output";
  return std::filesystem::path(path).replace_extension();
}

void AddForceFlag(CLI::App* command, bool& force) {
  command->add_flag("-f,--force", force, "replace an existing output directory");
}

std::vector<std::filesystem::path> WriteOutput(
    const std::filesystem::path& directory, const OutputPolicy& policy,
    const std::function<std::vector<std::filesystem::path>(const std::filesystem::path&)>& write) {
  std::vector<std::filesystem::path> written;
  WriteOutputDirectory(directory, policy, [&](const std::filesystem::path& temporary) {
    for (const std::filesystem::path& file : write(temporary)) {
      written.push_back(directory / file.lexically_relative(temporary));
    }
  });
  return written;
}

std::string ShowLength(double metres, LengthUnit unit, int decimals) {
  return fmt::format("{:.{}f} {}", metres / MetresPer(unit), decimals, LengthUnitSymbol(unit));
}

void PrintBestFitFocalLength(const surface::ParaboloidFit& fit, double design_focal_length_m) {
  fmt::print(
      "  best-fit focal length   {:.4f} m ± {:.4f} m  ({:.3f} ft ± {:.3f} ft), design {:.4f} m\n",
      fit.paraboloid.focal_length_m, fit.standard_errors[surface::kFocalLength],
      fit.paraboloid.focal_length_m / kFoot, fit.standard_errors[surface::kFocalLength] / kFoot,
      design_focal_length_m);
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
