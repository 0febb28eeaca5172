#pragma once

/// \file
/// Camera calibration from photographs of a calibration board (rtcal/targets/calibration_board.h)
/// with rtcal's own self-calibrating bundle adjustment, and the relative orientation of cameras
/// that photographed the board together (a rig). docs/calibration.md describes the command
/// (`rtcal_ba calibrate`) and its files.
///
///     const auto board = targets::ReadCalibrationBoard("calib/targets/opencv-stereo-board.yaml");
///     const auto views = calibrate::DetectBoardViews(board, {{"left", left}, {"right", right}});
///     const calibrate::BoardCalibration result = calibrate::CalibrateCameras(board, views);
///     result.cameras[0].calibration;   // an rtcal camera, SI
///     result.rig->cameras[0].cam_from_ref, result.rig->cameras[0].covariance;
///
/// ## Each camera
/// World frame = the board frame, the board's corners held as control (their coordinates are
/// the definition of the object space), one image per photograph in which the board was found.
/// Start values from OpenCV (`cv::initCameraMatrix2D` with unit aspect, `cv::solvePnP` per
/// view), then `adjust::AdjustBundle` twice: first with the a-priori `sigma_px`, whose σ0 as the
/// inliers give it (1.4826 × the median |w|) then rescales the image points' sigma; then from
/// that solution with data snooping (Baarda's
/// w-test), so that the w-tests judge the observations by the sigma the board's detections
/// actually have. The camera's parameters, their covariance (a posteriori: × σ0²), σ0 and the
/// snooped observations are those of the second adjustment.
///
/// ## The rig
/// Photograph k of every camera is exposure k (the lists are paired by position). One joint
/// least-squares adjustment (Ceres) of every camera's observations as kept by its own
/// calibration: per exposure the board's pose in the reference camera (ref_from_board), per
/// camera its interior orientation (the same free parameters, same sigmas), per non-reference
/// camera `cam_from_ref`, shared by all exposures — the rig constraint. The relative pose's
/// covariance is that adjustment's inverse normal matrix block times its σ0², so it carries the
/// uncertainty of both cameras' interior orientations and of every board pose.
///
/// Units: SI inside. A board in squares (`CalibrationBoard::in_squares`) makes the object space,
/// the camera positions and the baseline lengths in squares (1 m a square inside). Image-plane
/// quantities use the nominal pixel pitch of the options; the OpenCV intrinsics (pixels) do not
/// depend on it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"
#include "rtcal/adjust/result.h"
#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/collinearity_model.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/rigid.h"
#include "rtcal/export.h"
#include "rtcal/report/document.h"
#include "rtcal/targets/calibration_board.h"

namespace rtcal::calibrate {

/// Which interior parameters the calibration estimates.
enum class CalibrationModel {
  kBrown,          ///< c, x0, y0, K1, K2, K3, P1, P2 (OpenCV: fx = fy, k1 k2 p1 p2 k3).
  kBrownAspect,    ///< Brown and B1 (OpenCV: fx ≠ fy).
  kBrownAffinity,  ///< Brown and B1, B2 (B2, the shear, has no OpenCV counterpart).
};
/// "brown", "brown+aspect", "brown+affinity".
RTCAL_EXPORT const char* CalibrationModelName(CalibrationModel model) noexcept;
/// The model named `text`; throws `InvalidArgumentError` naming `what` otherwise.
RTCAL_EXPORT CalibrationModel ParseCalibrationModel(const std::string& text,
                                                    const std::string& what);
/// The free parameters of `model`, in the collinearity model's order.
RTCAL_EXPORT std::vector<camera::CollinearityModel::Parameter> FreeParameters(
    CalibrationModel model);

struct CalibrationOptions {
  CalibrationModel model = CalibrationModel::kBrown;
  /// The sensor's pixel pitch, metres, > 0 (nominal when unknown: it scales c, x0, y0 and the
  /// distortion coefficients' units, not the calibration in pixels).
  double pixel_pitch_m = 5e-6;
  /// A-priori standard error of a detected corner, pixels, > 0 (rescaled by the first σ0).
  double sigma_px = 0.1;
  bool data_snooping = true;
  double snooping_alpha = 0.001;  ///< Of each w-test.
  /// Adjust the rig when there are two or more cameras.
  bool rig = true;
};

/// One photograph and what was found in it.
struct BoardView {
  std::string image_id;               ///< The file's stem ("left01"), unique within a camera.
  std::string path;                   ///< As given; empty for detections given directly.
  targets::BoardDetection detection;  ///< Empty when the board was not found or unreadable.
};

/// One camera's photographs, in exposure order.
struct CameraViews {
  std::string id;
  int width_px = 0;  ///< The images' size (0 when none was read).
  int height_px = 0;
  std::vector<BoardView> views;
};

/// A camera's photographs as the caller names them.
struct CameraPhotographs {
  std::string id;
  std::vector<std::filesystem::path> images;
};

/// Reads every photograph and detects `board` in it. An unreadable file, an image of another
/// size than the camera's first, and an image without the board are warnings (appended to
/// `warnings` and logged), and that view stays empty. Progress: stage "board detection".
RTCAL_EXPORT std::vector<CameraViews> DetectBoardViews(
    const targets::CalibrationBoard& board, const std::vector<CameraPhotographs>& cameras,
    const Reporter& reporter = {}, std::vector<std::string>* warnings = nullptr);

struct ImageSummary {
  std::string id;
  bool found = false;
  int corners = 0;      ///< Detected.
  int used = 0;         ///< After data snooping.
  double rms_px = 0.0;  ///< √(Σ |residual|² / used), pixels (0 when none used).
};

struct RTCAL_EXPORT CameraResult {
  std::string id;
  camera::CameraCalibration calibration;  ///< Digital, status calibrated.
  adjust::Network network;                ///< Of the final adjustment.
  adjust::AdjustmentResult adjustment;
  /// Per network image: the index into the camera's views.
  std::vector<int> view_of_image;
  double sigma_px = 0.0;             ///< The image points' a-priori sigma of the final adjustment.
  std::vector<ImageSummary> images;  ///< One per view.
  /// √(Σ |residual|² / points) over the observations used, pixels: OpenCV's RMS definition.
  double rms_px = 0.0;

