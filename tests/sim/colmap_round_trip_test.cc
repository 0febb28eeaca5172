// An adjusted rtcal project written as a COLMAP text model, imported back as a project (with the
// control and distances COLMAP cannot carry given again, under the points' COLMAP ids) and
// adjusted again reproduces the adjustment: points, orientations, camera and their precision.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/error.h"
#include "rtcal/io/colmap_project.h"
#include "rtcal/io/colmap_text.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/sim/simulate.h"

#include "sim_test_util.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;
using camera::CollinearityModel;

// The convergent digital network, self-calibrating, adjusted.
struct Original {
  io::Project project;
  pipeline::ProjectRun run;
};

Original AdjustedFreeNetwork(const fs::path& directory) {
  sim::Scenario scenario = test::ConvergentDigitalScenario();
  scenario.blunders.fraction = 0.0;
  sim::WriteSimulatedProject(sim::SimulateProject(scenario), directory);
  io::Project project = io::ReadProject(directory / "project.yaml");
  project.surface.reset();
  project.adjustment.data_snooping.enabled = false;
  project.adjustment.num_threads = 1;
  for (io::ProjectCamera& camera : project.cameras) {
    camera.self_calibration = {CollinearityModel::kC, CollinearityModel::kX0,
                               CollinearityModel::kY0, CollinearityModel::kK1};
  }
  pipeline::ProjectRun run = pipeline::RunProject(project);
  return {std::move(project), std::move(run)};
}

double Relative(double a, double b, double scale) { return std::abs(a - b) / scale; }

