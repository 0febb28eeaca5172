#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::sim {

void WriteSimulatedProject(const SimulatedProject& simulated,
                           const std::filesystem::path& output_directory) {
  std::error_code error;
  // Absolute, so that io::WriteProject states every file relative to the project file
  // ("left.csv", "../cameras/wild-p30.yaml") whatever the working directory.
  const std::filesystem::path directory = std::filesystem::absolute(output_directory, error);
  if (error) {
    throw InputError(fmt::format("cannot resolve the output directory: {}", error.message()),
                     {output_directory.string(), 0, 0, ""});
  }
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError(fmt::format("cannot create the output directory: {}", error.message()),
                     {output_directory.string(), 0, 0, ""});
  }
  // Measurement and control paths stay relative: io::WriteProject takes them relative to the
  // project file. A camera's calibration path was resolved against the scenario as the caller
  // named it (possibly relative to the working directory); made absolute, io::WriteProject can
  // state it relative to the project file.
  io::Project project = simulated.project;
  const std::filesystem::path project_file = directory / "project.yaml";
  project.path = project_file;
  for (io::ProjectCamera& camera : project.cameras) {
    camera.calibration_path = std::filesystem::absolute(camera.calibration_path);
  }
  io::WriteProject(project, project_file);
  WriteFileAtomically(directory / "truth.json", TruthJson(simulated.truth));
}

}  // namespace rtcal::sim
