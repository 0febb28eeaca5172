#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/output_directory.h"
#include "rtcal/core/units.h"
#include "rtcal/io/colmap_project.h"
#include "rtcal/io/colmap_text.h"

#include "commands.h"

namespace rtcal::app {
namespace {

struct ImportArguments : JobArguments {  // the input: the model's folder
  double pixel_pitch_um = 1.0;
  double sigma_px = 1.0;
  std::vector<std::string> self_calibration;
};

int RunImportColmap(const ImportArguments& args) {
  const std::filesystem::path model_directory(args.input);
  // The folder's own name, whichever way it is given ("sparse/0/", ".", "..").
  std::filesystem::path named = std::filesystem::absolute(model_directory).lexically_normal();
  if (named.filename().empty()) named = named.parent_path();
  const std::filesystem::path output =
      args.output.empty() ? named.parent_path() / (named.filename().string() + "-rtcal")
                          : std::filesystem::path(args.output);
  const OutputPolicy policy{args.force,
                            {model_directory / "cameras.txt", model_directory / "images.txt",
                             model_directory / "points3D.txt"}};
  CheckOutputDirectory(output, policy);
  io::ColmapImportOptions options;
  options.pixel_pitch_m = args.pixel_pitch_um * kMicrometre;
  options.sigma_px = args.sigma_px;
  for (const std::string& name : args.self_calibration) {
    options.self_calibration.push_back(camera::ParseCameraParameter(name, "--self-calibration"));
  }
  const io::ColmapModel model = io::ReadColmapModel(model_directory);
  const io::ColmapImport imported = io::ProjectFromColmap(model, model_directory, options);
  const auto written = WriteOutput(output, policy, [&](const std::filesystem::path& temporary) {
    return io::WriteImportedProject(imported, temporary);
  });
  fmt::print("COLMAP model {}\n", model_directory.string());
  fmt::print("  cameras                 {} ({} used)\n", model.cameras.size(),
             imported.project.cameras.size());
  fmt::print("  images                  {} ({} without observations left out)\n",
             model.images.size(), imported.images_dropped);
  fmt::print("  points                  {} ({} seen in fewer than two images left out)\n",
             imported.points, imported.points_dropped);
  fmt::print("  image points            {} ({} of no 3-D point, {} of points left out)\n",
             imported.observations, imported.observations_unmatched, imported.observations_dropped);
  fmt::print(
      "  pixel pitch             {} um (sets c in mm only), sigma {} px, datum free network\n",
      args.pixel_pitch_um, args.sigma_px);
  fmt::print("  wrote {} files into {}; run it with: rtcal_ba {}\n", written.size(),
             output.string(), (output / "project.yaml").string());
  return kExitSuccess;
}

}  // namespace

void AddImportCommands(CLI::App& app, std::function<int()>& run) {
  CLI::App* import = app.add_subcommand("import", "Import another program's model as a project");
  import->require_subcommand(1);
  auto args = std::make_shared<ImportArguments>();
  CLI::App* colmap = import->add_subcommand(
      "colmap", "A COLMAP text model (cameras.txt, images.txt, points3D.txt) as an rtcal project");
  colmap->add_option("model", args->input, "the folder holding the model's three text files")
      ->required();
  colmap->add_option("-o,--output", args->output,
                     "the project's directory (default: the model folder's name + '-rtcal')");
  colmap
      ->add_option("--pixel-pitch-um", args->pixel_pitch_um,
                   "the sensor's pixel pitch in micrometres (COLMAP records none; default 1)")
      ->check(CLI::PositiveNumber);
  colmap
      ->add_option("--sigma-px", args->sigma_px,
                   "standard error of each image coordinate in pixels (default 1)")
      ->check(CLI::PositiveNumber);
  colmap
      ->add_option("--self-calibration", args->self_calibration,
                   "camera parameters every camera estimates (c,x0,y0,K1,…; default none)")
      ->delimiter(',');
  AddForceFlag(colmap, args->force);
  colmap->callback([args, &run] { run = [args] { return RunImportColmap(*args); }; });
}

}  // namespace rtcal::app