  /// A-posteriori standard errors of `adjustment.cameras[0].free_parameters` (SI units).
  Eigen::VectorXd StandardErrors() const;
};

struct RigCameraResult {
  std::string id;
  Rigid3d cam_from_ref;  ///< Translation in metres (squares).
  /// A posteriori, of (δ, t): δ small rotation about the camera axes, R' = exp([δ]×)·R.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  int exposures = 0;  ///< Exposures in which both it and the reference saw the board.
};

struct RigResult {
  std::string reference_id;
  std::vector<RigCameraResult> cameras;  ///< The others, in the input's order.
  /// The joint adjustment's interior orientations, one per camera in the input's order.
  std::vector<camera::CollinearityModel> models;
  int exposures = 0;
  int observations = 0;  ///< Scalar.
  int unknowns = 0;
  double sigma0 = 0.0;
  double rms_px = 0.0;  ///< As `CameraResult::rms_px`, over every camera.
  std::string termination;
};

struct BoardCalibration {
  targets::CalibrationBoard board;
  CalibrationOptions options;
  std::vector<CameraResult> cameras;
  std::optional<RigResult> rig;
  std::vector<std::string> warnings;
};

/// Calibrates each camera of `views` and, with two or more (and `options.rig`), the rig; see the
/// file comment. A camera whose board was found in fewer than 3 views is a `GeometryError`;
/// options out of range an `InvalidArgumentError`; the adjustment's errors pass through.
/// Progress: "calibration" per camera, and the adjustments' own stages.
RTCAL_EXPORT BoardCalibration CalibrateCameras(const targets::CalibrationBoard& board,
                                               const std::vector<CameraViews>& views,
                                               const CalibrationOptions& options = {},
                                               const Reporter& reporter = {});

/// The report: board, options, per camera the parameter table (value, a-posteriori σ, in the
/// camera file's units and in OpenCV's pixels), correlations above 0.9, σ0 and the global test,
/// per-image RMS, the snooped observations, the residual figure; the rig's relative poses.
RTCAL_EXPORT report::Document CalibrationReport(const BoardCalibration& calibration);

/// The residual figure (SVG): per camera the residuals' radial and tangential components against
/// the distance from the principal point, and the histogram of the w-test statistics.
RTCAL_EXPORT std::string CalibrationResidualSvg(const BoardCalibration& calibration);

/// Writes into `directory` (existing; a command passes the temporary folder of
/// `rtcal::WriteOutputDirectory`): `<id>.yaml` (rtcal camera) and `<id>-opencv.yaml` (OpenCV
/// FileStorage) per camera, `rig.yaml` when there is a rig, report.md, report.html and
/// residuals.svg. A camera with shear (B2 ≠ 0, model brown+affinity) gets no OpenCV file, whose
/// model lacks it (the report says so). Returns the paths written. Throws `OutputError`.
RTCAL_EXPORT std::vector<std::filesystem::path> WriteCalibrationFiles(
    const BoardCalibration& calibration, const std::filesystem::path& directory);

}  // namespace rtcal::calibrate
