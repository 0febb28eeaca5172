#include "rtcal/report/project_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/omega_phi_kappa.h"
#include "rtcal/core/error.h"
#include "rtcal/core/output_directory.h"
#include "rtcal/core/units.h"
#include "rtcal/io/colmap_text.h"
#include "rtcal/io/text_table.h"
#include "rtcal/report/document.h"
#include "rtcal/surface/surface_analysis.h"

#include "../adjust/simulated_network.h"

namespace rtcal::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The report writes numbers as nlohmann writes doubles (round trip) in results.json and with 12
// significant digits in points.csv: the CSV tolerance is that rounding.
constexpr double kCsvRelativeTolerance = 1e-11;
constexpr double kInjectedBlunderM = 20e-6;  // 40 σ of the simulated 0.5 µm image noise

/// What the report takes: a run and the project it ran on.
struct ReportInput : pipeline::ProjectRun {
  io::Project project;
};

std::vector<fs::path> WriteProjectReport(const ReportInput& input, const fs::path& dir,
                                         const ReportOptions& options = {}) {
  return report::WriteProjectReport(input.project, input, dir, options);
}
std::string ProjectResultsJson(const ReportInput& input, const ReportOptions& options = {}) {
  return report::ProjectResultsJson(input.project, input, options);
}
std::string PointsCsv(const ReportInput& input, const ReportOptions& options = {}) {
  return report::PointsCsv(input.project, input, options);
}

/// A run filled without the pipeline: a simulated convergent network with self-calibration, one
/// blunder injected, adjusted with data snooping; the surface analysis of the adjusted points;
/// one plate-style interior orientation so that its table has something to show.
ReportInput MakeRun(bool with_surface) {
  test::NetworkSpec spec;
  spec.images = 6;
  spec.targets = 40;
  spec.self_calibration = true;
  spec.control_sigma_m = 1e-3;  // weighted, so that every point has a covariance for the fit
  spec.seed = 7;
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);

  ReportInput run;
  run.network = simulated.network;
  run.network.image_points[5].point_in_image_m.x() += kInjectedBlunderM;
  // The last control point becomes a check point.
  run.network.control.back().check_only = true;
  run.project.adjustment.data_snooping.enabled = true;
  run.project.adjustment.estimate_variance_components = true;
  run.project.adjustment.num_threads = 1;
  run.adjustment = adjust::AdjustBundle(run.network, run.project.adjustment);

  run.project.name = "Simulated 12-m reflector";
  run.project.output_unit = LengthUnit::kMillimetres;
  io::ProjectCamera camera;
  camera.id = "fullframe";
  camera.calibration.source = "simulated-fullframe.yaml";
  camera.calibration.kind = camera::CameraKind::kDigital;
  camera.calibration.model = test::SimulatedCamera();
  camera.calibration.sensor = camera::DigitalSensor(7200, 4800, 5e-6, 5e-6);
  run.project.cameras.push_back(camera);

  const std::vector<camera::Fiducial> calibrated = {{"1", {-0.017, -0.011}},
                                                    {"2", {0.017, -0.011}},
                                                    {"3", {0.017, 0.011}},
                                                    {"4", {-0.017, 0.011}}};
  std::vector<camera::FiducialObservation> measured;
  for (size_t k = 0; k < calibrated.size(); ++k) {
    const double e = (k % 2 == 0 ? 1.0 : -1.0) * 1.5e-6;
    measured.push_back({calibrated[k].id, calibrated[k].point_in_image + Eigen::Vector2d(e, -e)});
  }
  pipeline::ImageReduction reduction;
  reduction.image_id = "I0";
  reduction.frame = io::MeasurementFrame::kComparator;
  reduction.fiducial_fit = camera::InteriorOrientation::Fit(calibrated, measured);
  run.interior.push_back(reduction);
  for (size_t i = 1; i < run.network.images.size(); ++i) {
    run.interior.push_back({run.network.images[i].id, io::MeasurementFrame::kImage, std::nullopt});
  }

  if (with_surface) {
    io::ProjectSurface surface;
    surface.analysis.design_focal_length_m = 0.4 * spec.diameter_m;
    surface.analysis.construction_axes.kind = surface::ConstructionAxes::Kind::kRim;
    surface.analysis.construction_axes.rim_ids = {"C0", "C1", "C2", "C3"};
    surface.analysis.ruze_frequencies_hz = {1.4e9, 10e9};
    surface.error_map_interval_m = 0.0002;
    run.project.surface = surface;
    pipeline::SurfaceStage stage;
    for (const auto& p : run.adjustment.points) {
      stage.points.push_back({p.id, p.point_in_world, p.covariance});
    }
    stage.analysis = surface::AnalyseSurface(stage.points, surface.analysis);
    run.surface = stage;
  }
  return run;
}

const ReportInput& SimulatedRun() {
  static const ReportInput run = MakeRun(true);
  return run;
}

const ReportInput& SimulatedRunWithoutSurface() {
  static const ReportInput run = [] {
    ReportInput r = SimulatedRun();
    r.surface.reset();
    r.project.surface.reset();
    return r;
  }();
  return run;
}

/// A fresh, empty scratch directory for one test, removed again at its end (kept when the
/// environment sets RTCAL_REPORT_TEST_KEEP, to look at the files).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("rtcal_report_test_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code error;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, error);
    if (std::getenv("RTCAL_REPORT_TEST_KEEP") == nullptr) fs::remove_all(path_, error);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Relative path → content of every file under `dir`.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      out[fs::relative(entry.path(), dir).string()] = ReadFile(entry.path());
    }
  }
  return out;
}