TEST(ColmapRoundTrip, ReproducesTheAdjustment) {
  const fs::path directory = fs::temp_directory_path() / "rtcal_colmap_round_trip";
  fs::remove_all(directory);
  const Original original = AdjustedFreeNetwork(directory / "original");
  const adjust::AdjustmentResult& a = original.run.adjustment;
  ASSERT_TRUE(a.solver.converged) << a.solver.termination;

  // rtcal → COLMAP text files → rtcal project.
  const io::ColmapExport exported =
      io::ColmapFromAdjustment(original.project, original.run.network, a);
  io::WriteColmapModel(exported.model, directory / "sparse");
  const io::ColmapModel model = io::ReadColmapModel(directory / "sparse");
  ASSERT_EQ(model.points.size(), a.points.size());
  const camera::CameraCalibration& calibration = original.project.cameras[0].calibration;
  io::ColmapImportOptions options;
  options.pixel_pitch_m = calibration.sensor->pitch_x_m();
  options.sigma_px = original.project.images[0].sigma;
  options.self_calibration = original.project.cameras[0].self_calibration;
  io::ColmapImport imported = io::ProjectFromColmap(model, directory / "sparse", options);
  EXPECT_EQ(imported.project.adjustment.datum.kind, adjust::DatumKind::kInnerConstraints);
  // The control and the taped distance, as a user adds them to the imported project: under
  // the COLMAP ids of their points. (A free network would not do: its inner constraints hold
  // the start values' centroid, orientation and scale, and the start values depend on the
  // camera's, which COLMAP gives adjusted.)
  std::map<std::string, std::string> colmap_id;
  for (std::size_t k = 0; k < exported.point_ids.size(); ++k) {
    colmap_id[exported.point_ids[k]] = std::to_string(model.points[k].id);
  }
  imported.project.control = original.project.control;
  for (io::ProjectControlPoint& point : imported.project.control) {
    point.control.point_id = colmap_id.at(point.control.point_id);
  }
  imported.project.distances = original.project.distances;
  for (adjust::DistanceObservation& distance : imported.project.distances) {
    distance.point_a = colmap_id.at(distance.point_a);
    distance.point_b = colmap_id.at(distance.point_b);
  }
  imported.project.adjustment.datum = original.project.adjustment.datum;
  ASSERT_EQ(imported.project.adjustment.datum.kind, adjust::DatumKind::kControl);
  EXPECT_EQ(imported.points_dropped, 0);
  EXPECT_EQ(imported.observations_unmatched, 0);
  EXPECT_EQ(imported.observations, static_cast<int>(original.run.network.image_points.size()));
  io::WriteImportedProject(imported, directory / "imported");
  io::Project project = io::ReadProject(directory / "imported" / "project.yaml");
  project.adjustment.data_snooping.enabled = false;
  project.adjustment.num_threads = 1;
  const pipeline::ProjectRun again = pipeline::RunProject(project);
  const adjust::AdjustmentResult& b = again.adjustment;
  ASSERT_TRUE(b.solver.converged) << b.solver.termination;

  EXPECT_LT(Relative(a.statistics.sigma0, b.statistics.sigma0, a.statistics.sigma0), 1e-9);
  EXPECT_EQ(a.statistics.redundancy, b.statistics.redundancy);
  const double size = a.statistics.object_size_m;

  // Points: the COLMAP ids name them in the imported project.
  std::map<std::string, const adjust::AdjustedPoint*> by_id;
  for (const adjust::AdjustedPoint& p : b.points) by_id[p.id] = &p;
  ASSERT_EQ(b.points.size(), a.points.size());
  double worst_position = 0.0, worst_sigma = 0.0;
  for (std::size_t k = 0; k < exported.point_ids.size(); ++k) {
    const auto original_point =
        std::find_if(a.points.begin(), a.points.end(),
                     [&](const adjust::AdjustedPoint& p) { return p.id == exported.point_ids[k]; });
    ASSERT_NE(original_point, a.points.end());
    const adjust::AdjustedPoint* point = by_id.at(std::to_string(model.points[k].id));
    worst_position = std::max(
        worst_position, (point->point_in_world - original_point->point_in_world).norm() / size);
    const Eigen::Vector3d sa = original_point->StandardErrors();
    const Eigen::Vector3d sb = point->StandardErrors();
    for (int axis = 0; axis < 3; ++axis) {
      worst_sigma = std::max(worst_sigma, Relative(sa[axis], sb[axis], sa[axis]));
    }
  }
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_sigma, 1e-9);

  // Orientations, by image id (the COLMAP name).
  ASSERT_EQ(b.images.size(), a.images.size());
  for (const adjust::AdjustedImage& image : a.images) {
    const auto other =
        std::find_if(b.images.begin(), b.images.end(),
                     [&](const adjust::AdjustedImage& i) { return i.id == image.id; });
    ASSERT_NE(other, b.images.end()) << image.id;
    EXPECT_LT((other->centre_in_world() - image.centre_in_world()).norm() / size, 1e-9);
    EXPECT_LT(other->cam_from_world.rotation.angularDistance(image.cam_from_world.rotation), 1e-9)
        << image.id << " " << image.cam_from_world.rotation.coeffs().transpose() << " vs "
        << other->cam_from_world.rotation.coeffs().transpose();
  }

  // The camera, parameter by parameter (lengths against c, K1 against its standard error).
  ASSERT_EQ(b.cameras.size(), 1u);
  const auto& pa = a.cameras[0].model.parameters();
  const auto& pb = b.cameras[0].model.parameters();
  const double c = pa[CollinearityModel::kC];
  for (int k : {CollinearityModel::kC, CollinearityModel::kX0, CollinearityModel::kY0}) {
    EXPECT_LT(Relative(pa[k], pb[k], c), 1e-9)
        << CollinearityModel::ParameterName(static_cast<CollinearityModel::Parameter>(k));
  }
  EXPECT_LT(Relative(pa[CollinearityModel::kK1], pb[CollinearityModel::kK1],
                     a.cameras[0].StandardErrors()[3]),
            1e-6);
  fs::remove_all(directory);
}

// A plate camera is written as a pixel grid over its format; a grid past a million pixels a side
// (a fine pitch or a mistyped format) is refused, not cast into an overflowing int.
TEST(ColmapExport, APlatePixelGridPastAMillionPixelsIsRefused) {
  io::Project project = io::ReadProject(RTCAL_SOURCE_DIR "/calib/ohio40/project.yaml");
  project.surface.reset();
  project.adjustment.num_threads = 1;
  ASSERT_FALSE(project.cameras[0].calibration.sensor.has_value());
  const pipeline::ProjectRun run = pipeline::RunProject(project);
  io::ColmapExportOptions options;
  const io::ColmapExport exported =
      io::ColmapFromAdjustment(project, run.network, run.adjustment, options);
  ASSERT_FALSE(exported.model.cameras.empty());
  const Eigen::Vector2d format = project.cameras[0].calibration.format_size_m();
  EXPECT_EQ(exported.model.cameras[0].width,
            static_cast<std::uint64_t>(std::ceil(format.x() / options.plate_pixel_pitch_m)));
  options.plate_pixel_pitch_m = format.maxCoeff() / 2e6;
  EXPECT_THROW(io::ColmapFromAdjustment(project, run.network, run.adjustment, options),
               InvalidArgumentError);
  options.plate_pixel_pitch_m = 1e-15;  // 2·10¹⁴ pixels: past an int
  EXPECT_THROW(io::ColmapFromAdjustment(project, run.network, run.adjustment, options),
               InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal
