#include <string>

#include <fmt/format.h>

#include "commands.h"

namespace rtcal::app {

namespace {

// The input as the first argument `name`, then `-o,--output` and `-f,--force`.
void AddInputAndOutput(CLI::App* command, JobArguments& args, const std::string& name,
                       const std::string& input_help, const std::string& output_help) {
  AddInputFile(command, name, args.input, input_help);
  command->add_option("-o,--output", args.output, output_help);
  AddForceFlag(command, args.force);
}

}  // namespace

void AddScenarioArguments(CLI::App* command, JobArguments& args, const std::string& description) {
  AddInputAndOutput(command, args, "scenario", description,
                    "output directory (default: the scenario's path without .yaml)");
}

void AddJobArguments(CLI::App* command, JobArguments& args, const std::string& name,
                     const std::string& input_help, const std::string& output_help) {
  AddInputAndOutput(command, args, name, input_help, output_help);
  command->add_flag("-q,--quiet", args.quiet, "no progress on stderr");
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

void PrintSurfaceSummary(const surface::SurfaceAnalysis& analysis,
                         const surface::SurfaceAnalysisOptions& options, LengthUnit unit) {
  const surface::ParaboloidFit& fit = analysis.best_fit;
  const double f = fit.paraboloid.focal_length_m;
  const double sf = fit.standard_errors[surface::kFocalLength];
  fmt::print("  best-fit focal length   {:.4f} m ± {:.4f} m  ({:.3f} ft ± {:.3f} ft)\n", f, sf,
             f / kFoot, sf / kFoot);
  auto verdict = [](const surface::FocalLengthComparison& c) {
    return fmt::format("{:+.4f} m ± {:.4f} m, {:.2f} sigma: {}", c.difference_m, c.sigma_m,
                       c.test_value, c.consistent ? "consistent" : "differs");
  };
  fmt::print("    against the design    {:.4f} m: {}\n",
             analysis.best_fit_axes.design.focal_length_m,
             verdict(analysis.focal_length_vs_design));
  if (const auto& published = options.published_focal_length;
      published && analysis.focal_length_vs_published) {
    fmt::print("    against published     {:.4f} m{}{}: {}\n", published->focal_length_m,
               published->sigma_m > 0 ? fmt::format(" ± {:.4f} m", published->sigma_m) : "",
               published->source.empty() ? "" : " (" + published->source + ")",
               verdict(*analysis.focal_length_vs_published));
  }
  fmt::print(
      "  best-fit sigma0         {} ({} points, redundancy {})\n",
      fit.weighted_by_point_covariances
          ? fmt::format("{:.3f} (variance factor of the points' covariances)", fit.sigma0)
          : fmt::format("{} (RMS normal residual, unit weights)", ShowLength(fit.sigma0, unit, 2)),
      fit.observations, fit.redundancy);
  fmt::print("  set aside by the fit    {}\n",
             fit.blunders.empty() ? "none" : fmt::format("{}", fmt::join(fit.blunders, " ")));
  if (const auto& feed = analysis.feed) {
    const Eigen::Vector3d move = feed->focus_shift.value / MetresPer(unit);
    const Eigen::Vector3d sigma = feed->focus_shift.Sigmas() / MetresPer(unit);
    fmt::print("  feed move (design axes) ({:.1f}, {:.1f}, {:.1f}) ± ({:.1f}, {:.1f}, {:.1f}) {}\n",
               move.x(), move.y(), move.z(), sigma.x(), sigma.y(), sigma.z(),
               LengthUnitSymbol(unit));
    const Eigen::Vector2d tilt = feed->axis_tilt.value / kArcSecond;
    const Eigen::Vector2d tilt_sigma = feed->axis_tilt.Sigmas() / kArcSecond;
    fmt::print("  axis tilt (+x, +y)      ({:.0f}, {:.0f}) ± ({:.0f}, {:.0f}) arcsec\n", tilt.x(),
               tilt.y(), tilt_sigma.x(), tilt_sigma.y());
  }
  auto figures = [&](const char* name, const surface::SurfaceFigures& g) {
    fmt::print("  {:<24}RMS axial {}, normal {}, half-path {}; D/RMS {:.0f}\n", name,
               ShowLength(g.rms_axial_m, unit), ShowLength(g.rms_normal_m, unit),
               ShowLength(g.rms_half_path_m, unit), g.diameter_over_rms);
  };
  figures("refocused (best fit)", analysis.refocused.figures);
  if (analysis.construction_axes) figures("design, axes A", analysis.construction_axes->figures);
  figures("design, axes B", analysis.best_fit_axes.figures);
  for (const auto& r : analysis.ruze) {
    if (r.valid) {
      fmt::print(
          "  Ruze at {:>6.2f} GHz       gain {:.3f} (loss {:.2f} dB), aperture efficiency {:.3f}\n",
          r.frequency_hz / 1e9, r.gain_factor, r.loss_db, r.aperture_efficiency);
    } else {
      fmt::print("  Ruze at {:>6.2f} GHz       not valid: half-path RMS {} > lambda/4pi = {}\n",
                 r.frequency_hz / 1e9, ShowLength(r.rms_half_path_m, unit),
                 ShowLength(r.wavelength_m / (4 * kPi), unit));
    }
  }
}

}  // namespace rtcal::app