/// Entries of `parent` whose name contains ".tmp-" or ".old-".
std::vector<std::string> Leftovers(const fs::path& parent) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos) {
      out.push_back(name);
    }
  }
  return out;
}

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream fields(line);
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

TEST(ProjectReport, TheSimulatedRunIsWhatTheTestsExpect) {
  const auto& run = SimulatedRun();
  ASSERT_FALSE(run.adjustment.points.empty());
  ASSERT_TRUE(run.adjustment.points[0].has_covariance);
  ASSERT_FALSE(run.adjustment.removed.empty()) << "the injected blunder is snooped";
  ASSERT_TRUE(run.surface.has_value());
  ASSERT_FALSE(run.adjustment.check_points.empty());
}

TEST(ProjectReport, WritesEveryFile) {
  ScratchDir scratch("every_file");
  const fs::path dir = scratch.path() / "results";
  const auto written = WriteProjectReport(SimulatedRun(), dir);
  // The simulated camera is self-calibrated: its adjusted calibration is a camera file too.
  const std::vector<std::string> expected = {"results.json",
                                             "points.csv",
                                             "images.csv",
                                             "residuals.csv",
                                             "error-map.svg",
                                             "error-map.png",
                                             "deviations.csv",
                                             "error-map-refocused.svg",
                                             "error-map-refocused.png",
                                             "residuals.svg",
                                             "report.md",
                                             "report.html",
                                             "points.ply",
                                             "cameras.ply",
                                             "points-vstars-mm.txt",
                                             "cameras/fullframe.yaml"};
  ASSERT_EQ(written.size(), expected.size());
  for (const auto& name : expected) {
    EXPECT_NE(std::find(written.begin(), written.end(), dir / name), written.end()) << name;
    ASSERT_TRUE(fs::is_regular_file(dir / name)) << name;
    EXPECT_GT(fs::file_size(dir / name), 200u) << name;
  }
  EXPECT_EQ(Snapshot(dir).size(), expected.size()) << "nothing else in the directory";
  EXPECT_TRUE(Leftovers(scratch.path()).empty());
  // The directory has an ordinary directory's permissions (what the umask gives), not a
  // temporary directory's 0700.
  fs::create_directory(scratch.path() / "ordinary");
  EXPECT_EQ(fs::status(dir).permissions(), fs::status(scratch.path() / "ordinary").permissions());
  const std::string png = ReadFile(dir / "error-map.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(ProjectReport, WritesEachSelfCalibratedCameraAsACameraFile) {
  ScratchDir scratch("camera_file");
  const auto& run = SimulatedRun();
  ASSERT_EQ(run.adjustment.cameras.size(), 1u);
  const adjust::AdjustedCamera& adjusted = run.adjustment.cameras[0];
  ASSERT_FALSE(adjusted.free_parameters.empty());
  const fs::path dir = scratch.path() / "results";
  WriteProjectReport(run, dir);
  const camera::CameraCalibration written =
      camera::LoadCameraCalibration((dir / "cameras" / "fullframe.yaml").string());
  // The adjusted model exactly (the camera file's numbers read back bit for bit), on the
  // project's sensor; c … P2 were free, B1 and B2 not, so both parts are calibrated.
  for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
    EXPECT_EQ(written.model.parameters()[k], adjusted.model.parameters()[k]) << k;
  }
  EXPECT_NE(written.model.parameters(), run.project.cameras[0].calibration.model.parameters());
  EXPECT_EQ(written.kind, camera::CameraKind::kDigital);
  ASSERT_TRUE(written.sensor.has_value());
  EXPECT_EQ(written.sensor->width_px(), 7200);
  EXPECT_EQ(written.sensor->pitch_x_m(), 5e-6);
  EXPECT_EQ(written.interior_status, camera::ValueStatus::kCalibrated);
  EXPECT_EQ(written.distortion_status, camera::ValueStatus::kCalibrated);
  // The results and the report name the file.
  const json doc = json::parse(ReadFile(dir / "results.json"));
  EXPECT_EQ(doc["cameras"][0]["adjusted_calibration_file"], "cameras/fullframe.yaml");
  EXPECT_NE(ReadFile(dir / "report.md").find("`cameras/fullframe.yaml`"), std::string::npos);
}

TEST(ProjectReport, ACameraFileMarksCalibratedOnlyWhatWasFree) {
  ReportInput run = SimulatedRun();
  run.adjustment.cameras[0].free_parameters = {camera::CollinearityModel::kC};
  run.project.cameras[0].id = run.adjustment.cameras[0].id = "../left camera";
  ScratchDir scratch("camera_status");
  const fs::path dir = scratch.path() / "results";
  const auto written = WriteProjectReport(run, dir);
  // An id is no path: what a file name should not hold is '_', and the file stays in cameras/.
  const fs::path file = dir / "cameras" / "_._left_camera.yaml";
  EXPECT_NE(std::find(written.begin(), written.end(), file), written.end());
  const camera::CameraCalibration calibration = camera::LoadCameraCalibration(file.string());
  EXPECT_EQ(calibration.interior_status, camera::ValueStatus::kCalibrated);
  EXPECT_EQ(calibration.distortion_status, camera::ValueStatus::kNominal);

  // Without a free parameter there is nothing adjusted to write.
  run.adjustment.cameras[0].free_parameters.clear();
  const fs::path fixed = scratch.path() / "fixed";
  WriteProjectReport(run, fixed);
  EXPECT_FALSE(fs::exists(fixed / "cameras"));
  EXPECT_TRUE(
      json::parse(ReadFile(fixed / "results.json"))["cameras"][0]["adjusted_calibration_file"]
          .is_null());
}

