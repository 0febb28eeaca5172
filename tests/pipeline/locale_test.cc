// Numbers parse and print the same under a comma-decimal locale. A program that links rtcal
// (range-instrumentation software, a GUI) may set the C and C++ global locales to the user's,
// where "0,5" is one half; every file rtcal reads and writes must still mean "0.5". The bundled
// calibration project (read, run, reported, written back), the 1959 surface job and the ohio40
// simulation run under the classic locale and under de_DE.UTF-8, and every output is compared
// byte for byte.

#include <clocale>
#include <filesystem>
#include <fstream>
#include <locale>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/core/progress.h"
#include "rtcal/io/points_file.h"
#include "rtcal/io/project.h"
#include "rtcal/io/surface_job.h"
#include "rtcal/io/surface_results.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/project_report.h"
#include "rtcal/report/surface_report.h"
#include "rtcal/sim/scenario.h"
#include "rtcal/sim/simulate.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCommaLocale = "de_DE.UTF-8";

/// Every file under `dir`, by relative path, without the lines that state timings (results.json's
/// "…seconds", the report's "solve / covariance time (s)"), which differ between any two runs.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::string text;
    for (std::string line; std::getline(in, line);) {
      if (line.find("seconds") != std::string::npos || line.find("time (s)") != std::string::npos) {
        continue;
      }
      text += line + "\n";
    }
    files[entry.path().lexically_relative(dir).string()] = text;
  }
  return files;
}

/// Reads, runs and reports the bundled project into `dir`, and writes the project back there.
std::map<std::string, std::string> RunEverything(const fs::path& dir) {
  fs::remove_all(dir);
  const io::Project project =
      io::ReadProject(fs::path(RTCAL_SOURCE_DIR) / "calib" / "ohio40" / "project.yaml");
  const pipeline::ProjectRun run = pipeline::RunProject(project, Reporter());
  report::WriteProjectReport(project, run, dir / "report");
  io::WriteProject(project, dir / "project" / "project.yaml");

  // The 1959 surface job, as `rtcal_ba surface` runs it.
  io::SurfaceJob job = io::ReadSurfaceJob(fs::path(RTCAL_SOURCE_DIR) / "calib" / "projects" /
                                          "ohio-state-1959" / "surface.yaml");
  const io::PointsTable table = io::ReadPointsTable(job.points_file, job.points_options);
  const MeasuredPoints points = io::ToRightHandedMetres(table);
  if (job.given_vertex_in_file) {
    job.analysis.construction_axes.given.vertex_m =
        io::ToRightHandedMetres(*job.given_vertex_in_file, table.unit, job.points_options);
  }
  const surface::SurfaceAnalysis analysis = surface::AnalyseSurface(points, job.analysis, {});
  std::optional<io::PaperModeResult> paper;
  if (job.paper_mode) paper = io::RunPaperMode(table);
  report::WriteSurfaceResults(dir / "surface", job, points, analysis, paper);

  // The simulator, from its scenario.
  sim::WriteSimulatedProject(
      sim::SimulateProject(sim::ReadScenario(fs::path(RTCAL_SOURCE_DIR) / "calib" / "ohio40.yaml")),
      dir / "sim");
  return Files(dir);
}

/// Sets the C and C++ global locales for its lifetime, as a host program would.
class GlobalLocale {
 public:
  explicit GlobalLocale(const char* name)
      : saved_cpp_(std::locale::global(std::locale(name))),
        saved_c_(std::setlocale(LC_ALL, nullptr)) {
    std::setlocale(LC_ALL, name);
  }
  ~GlobalLocale() {
    std::setlocale(LC_ALL, saved_c_.c_str());
    std::locale::global(saved_cpp_);
  }

 private:
  std::locale saved_cpp_;
  std::string saved_c_;
};

TEST(CommaDecimalLocale, EveryFileReadsAndWritesAsUnderTheClassicLocale) {
  try {
    std::locale probe(kCommaLocale);
  } catch (const std::runtime_error&) {
    FAIL() << kCommaLocale << " is not installed: run cmake/setup-debian.sh (it generates it)";
  }
  const fs::path dir = fs::temp_directory_path() / ("rtcal_locale_" + std::to_string(::getpid()));
  const auto classic = RunEverything(dir);
  std::map<std::string, std::string> comma;
  {
    const GlobalLocale german(kCommaLocale);
    // The locale is in force: the C library and C++ streams now write a decimal comma.
    std::ostringstream stream;
    stream << 0.5;
    ASSERT_EQ(stream.str(), "0,5");
    comma = RunEverything(dir);
  }
  fs::remove_all(dir);
  ASSERT_GE(classic.size(), 8u);
  ASSERT_EQ(classic.size(), comma.size());
  for (const auto& [name, text] : classic) {
    EXPECT_EQ(comma.at(name), text) << name << " differs under " << kCommaLocale;
  }
}

}  // namespace
}  // namespace rtcal
