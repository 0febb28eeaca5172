#include <system_error>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::sim {

void WriteSimulatedProject(const SimulatedProject& simulated,
                           const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError(fmt::format("cannot create the output directory: {}", error.message()),
                     {directory.string(), 0, 0, ""});
  }
  // The simulator states the measurement files relative to where the project will live; here
  // that place is known.
  io::Project project = simulated.project;
  const std::filesystem::path project_file = directory / "project.yaml";
  project.path = project_file;
  auto place = [&](std::filesystem::path& path) {
    if (!path.empty() && path.is_relative()) path = directory / path;
  };
  for (io::ProjectImage& image : project.images) {
    place(image.measurements_path);
    place(image.fiducials_path);
  }
  place(project.control_path);
  place(project.output_directory);
  io::WriteProject(project, project_file);
  WriteFileAtomically(directory / "truth.json", TruthJson(simulated.truth));
}

}  // namespace rtcal::sim