TEST(ProjectReport, ImagesCsvGivesQuaternionsAndOmegaPhiKappa) {
  const auto& run = SimulatedRun();
  ScratchDir scratch("images_csv");
  WriteProjectReport(run, scratch.path() / "results");
  const auto rows = CsvRows(ReadFile(scratch.path() / "results" / "images.csv"));
  ASSERT_EQ(rows.size(), run.adjustment.images.size() + 1);
  EXPECT_EQ(rows[0][2], "X0_mm");
  EXPECT_EQ(rows[0][12], "omega_deg");
  for (std::size_t i = 0; i < run.adjustment.images.size(); ++i) {
    const adjust::AdjustedImage& image = run.adjustment.images[i];
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), 18u);
    EXPECT_EQ(row[0], image.id);
    const Eigen::Vector3d centre = image.centre_in_world() / kMillimetre;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(std::stod(row[2 + k]), centre[k], 1e-9 * std::max(1.0, std::abs(centre[k])));
    }
    const Eigen::Quaterniond q(std::stod(row[8]), std::stod(row[9]), std::stod(row[10]),
                               std::stod(row[11]));
    EXPECT_LT(q.angularDistance(image.cam_from_world.rotation), 1e-9);
    // The angles rebuild the rotation.
    const camera::OmegaPhiKappa angles{std::stod(row[12]) * kDegree, std::stod(row[13]) * kDegree,
                                       std::stod(row[14]) * kDegree};
    EXPECT_LT(camera::CamFromWorldOf(angles).angularDistance(image.cam_from_world.rotation), 1e-9);
    if (image.has_covariance) {
      const Eigen::Vector3d s =
          camera::OmegaPhiKappaSigmas(image.cam_from_world.rotation,
                                      image.covariance.topLeftCorner<3, 3>()) /
          kDegree;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(row[15 + k]), s[k], 1e-9 * s[k]);
    }
  }
}

// The numbers of a PLY file's vertices (after its header), and the header.
std::vector<std::vector<double>> PlyVertices(const std::string& text, std::string* header) {
  const std::size_t end = text.find("end_header\n");
  *header = text.substr(0, end);
  std::istringstream in(text.substr(end + 11));
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> row;
    double value;
    while (fields >> value) row.push_back(value);
    rows.push_back(row);
  }
  return rows;
}

