#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "rtcal/core/units.h"
#include "rtcal/io/elevation_series_file.h"
#include "rtcal/pipeline/run_elevation_series.h"
#include "rtcal/report/elevation_report.h"
#include "rtcal/surface/elevation_series.h"

#include "commands.h"

namespace rtcal::app {
namespace {

int RunElevation(const JobArguments& args) {
  const io::ElevationSeriesFile file = io::ReadElevationSeriesFile(args.input);
  const std::filesystem::path directory =
      args.output.empty() ? file.output_directory : std::filesystem::path(args.output);
  const OutputPolicy policy{args.force, io::ElevationSeriesInputFiles(file)};
  CheckOutputDirectory(directory, policy);  // before the work, not after it
  const Reporter reporter = StderrReporter(args.quiet);

  fmt::print("{}: {} surveys\n", file.name, file.surveys.size());
  const auto done = [&](std::size_t i, const surface::ElevationSurvey& survey) {
    const auto& fit = survey.analysis.best_fit;
    fmt::print("  [{}/{}] {} at {:g}°: f {:.3f} ± {:.3f} mm, {} points, {} blunders\n", i + 1,
               file.surveys.size(), survey.id, survey.elevation_rad / kDegree,
               1e3 * fit.paraboloid.focal_length_m,
               1e3 * fit.standard_errors[surface::kFocalLength], fit.observations,
               fit.blunders.size());
    std::fflush(stdout);
  };
  const pipeline::ElevationSeriesRun run = pipeline::RunElevationSeries(file, reporter, done);
  const surface::ElevationSeries& series = run.series;
  const auto written = WriteOutput(directory, policy, [&](const std::filesystem::path& temporary) {
    return report::WriteElevationReport(file, series, temporary);
  });

  const surface::ElevationFamily& family = series.family;
  fmt::print("  {} model, rigging elevation {:g}°, reference axes of {}\n",
             surface::ElevationModelName(family.model), series.rigging_elevation_rad / kDegree,
             series.reference_id);
  fmt::print("  {:<10} {:>7} {:>18} {:>18} {:>18} {:>14}\n", "survey", "elev °", "f (mm)",
             "vertex y (mm)", "vertex z (mm)", "RMS (mm)");
  for (const surface::SurveyResult& r : series.surveys) {
    const auto& p = r.parameters;
    fmt::print(
        "  {:<10} {:>7.2f} {:>9.3f} ± {:<6.3f} {:>9.3f} ± {:<6.3f} {:>9.3f} ± {:<6.3f} "
        "{:>7.4f} ± {:.4f}\n",
        r.id, r.elevation_rad / kDegree, 1e3 * p.values[surface::kFocalLength],
        1e3 * p.StandardError(surface::kFocalLength), 1e3 * p.values[surface::kVertexY],
        1e3 * p.StandardError(surface::kVertexY), 1e3 * p.values[surface::kVertexZ],
        1e3 * p.StandardError(surface::kVertexZ), 1e3 * r.refocused_rms.rms_m,
        1e3 * r.refocused_rms.sigma_m);
  }
  const int m = surface::CoefficientsOf(family.model);
  for (int k : {surface::kFocalLength, surface::kVertexZ, surface::kVertexY}) {
    if (!family.fitted[k]) continue;
    std::string line =
        fmt::format("  {:<13} p_r {:.3f} ± {:.3f} mm", surface::ParaboloidParameterName(k),
                    1e3 * family.coefficients(k, 0), 1e3 * family.StandardError(k, 0));
    for (int j = 1; j < m; ++j) {  // a, then b
      line += fmt::format(", {} {:+.3f} ± {:.3f} mm", "ab"[j - 1], 1e3 * family.coefficients(k, j),
                          1e3 * family.StandardError(k, j));
    }
    fmt::print("{}\n", line);
  }
  fmt::print("  family fit  chi2 {:.2f} on {} degrees of freedom, sigma0 {}\n", family.chi_square,
             family.redundancy,
             family.redundancy > 0 ? fmt::format("{:.3f}", family.sigma0) : "undetermined");
  for (const std::string& warning : series.warnings) fmt::print("  warning: {}\n", warning);
  for (const auto& path : written) fmt::print("  wrote {}\n", path.string());
  return kExitSuccess;
}

}  // namespace

void AddElevationCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<JobArguments>();
  CLI::App* command = app.add_subcommand(
      "elevation", "Elevation series: the best-fit paraboloid of surveys at several elevations");
  AddJobArguments(command, *args, "series",
                  "elevation series file (schema: rtcal/io/elevation_series_file.h)",
                  "report directory (default: the series' output.directory)");
  command->callback([args, &run] { run = [args] { return RunElevation(*args); }; });
}

}  // namespace rtcal::app
