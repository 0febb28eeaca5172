#pragma once

// Private pieces of the project report, shared by its source files.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/units.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/document.h"
#include "rtcal/report/project_report.h"

namespace rtcal::report::detail {

/// The adjusted calibration of a self-calibrated camera, as the rtcal-camera file the report
/// writes beside its results.
struct AdjustedCameraFile {
  std::string camera_id;
  std::string path;  ///< Relative to the output directory: "cameras/<camera id>.yaml".
  std::string text;  ///< The file; empty when it could not be made (`problem` says why).
  std::string problem;
};

/// What every writer needs, built once per report: the project the stages ran on, the run and
/// the resolved options.
struct Context {
  const io::Project* project = nullptr;
  const pipeline::ProjectRun* run = nullptr;
  LengthUnit unit = LengthUnit::kMillimetres;
  double metres_per_unit = 1e-3;
  std::string unit_symbol = "mm";
  /// Factor on every standard error: 1 (a priori) or σ0 (a posteriori).
  double sigma_scale = 1.0;
  bool aposteriori = false;
  std::string title;
  /// Point id → "control", "check" (target otherwise).
  std::map<std::string, std::string> roles;
  /// The adjusted calibrations written as camera files.
  std::vector<AdjustedCameraFile> camera_files;

  const io::Project& Project() const { return *project; }
  const pipeline::ProjectRun& Run() const { return *run; }
  /// Length in the output unit.
  double L(double metres) const { return metres / metres_per_unit; }
  std::string Role(const std::string& point_id) const;
  /// The project's calibration of camera `camera_id`; null when the project has none.
  const camera::CameraCalibration* Calibration(const std::string& camera_id) const;
  /// The network's image `image_id`; null when there is none.
  const adjust::Image* NetworkImage(const std::string& image_id) const;
  /// The adjusted calibration file of camera `camera_id`; null when it has none.
  const AdjustedCameraFile* CameraFile(const std::string& camera_id) const;
};

Context MakeContext(const io::Project& project, const pipeline::ProjectRun& run,
                    const ReportOptions& options);

/// One image point's residual vector (x and y components joined), image frame, metres.
struct ImagePointResidual {
  std::string image_id;
  std::string point_id;
  Eigen::Vector2d point_in_image_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d residual_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d standardised = Eigen::Vector2d::Zero();
};

/// The image-point residuals of the run, in the order of the network's image points. Throws
/// `InvalidArgumentError` for a residual whose index is outside the network.
std::vector<ImagePointResidual> ImagePointResiduals(const pipeline::ProjectRun& run);

/// The image points of one image among the residuals and the RMS of their x and y residuals,
/// metres (none without points).
struct ImageResidualFigures {
  int points = 0;
  std::optional<double> rms_m;
};
ImageResidualFigures ImageResidualsOf(const std::vector<ImagePointResidual>& residuals,
                                      const std::string& image_id);

/// The residuals of one kind of observation, summed up.
struct KindResiduals {
  adjust::ObservationKind kind = adjust::ObservationKind::kImagePoint;
  int count = 0;
  int beyond_critical = 0;  ///< With |w| above the adjustment's critical value.
  double rms_residual = 0.0;
  double rms_standardised = 0.0;
  double max_abs_standardised = 0.0;
  double redundancy = 0.0;  ///< Sum of the redundancy numbers.
};
/// One entry per kind that has residuals: image points, control, distances, directions, zenith
/// angles.
std::vector<KindResiduals> ResidualsByKind(const pipeline::ProjectRun& run);

/// Where camera parameter `parameter` stands among `camera`'s free parameters; -1 when held.
int FreeIndex(const adjust::AdjustedCamera& camera, int parameter);

/// Width and height of image `image_id`'s format, metres, from its project camera; empty when
/// the project does not say.
std::optional<Eigen::Vector2d> FormatSize(const Context& context, const std::string& image_id);

/// results.json (rtcal/report/project_report.h).
std::string ResultsJson(const Context& context);
/// The standard errors of `image`'s ω φ κ (rtcal/camera/omega_phi_kappa.h), radians, scaled as
/// the context scales them; empty without a covariance and at φ = ±90°, where they are infinite.
std::optional<Eigen::Vector3d> OmegaPhiKappaSigmas(const Context& context,
                                                   const adjust::AdjustedImage& image);
/// The exports the project asks for (`io::ProjectExports`): points.ply, cameras.ply,
/// points-vstars-<unit>.txt, colmap/{cameras,images,points3D}.txt.
std::vector<OutputFile> ExportFiles(const Context& context);
/// The residual plot (standalone SVG document).
std::string ResidualPlotSvg(const Context& context);

/// The document of report.md and report.html: the summary, `surface_sections` (from
/// report::MakeSurfaceReport; none without a surface stage), then the adjustment's sections;
/// `residuals_svg` is inlined into the HTML, the Markdown links the files.
Document ProjectDocument(const Context& context, const std::vector<Section>& surface_sections,
                         const std::string& residuals_svg);

}  // namespace rtcal::report::detail