TEST(ProjectReport, ExportsPointsAndCamerasForOtherPrograms) {
  ReportInput run = SimulatedRun();
  run.project.exports = {true, true, true};
  ScratchDir scratch("exports");
  const fs::path dir = scratch.path() / "results";
  WriteProjectReport(run, dir);
  const adjust::AdjustmentResult& a = run.adjustment;

  std::string header;
  const auto points = PlyVertices(ReadFile(dir / "points.ply"), &header);
  EXPECT_NE(header.find(fmt::format("element vertex {}\n", a.points.size())), std::string::npos);
  EXPECT_NE(header.find("property double cxy\n"), std::string::npos);
  ASSERT_EQ(points.size(), a.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(points[i].size(), 13u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(points[i][k], a.points[i].point_in_world[k]);
    EXPECT_EQ(points[i][7], a.points[i].covariance(0, 1));
    EXPECT_EQ(points[i][12], a.points[i].has_covariance ? 1.0 : 0.0);
  }
  const auto cameras = PlyVertices(ReadFile(dir / "cameras.ply"), &header);
  ASSERT_EQ(cameras.size(), a.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    EXPECT_NEAR((Eigen::Vector3d(cameras[i][0], cameras[i][1], cameras[i][2]) -
                 a.images[i].centre_in_world())
                    .norm(),
                0.0, 1e-12);
    EXPECT_NEAR(cameras[i][5], std::sqrt(a.images[i].covariance(5, 5)), 1e-15);
  }

  std::istringstream vstars(ReadFile(dir / "points-vstars-mm.txt"));
  std::string label;
  double x, y, z, sx, sy, sz;
  std::size_t count = 0;
  while (vstars >> label >> x >> y >> z >> sx >> sy >> sz) {
    const adjust::AdjustedPoint& p = a.points[count++];
    EXPECT_EQ(label, p.id);
    EXPECT_NEAR(z, p.point_in_world.z() / kMillimetre, 1e-4);
    EXPECT_NEAR(sx, p.StandardErrors().x() / kMillimetre, 1e-4);
  }
  EXPECT_EQ(count, a.points.size());

  const io::ColmapModel colmap = io::ReadColmapModel(dir / "colmap");
  EXPECT_EQ(colmap.cameras.size(), a.cameras.size());
  EXPECT_EQ(colmap.images.size(), a.images.size());
  EXPECT_EQ(colmap.points.size(), a.points.size());
  // The snooped blunder is in its image as a 2-D point of no 3-D point.
  std::size_t unmatched = 0;
  for (const io::ColmapImage& image : colmap.images) {
    for (const io::ColmapPoint2D& point : image.points) unmatched += point.point3d_id < 0;
  }
  EXPECT_EQ(unmatched, a.removed.size());

  // A covariance that is not finite is written as none, as the other tables leave it empty; the
  // report is not lost over it.
  run.adjustment.points[3].covariance(0, 1) = std::numeric_limits<double>::quiet_NaN();
  ScratchDir again("exports_nan");
  WriteProjectReport(run, again.path() / "results");
  const auto with_nan = PlyVertices(ReadFile(again.path() / "results" / "points.ply"), &header);
  EXPECT_EQ(with_nan[3][12], 0.0);
  EXPECT_EQ(with_nan[3][3], 0.0);
  EXPECT_EQ(with_nan[4][12], 1.0);
}

TEST(ProjectReport, ResultsJsonCarriesTheResultsNumbers) {
  const auto& run = SimulatedRun();
  const json doc = json::parse(ProjectResultsJson(run));
  EXPECT_EQ(doc["schema"], kResultsSchema);
  EXPECT_EQ(doc["units"]["length"], "m");
  EXPECT_DOUBLE_EQ(doc["statistics"]["sigma0"].get<double>(), run.adjustment.statistics.sigma0);
  EXPECT_EQ(doc["statistics"]["redundancy"].get<int>(), run.adjustment.statistics.redundancy);
  EXPECT_DOUBLE_EQ(doc["statistics"]["relative_precision"].get<double>(),
                   run.adjustment.statistics.relative_precision);

  ASSERT_EQ(doc["points"].size(), run.adjustment.points.size());
  for (size_t i : {size_t{0}, run.adjustment.points.size() - 1}) {
    const auto& p = run.adjustment.points[i];
    const json& row = doc["points"][i];
    EXPECT_EQ(row["id"], p.id);
    const Eigen::Vector3d s = p.StandardErrors();
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(row["position_m"][k].get<double>(), p.point_in_world[k]);
      EXPECT_DOUBLE_EQ(row["sigma_m"][k].get<double>(), s[k]);
      EXPECT_DOUBLE_EQ(row["ellipsoid"]["semi_axes_m"][k].get<double>(),
                       p.Ellipsoid().semi_axes_m[k]);
    }
    EXPECT_EQ(row["image_count"].get<int>(), p.image_count);
  }
  EXPECT_EQ(doc["points"].back()["role"], "check");

  const auto& fit = run.surface->analysis.best_fit;
  EXPECT_DOUBLE_EQ(doc["surface"]["paraboloid"]["focal_length_m"].get<double>(),
                   fit.paraboloid.focal_length_m);
  EXPECT_DOUBLE_EQ(doc["surface"]["focal_length"]["best_fit_se_m"].get<double>(),
                   fit.standard_errors[surface::kFocalLength]);
  EXPECT_EQ(doc["surface"]["ruze"].size(), 2u);

  // The camera's principal distance, free in the self-calibration, with its σ.
  const auto& camera = run.adjustment.cameras[0];
  const json& c = doc["cameras"][0]["parameters"]["c"];
  EXPECT_DOUBLE_EQ(c["value"].get<double>(), camera.model.c_m());
  EXPECT_TRUE(c["free"].get<bool>());
  EXPECT_DOUBLE_EQ(c["sigma"].get<double>(), camera.StandardErrors()[0]);
  EXPECT_EQ(doc["cameras"][0]["correlation"].size(), camera.free_parameters.size());

  ASSERT_EQ(doc["orientations"].size(), run.adjustment.images.size());
  const auto& image = run.adjustment.images[2];
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(doc["orientations"][2]["projection_centre_m"][k].get<double>(),
                     image.centre_in_world()[k]);
  }
  const camera::OmegaPhiKappa angles = camera::OmegaPhiKappaOf(image.cam_from_world.rotation);
  EXPECT_DOUBLE_EQ(doc["orientations"][2]["omega_phi_kappa_rad"][1].get<double>(), angles.phi_rad);
  ASSERT_TRUE(image.has_covariance);
  EXPECT_DOUBLE_EQ(doc["orientations"][2]["omega_phi_kappa_sigma_rad"][2].get<double>(),
                   camera::OmegaPhiKappaSigmas(image.cam_from_world.rotation,
                                               image.covariance.topLeftCorner<3, 3>())[2]);
  EXPECT_EQ(doc["blunders"]["removed"].size(), run.adjustment.removed.size());
  EXPECT_EQ(doc["check_points"].size(), run.adjustment.check_points.size());
  EXPECT_EQ(doc["interior_orientation"][0]["transform"], "affine");
  EXPECT_EQ(doc["interior_orientation"][0]["residuals"].size(), 4u);
  EXPECT_FALSE(doc["solver"]["termination"].get<std::string>().empty());
}

TEST(ProjectReport, APosterioriSigmasAreScaledBySigma0) {
  const auto& run = SimulatedRun();
  ReportOptions options;
  options.aposteriori_sigmas = true;
  const json doc = json::parse(ProjectResultsJson(run, options));
  const auto& p = run.adjustment.points[0];
  EXPECT_DOUBLE_EQ(doc["points"][0]["sigma_m"][0].get<double>(),
                   p.StandardErrors()[0] * run.adjustment.statistics.sigma0);
}

TEST(ProjectReport, PointsCsvRowsAreTheAdjustedPointsInTheOutputUnit) {
  const auto& run = SimulatedRun();
  for (const LengthUnit unit : {LengthUnit::kMillimetres, LengthUnit::kFeet}) {
    ReportOptions options;
    options.output_unit = unit;
    const std::string text = PointsCsv(run, options);
    EXPECT_NE(text.find("right-handed"), std::string::npos);
    const auto rows = CsvRows(text);
    ASSERT_EQ(rows.size(), run.adjustment.points.size() + 1);
    const std::string u = LengthUnitSymbol(unit);
    EXPECT_EQ(rows[0][1], "x_" + u);
    EXPECT_EQ(rows[0][4], "sx_" + u);
    for (size_t i = 0; i < run.adjustment.points.size(); ++i) {
      const auto& p = run.adjustment.points[i];
      const auto& row = rows[i + 1];
      ASSERT_EQ(row.size(), 12u) << i;
      EXPECT_EQ(row[0], p.id);
      const Eigen::Vector3d s = p.StandardErrors();
      const Eigen::Vector3d a = p.Ellipsoid().semi_axes_m;
      for (int k = 0; k < 3; ++k) {
        const double x = p.point_in_world[k] / MetresPer(unit);
        EXPECT_NEAR(std::stod(row[1 + k]), x, kCsvRelativeTolerance * std::max(1.0, std::abs(x)));
        EXPECT_NEAR(std::stod(row[4 + k]), s[k] / MetresPer(unit),
                    kCsvRelativeTolerance * s[k] / MetresPer(unit));
        EXPECT_NEAR(std::stod(row[7 + k]), a[k] / MetresPer(unit),
                    kCsvRelativeTolerance * a[k] / MetresPer(unit));
      }
      EXPECT_EQ(std::stoi(row[10]), p.image_count);
      EXPECT_EQ(row[11], p.id.rfind('C', 0) == 0 ? (p.id == "C3" ? "check" : "control") : "target");
    }
  }
}

// Ids are free text in a project: one holding the separator and a quote, and one starting with
// the comment mark, come back from the tables through io's reader as they went in.
TEST(ProjectReport, CsvTablesQuoteIdsThatTheirReaderWouldSplitOrSkip) {
  ReportInput run = SimulatedRunWithoutSurface();
  const std::string point = run.adjustment.points.front().id;
  const std::string image = run.adjustment.images.front().id;
  const std::string odd_point = "#7, \"north\" rim";
  const std::string odd_image = "#left, 1959";
  for (auto& p : run.network.points) p.id = p.id == point ? odd_point : p.id;
  for (auto& p : run.adjustment.points) p.id = p.id == point ? odd_point : p.id;
  for (auto& i : run.network.images) i.id = i.id == image ? odd_image : i.id;
  for (auto& i : run.adjustment.images) i.id = i.id == image ? odd_image : i.id;
  for (auto& o : run.network.image_points) {
    if (o.point_id == point) o.point_id = odd_point;
    if (o.image_id == image) o.image_id = odd_image;
  }
  const io::TextTable points = io::ParseTextTable(PointsCsv(run), "points.csv", "points table");
  ASSERT_EQ(points.rows.size(), run.adjustment.points.size());
  EXPECT_EQ(points.rows.front().fields.front(), odd_point);
  EXPECT_EQ(points.rows.front().fields.size(), points.columns.size());

  const io::TextTable residuals =
      io::ParseTextTable(ResidualsCsv(run.project, run), "residuals.csv", "residuals table");
  std::size_t odd_rows = 0;
  for (const io::TextTable::Row& row : residuals.rows) {
    ASSERT_EQ(row.fields.size(), residuals.columns.size()) << row.line;
    odd_rows += row.fields[0] == odd_image && row.fields[1] == odd_point ? 1 : 0;
  }
  std::size_t odd_observations = 0;  // with residuals: the snooped blunder has none
  for (const adjust::Residual& r : run.adjustment.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint || r.component != 0) continue;
    const auto& o = run.network.image_points[static_cast<std::size_t>(r.index)];
    odd_observations += o.image_id == odd_image && o.point_id == odd_point ? 1 : 0;
  }
  EXPECT_EQ(odd_observations, 1u);
  EXPECT_EQ(odd_rows, odd_observations);
}

TEST(ProjectReport, ResidualsCsvHasEveryImageResidualInItsUnits) {
  const auto& run = SimulatedRun();
  const auto rows = CsvRows(ResidualsCsv(run.project, run));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"image", "point", "x_mm", "y_mm", "vx_um", "vy_um",
                                               "wx", "wy"}));
  // Every image point's two residuals, each once, the snooped blunder's none.
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> by_observation;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 8u) << i;
    EXPECT_TRUE(by_observation.insert({{rows[i][0], rows[i][1]}, rows[i]}).second) << i;
  }
  std::size_t image_residuals = 0;
  for (const adjust::Residual& r : run.adjustment.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    ++image_residuals;
    const auto& o = run.network.image_points[static_cast<std::size_t>(r.index)];
    const auto row = by_observation.find({o.image_id, o.point_id});
    ASSERT_NE(row, by_observation.end()) << o.image_id << " " << o.point_id;
    const int c = r.component;
    const double x = o.point_in_image_m[c] / kMillimetre;
    EXPECT_NEAR(std::stod(row->second[2 + c]), x, kCsvRelativeTolerance * std::abs(x));
    EXPECT_NEAR(std::stod(row->second[4 + c]), r.residual / kMicrometre,
                kCsvRelativeTolerance * std::abs(r.residual / kMicrometre));
    EXPECT_NEAR(std::stod(row->second[6 + c]), r.standardised,
                kCsvRelativeTolerance * std::abs(r.standardised));
  }
  EXPECT_EQ(2 * (rows.size() - 1), image_residuals);
  const auto& blunder = run.network.image_points[5];
  EXPECT_EQ(by_observation.count({blunder.image_id, blunder.point_id}), 0u);
}

// 20 images of 600 targets: 12,000 vectors drawn one by one made a picture of megabytes that no
// one reads (500 images of 2,000: 216 MB, and report.html as much again).
TEST(ProjectReport, TheResidualPlotOfALargeNetworkShowsTheWorstImagesAsCellMeans) {
  test::NetworkSpec spec;
  spec.images = 20;
  spec.targets = 600;
  spec.seed = 8;
  ReportInput run;
  run.network = test::SimulateConvergentNetwork(spec).network;
  // Image I13 measured badly: its RMS w is the largest, so it is among the panels shown.
  std::mt19937 random(8);
  std::normal_distribution<double> noise(0.0, 3.0 * spec.image_sigma_m);
  const std::string worst = run.network.images[13].id;
  for (auto& o : run.network.image_points) {
    if (o.image_id == worst) o.point_in_image_m += Eigen::Vector2d(noise(random), noise(random));
  }
  run.project.name = "Large simulated network";
  run.project.adjustment.num_threads = 1;
  run.adjustment = adjust::AdjustBundle(run.network, run.project.adjustment);
  ScratchDir scratch("large_network");
  WriteProjectReport(run, scratch.path() / "out");
  const std::string svg = ReadFile(scratch.path() / "out" / "residuals.svg");

  std::vector<std::string> shown;
  for (std::size_t at = svg.find("data-image=\""); at != std::string::npos;
       at = svg.find("data-image=\"", at + 1)) {
    const std::size_t begin = at + 12;
    shown.push_back(svg.substr(begin, svg.find('"', begin) - begin));
  }
  EXPECT_EQ(shown.size(), 12u);
  EXPECT_NE(std::find(shown.begin(), shown.end(), worst), shown.end());
  EXPECT_NE(svg.find("12 of 20 images: those with the largest RMS w"), std::string::npos);
  EXPECT_NE(svg.find("mean residual of 16 ×"), std::string::npos);
  std::size_t vectors = 0;
  for (std::size_t at = svg.find("class=\"rp-vec"); at != std::string::npos;
       at = svg.find("class=\"rp-vec", at + 1)) {
    ++vectors;
  }
  EXPECT_LE(vectors, 12u * (16u * 16u + 100u));
  EXPECT_LT(svg.size(), 2'000'000u);

  // A format a million times taller than wide (camera files bound neither side) keeps its cells
  // to four times as many rows as columns; it once asked for sixteen million of them per image.
  for (const adjust::Camera& network_camera : run.network.cameras) {
    io::ProjectCamera camera;
    camera.id = network_camera.id;
    camera.calibration.kind = camera::CameraKind::kPlate;
    camera.calibration.model = network_camera.model;
    camera.calibration.plate = camera::PlateFormat{};
    camera.calibration.plate->plate_width_m = camera.calibration.plate->format_width_m = 1e-6;
    camera.calibration.plate->plate_height_m = camera.calibration.plate->format_height_m = 1.0;
    run.project.cameras.push_back(camera);
  }
  WriteProjectReport(run, scratch.path() / "tall");
  const std::string tall = ReadFile(scratch.path() / "tall" / "residuals.svg");
  EXPECT_NE(tall.find("mean residual of 16 × 64 cells"), std::string::npos);
  EXPECT_LT(tall.size(), 2'000'000u);
}

TEST(ProjectReport, ReportHasTheTablesAnEngineerAsksFor) {
  ScratchDir scratch("tables");
  const fs::path dir = scratch.path() / "out";
  WriteProjectReport(SimulatedRun(), dir);
  const std::string md = ReadFile(dir / "report.md");
  for (const char* needle : {"Focal length",
                             "| design |",
                             "Surface RMS",
                             "RMS half-path",
                             "D / RMS half-path",
                             "refocused: about the best-fit paraboloid",
                             "What to do with the feed",
                             "Refocused deviations per point",
                             "Ruze",
                             "σ0",
                             "χ² test",
                             "Removed by data snooping",
                             "relative precision: object size / RMS σ per coordinate",
                             "relative precision: object size / RMS 3-D σ",
                             "1 : ",
                             "Fiducial residuals",
                             "Exterior orientation",
                             "ω, φ, κ (°)",
                             "world_from_photo = Rx(ω)·Ry(φ)·Rz(κ)",
                             "Camera fullframe",
                             "Correlations",
                             "Check points",
                             "Variance components",
                             "Solver",
                             "![error-map](error-map.svg)",
                             "![error-map-refocused](error-map-refocused.svg)",
                             "![residuals](residuals.svg)"}) {
    EXPECT_NE(md.find(needle), std::string::npos) << needle;
  }
  const std::string html = ReadFile(dir / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  // Self-contained: the three pictures inline (two maps, the residual plot), nothing fetched.
  size_t svgs = 0;
  for (size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) {
    ++svgs;
  }
  EXPECT_EQ(svgs, 3u);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
}

// The camera table gives every term in the millimetre units of camera files (before: K1 in m⁻²,
// −40 where the file says −4.0e-5 mm⁻²), and the relative precision is written one way in the
// report and results.json, per coordinate and 3-D.
TEST(ProjectReport, CameraTermsInMillimetreUnitsAndOneRelativePrecision) {
  ScratchDir scratch("units");
  const fs::path dir = scratch.path() / "out";
  const ReportInput& run = SimulatedRun();
  WriteProjectReport(run, dir);
  const std::string md = ReadFile(dir / "report.md");
  const double k1 =
      run.project.cameras[0].calibration.model.parameters()[camera::CollinearityModel::kK1];
  EXPECT_NE(md.find(fmt::format("| K1 | mm⁻² | {:.6g} |", k1 * 1e-6)), std::string::npos);
  EXPECT_EQ(md.find("| m⁻"), std::string::npos);  // no metre-based unit anywhere
  const json doc = json::parse(ReadFile(dir / "results.json"));
  const std::string per_coordinate = doc["statistics"]["relative_precision_text"];
  const std::string three_d = doc["statistics"]["relative_precision_3d_text"];
  EXPECT_EQ(per_coordinate, report::OneIn(doc["statistics"]["relative_precision"].get<double>()));
  EXPECT_NE(md.find("| relative precision: object size / RMS σ per coordinate | " + per_coordinate +
                    " |"),
            std::string::npos);
  EXPECT_NE(md.find(three_d + " |"), std::string::npos);
}

TEST(ProjectReport, ResidualPlotHasAPanelPerImageAScaleBarAndTheHistogram) {
  ScratchDir scratch("residuals");
  const fs::path dir = scratch.path() / "out";
  WriteProjectReport(SimulatedRun(), dir);
  const std::string svg = ReadFile(dir / "residuals.svg");
  size_t panels = 0;
  for (size_t at = svg.find("class=\"rp-panel\""); at != std::string::npos;
       at = svg.find("class=\"rp-panel\"", at + 1)) {
    ++panels;
  }
  EXPECT_EQ(panels, SimulatedRun().network.images.size());
  EXPECT_NE(svg.find("µm residual (×"), std::string::npos);
  EXPECT_NE(svg.find("class=\"rp-normal\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"rp-bin\""), std::string::npos);
}

TEST(ProjectReport, WithoutASurfaceStageTheSurfacePartsAreOmitted) {
  ScratchDir scratch("no_surface");
  const fs::path dir = scratch.path() / "out";
  const auto written = WriteProjectReport(SimulatedRunWithoutSurface(), dir);
  EXPECT_EQ(written.size(), 11u);  // the 16 of WritesEveryFile less the surface's 5
  EXPECT_FALSE(fs::exists(dir / "error-map.svg"));
  EXPECT_FALSE(fs::exists(dir / "error-map.png"));
  const std::string md = ReadFile(dir / "report.md");
  EXPECT_EQ(md.find("Reflector surface"), std::string::npos);
  EXPECT_EQ(md.find("Ruze"), std::string::npos);
  EXPECT_EQ(md.find("error-map"), std::string::npos);
  const std::string html = ReadFile(dir / "report.html");
  EXPECT_EQ(html.find("Ruze"), std::string::npos);
  const json doc = json::parse(ReadFile(dir / "results.json"));
  EXPECT_TRUE(doc["surface"].is_null());
}

TEST(ProjectReport, ASurfaceStageWithoutTheProjectSectionUsesItsDefaults) {
  ScratchDir scratch("surface_defaults");
  ReportInput run = SimulatedRun();
  run.project.surface.reset();
  const auto written = WriteProjectReport(run, scratch.path() / "out");
  EXPECT_EQ(written.size(), 16u);
  const json doc = json::parse(ReadFile(scratch.path() / "out" / "results.json"));
  EXPECT_DOUBLE_EQ(doc["surface"]["error_map"]["interval_m"].get<double>(),
                   io::ProjectSurface{}.error_map_interval_m);
}

TEST(CheckOutputDirectory, AcceptsAMissingOrEmptyDirectoryAndRefusesAFullOne) {
  using rtcal::CheckOutputDirectory;
  ScratchDir scratch("check");
  EXPECT_NO_THROW(CheckOutputDirectory(scratch.path() / "missing", {false, {}}));
  fs::create_directories(scratch.path() / "empty");
  EXPECT_NO_THROW(CheckOutputDirectory(scratch.path() / "empty", {false, {}}));
  fs::create_directories(scratch.path() / "full");
  std::ofstream(scratch.path() / "full" / "old.txt") << "old";
  try {
    CheckOutputDirectory(scratch.path() / "full", {false, {}});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use --force to replace it"), std::string::npos);
    EXPECT_EQ(e.location().file, (scratch.path() / "full").string());
  }
  EXPECT_NO_THROW(CheckOutputDirectory(scratch.path() / "full", {true, {}}));
}

TEST(ProjectReport, RefusesToOverwriteWithoutForce) {
  ScratchDir scratch("no_force");
  const fs::path dir = scratch.path() / "out";
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "earlier results";
  const auto before = Snapshot(dir);
  EXPECT_THROW(WriteProjectReport(SimulatedRun(), dir), InputError);
  EXPECT_EQ(Snapshot(dir), before);
  EXPECT_TRUE(Leftovers(scratch.path()).empty());
}

TEST(ProjectReport, ForceReplacesTheEarlierDirectory) {
  ScratchDir scratch("force");
  const fs::path dir = scratch.path() / "out";
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "stale.txt") << "stale";
  ReportOptions options;
  options.force = true;
  WriteProjectReport(SimulatedRunWithoutSurface(), dir, options);
  EXPECT_FALSE(fs::exists(dir / "sub"));
  EXPECT_TRUE(fs::exists(dir / "results.json"));
  // Again over the report just written, now with the surface stage.
  WriteProjectReport(SimulatedRun(), dir, options);
  EXPECT_TRUE(fs::exists(dir / "error-map.png"));
  EXPECT_EQ(Snapshot(dir).size(), 16u);
  EXPECT_TRUE(Leftovers(scratch.path()).empty());
}

TEST(ProjectReport, AFailureLeavesTheEarlierDirectoryUnchangedAndNoTemporaryDirectory) {
  ScratchDir scratch("failure");
  const fs::path dir = scratch.path() / "out";
  WriteProjectReport(SimulatedRunWithoutSurface(), dir);
  const auto before = Snapshot(dir);
  ASSERT_FALSE(before.empty());

  // A surface stage whose error map cannot be computed: every point set aside as a blunder
  // leaves no point to interpolate (GeometryError), after results.json and points.csv were
  // already written into the temporary directory.
  ReportInput broken = SimulatedRun();
  for (auto& p : broken.surface->analysis.best_fit.points) p.blunder = true;
  ReportOptions options;
  options.force = true;
  try {
    WriteProjectReport(broken, dir, options);
    FAIL() << "no throw";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("error-map.svg"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Snapshot(dir), before);
  EXPECT_TRUE(Leftovers(scratch.path()).empty());

  // The same without an earlier directory: nothing at all is left.
  const fs::path fresh = scratch.path() / "fresh";
  EXPECT_THROW(WriteProjectReport(broken, fresh, options), GeometryError);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_TRUE(Leftovers(scratch.path()).empty());
}

TEST(ProjectReport, AnUnwritableParentIsAnOutputErrorNamingIt) {
  ScratchDir scratch("unwritable");
  // The parent is a plain file: nothing can be created below it (this holds for root too, for
  // whom permission bits would not).
  const fs::path parent = scratch.path() / "file";
  std::ofstream(parent) << "not a directory";
  try {
    WriteProjectReport(SimulatedRun(), parent / "out");
    FAIL() << "no throw";
  } catch (const OutputError& e) {
    EXPECT_NE(e.path().find("file"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(parent), "not a directory");
}

TEST(ProjectReport, APanelAnalysisGetsItsFilesSectionAndJson) {
  ReportInput run = SimulatedRun();
  ASSERT_TRUE(run.surface);
  const surface::SurfaceAnalysis& analysis = run.surface->analysis;
  double radius_m = 0;
  for (const auto& p : analysis.best_fit.points)
    radius_m = std::max(radius_m, p.deviation.radius_m);
  surface::PanelOptions options;
  options.layout = surface::RingSectorLayout({0, radius_m / 2, radius_m * 1.01}, {3, 6});
  options.thread_pitch_m = 1e-3;
  const std::set<std::string> blunders(analysis.best_fit.blunders.begin(),
                                       analysis.best_fit.blunders.end());
  run.surface->analysis.panels =
      surface::AnalysePanels(analysis, run.surface->points, options, blunders, {10e9});
  ScratchDir scratch("panels");
  const fs::path dir = scratch.path() / "results";
  WriteProjectReport(run, dir);
  EXPECT_NE(ReadFile(dir / "panel-corrections.csv").find("# thread pitch: 1.0000 mm"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir / "panel-map.svg").find("class=\"panel\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "panel-fits.csv"));
  const std::string md = ReadFile(dir / "report.md");
  EXPECT_NE(md.find("## Panels and adjusters"), std::string::npos);
  EXPECT_NE(md.find("predicted for a re-measurement after the adjustment"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report.html").find("class=\"panel\""), std::string::npos);
  const json doc = json::parse(ReadFile(dir / "results.json"));
  const json& panels = doc["surface"]["panels"];
  ASSERT_TRUE(panels.is_object());
  EXPECT_EQ(panels["panels"].size(), 9u);
  EXPECT_EQ(panels["reference"], "best_fit");
  EXPECT_DOUBLE_EQ(panels["thread_pitch_m"].get<double>(), 1e-3);
  // Without panels the entry is null and no panel file is written.
  const fs::path plain = scratch.path() / "plain";
  WriteProjectReport(SimulatedRun(), plain);
  EXPECT_TRUE(json::parse(ReadFile(plain / "results.json"))["surface"]["panels"].is_null());
  EXPECT_FALSE(fs::exists(plain / "panel-map.svg"));
}

}  // namespace
}  // namespace rtcal::report

namespace rtcal::report {
namespace {

// A run whose photographs were measured automatically: 70 images, image k with k ambiguous
// dots; the report lists the 50 with the lowest share matched, results.json every image.
TEST(ProjectReport, AutomaticMeasurementIsReportedPerImageAndBounded) {
  ReportInput run = SimulatedRun();
  pipeline::DotMeasurementSummary dots;
  for (int k = 0; k < 70; ++k) {
    measure::ImageMatches i;
    i.image_id = fmt::format("P{:02d}", k);
    i.oriented_by = k == 3 ? "driveback" : "coded targets";
    i.coded_points = 12;
    i.dots_found = 1000;
    i.dots_near_tags = 40;
    i.ambiguous = k;
    i.matched = 900 - k;
    i.unmatched = i.dots_found - i.dots_near_tags - i.matched - i.ambiguous;
    i.blobs_rejected = 7;
    dots.images.push_back(i);
  }
  dots.points = 1234;
  dots.eccentricity_rms_px = 0.0123;
  dots.eccentricity_largest_px = 0.0456;
  dots.eccentricity_corrected = 62930;
  run.dot_measurement = dots;

  const json doc = json::parse(ProjectResultsJson(run));
  const json& m = doc["automatic_measurement"];
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m["points"], 1234);
  ASSERT_EQ(m["images"].size(), 70u);
  EXPECT_EQ(m["images"][3]["oriented_by"], "driveback");
  EXPECT_EQ(m["images"][69]["ambiguous"], 69);
  EXPECT_EQ(m["images"][69]["blobs_rejected"], 7);
  EXPECT_DOUBLE_EQ(m["eccentricity_correction_px"]["largest"].get<double>(), 0.0456);
  EXPECT_TRUE(json::parse(ProjectResultsJson(SimulatedRun()))["automatic_measurement"].is_null());

  ScratchDir scratch("automatic");
  WriteProjectReport(run, scratch.path() / "out");
  const std::string md = ReadFile(scratch.path() / "out" / "report.md");
  EXPECT_NE(md.find("## Automatic measurement"), std::string::npos);
  EXPECT_NE(md.find("RMS 0.012 px, largest 0.046 px"), std::string::npos);
  EXPECT_NE(md.find("the 50 of 70 with the lowest share matched"), std::string::npos);
  EXPECT_NE(md.find("490 blob(s) rejected by the dot detector"), std::string::npos);
  // The worst (most ambiguous) images are listed, the best 20 are not.
  EXPECT_NE(md.find("| P69 |"), std::string::npos);
  EXPECT_EQ(md.find("| P05 |"), std::string::npos);
}

}  // namespace
}  // namespace rtcal::report
