// Camera calibration from board photographs: detection, OpenCV's start values, the two
// self-calibrating adjustments per camera, and the rig (rig_adjustment.h).

#include "rtcal/calibrate/board_calibration.h"

#include <array>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/statistics.h"
#include "rtcal/targets/grey_image.h"

#include "rig_adjustment.h"

namespace rtcal::calibrate {
namespace {

using Model = camera::CollinearityModel;
namespace fs = std::filesystem;

// OpenCV's start: the camera matrix from the views' homographies (unit aspect), then each view's
// pose by PnP without distortion.
struct StartValues {
  camera::OpenCvIntrinsics intrinsics;
  std::vector<Rigid3d> cam_from_board;  // per used view
};

StartValues OpenCvStart(const targets::CalibrationBoard& board, const CameraViews& camera,
                        const std::vector<int>& used) {
  std::vector<std::vector<cv::Point3f>> object(used.size());
  std::vector<std::vector<cv::Point2f>> image(used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    const targets::BoardDetection& d = camera.views[used[k]].detection;
    for (std::size_t i = 0; i < d.corners.size(); ++i) {
      const Eigen::Vector3d x = board.CornerInBoard(d.corners[i]);
      object[k].emplace_back(x.x(), x.y(), x.z());
      image[k].emplace_back(d.pixels[i].x(), d.pixels[i].y());
    }
  }
  const cv::Mat k =
      cv::initCameraMatrix2D(object, image, cv::Size(camera.width_px, camera.height_px), 1.0);
  StartValues start;
  start.intrinsics.fx_px = k.at<double>(0, 0);
  start.intrinsics.fy_px = k.at<double>(1, 1);
  start.intrinsics.cx_px = k.at<double>(0, 2);
  start.intrinsics.cy_px = k.at<double>(1, 2);
  for (std::size_t v = 0; v < used.size(); ++v) {
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object[v], image[v], k, cv::noArray(), rvec, tvec)) {
      throw GeometryError(fmt::format("camera {}: no start pose for view {}", camera.id,
                                      camera.views[used[v]].image_id));
    }
    const Eigen::Vector3d r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
    const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    start.cam_from_board.push_back({RotationFromVector(r), t});
  }
  return start;
}

adjust::Network CameraNetwork(const targets::CalibrationBoard& board, const CameraViews& camera,
                              const std::vector<int>& used, const Model& model,
                              const std::vector<Rigid3d>& poses,
                              const camera::DigitalSensor& sensor,
                              const std::vector<Model::Parameter>& free, double sigma_px) {
  adjust::Network network;
  network.cameras.push_back({camera.id, model, free});
  std::set<int> seen;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const BoardView& view = camera.views[used[k]];
    network.images.push_back({view.image_id, camera.id, poses[k]});
    for (std::size_t i = 0; i < view.detection.corners.size(); ++i) {
      const int corner = view.detection.corners[i];
      seen.insert(corner);
      network.image_points.push_back(adjust::ImagePointFromPixels(
          view.image_id, board.CornerId(corner), view.detection.pixels[i], sigma_px, sensor));
    }
  }
  for (int corner : seen) {
    network.points.push_back({board.CornerId(corner), board.CornerInBoard(corner)});
    // The board's coordinates define the object space: held fixed.
    network.control.push_back(
        {board.CornerId(corner), board.CornerInBoard(corner), Eigen::Vector3d::Zero()});
  }
  return network;
}

double Square(double x) { return x * x; }

Model ScaledModel(const Model& model, double s) {
  const auto scale = ParameterScale(s);
  Model::ParameterVector p = model.parameters();
  for (int i = 0; i < Model::kNumParameters; ++i) p[i] *= scale[i];
  return Model(p);
}

// The adjustment ran in working image-plane units (the format's half diagonal is 1 m): with the
// sensor's real pitch of a few micrometres the distortion terms' Jacobian columns are of order
// r⁷ ≈ 10⁻¹⁹ m, below what the minimiser's Jacobi scaling, 1/(1 + √N_ii), can lift, and K3 would
// barely move from its start. The collinearity model is homogeneous in the image-plane unit, so
// the solution converts exactly: lengths × s, K_n × s⁻²ⁿ, P × s⁻¹, the covariance alike; the
// poses, w-tests, redundancies and σ0 do not change.
void ScaleImagePlane(double s, adjust::Network* network, adjust::AdjustmentResult* result) {
  for (adjust::ImagePointObservation& o : network->image_points) {
    o.point_in_image_m *= s;
    o.sigma_m *= s;
  }
  network->cameras[0].model = ScaledModel(network->cameras[0].model, s);
  adjust::AdjustedCamera& camera = result->cameras[0];
  camera.model = ScaledModel(camera.model, s);
  const auto scale = ParameterScale(s);
  Eigen::VectorXd d(static_cast<int>(camera.free_parameters.size()));
  for (int i = 0; i < d.size(); ++i) d[i] = scale[camera.free_parameters[i]];
  if (camera.covariance.size() > 0)
    camera.covariance = d.asDiagonal() * camera.covariance * d.asDiagonal();
  for (adjust::Residual& r : result->residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    r.residual *= s;
    r.sigma *= s;
    r.minimal_detectable_blunder *= s;
  }
}

// σ0 of an adjustment as its inliers give it: 1.4826 × the median |w| of the image points (w
// has unit variance when the sigmas are right). The adjustment's own σ0 counts the blunders the
// snooping is still to remove; with it as the sigma, σ0 after the snooping would come out well
// below 1 and the χ² test reject every calibration.
double RobustSigma0(const adjust::AdjustmentResult& adjustment) {
  std::vector<double> w;
  for (const adjust::Residual& r : adjustment.residuals) {
    if (r.kind == adjust::ObservationKind::kImagePoint && r.redundancy > 1e-6)
      w.push_back(r.standardised);
  }
  const double robust = RobustSigma(std::move(w));
  return robust > 0 ? robust : adjustment.statistics.sigma0;
}

CameraResult CalibrateOne(const targets::CalibrationBoard& board, const CameraViews& camera,
                          const CalibrationOptions& options, const Reporter& reporter) {
  std::vector<int> used;
  for (std::size_t v = 0; v < camera.views.size(); ++v) {
    if (camera.views[v].detection.corners.size() >= 4) used.push_back(static_cast<int>(v));
  }
  if (used.size() < 3) {
    throw GeometryError(
        fmt::format("camera {}: the board was found in {} of {} photographs, a calibration needs 3",
                    camera.id, used.size(), camera.views.size()));
  }
  const camera::DigitalSensor user_sensor(camera.width_px, camera.height_px, options.pixel_pitch_m,
                                          options.pixel_pitch_m);
  const double working_pitch = 2.0 / std::hypot(camera.width_px, camera.height_px);
  const camera::DigitalSensor sensor(camera.width_px, camera.height_px, working_pitch,
                                     working_pitch);
  const StartValues start = OpenCvStart(board, camera, used);
  const Model start_model = camera::ModelFromOpenCvIntrinsics(start.intrinsics, sensor);
  const std::vector<Model::Parameter> free = FreeParameters(options.model);

  adjust::AdjustmentOptions adjustment;
  adjustment.datum.kind = adjust::DatumKind::kControl;
  adjustment.num_threads = 1;
  const adjust::AdjustmentResult first =
      adjust::AdjustBundle(CameraNetwork(board, camera, used, start_model, start.cam_from_board,
                                         sensor, free, options.sigma_px),
                           adjustment, reporter);
  CameraResult result;
  result.id = camera.id;
  result.sigma_px = options.sigma_px * RobustSigma0(first);
  std::vector<Rigid3d> poses;
  for (const adjust::AdjustedImage& image : first.images) poses.push_back(image.cam_from_world);
  adjustment.data_snooping.enabled = options.data_snooping;
  adjustment.data_snooping.alpha = options.snooping_alpha;
  result.network = CameraNetwork(board, camera, used, first.cameras[0].model, poses, sensor, free,
                                 result.sigma_px);
  result.adjustment = adjust::AdjustBundle(result.network, adjustment, reporter);
  result.view_of_image = used;
  ScaleImagePlane(options.pixel_pitch_m / working_pitch, &result.network, &result.adjustment);

  camera::CameraCalibration& c = result.calibration;
  c.name = camera.id;
  c.description = fmt::format("calibrated by rtcal_ba calibrate from {} photographs of board {}",
                              used.size(), board.name);
  c.kind = camera::CameraKind::kDigital;
  c.model = result.adjustment.cameras[0].model;
  c.interior_status = camera::ValueStatus::kCalibrated;
  c.distortion_status = camera::ValueStatus::kCalibrated;
  c.sensor = user_sensor;

  // Per image: the residuals of the observations kept, in pixels.
  std::vector<double> sum(camera.views.size(), 0.0);
  std::vector<int> count(camera.views.size(), 0);
  std::map<std::string, int> view_of;
  for (std::size_t k = 0; k < used.size(); ++k) view_of[camera.views[used[k]].image_id] = used[k];
  double total = 0.0;
  int points = 0;
  for (const adjust::Residual& r : result.adjustment.residuals) {
    if (r.kind != adjust::ObservationKind::kImagePoint) continue;
    const int v = view_of.at(result.network.image_points[r.index].image_id);
    const double px = r.residual / options.pixel_pitch_m;
    sum[v] += Square(px);
    total += Square(px);
    if (r.component == 0) {
      ++count[v];
      ++points;
    }
  }
  result.rms_px = points > 0 ? std::sqrt(total / points) : 0.0;
  for (std::size_t v = 0; v < camera.views.size(); ++v) {
    ImageSummary s;
    s.id = camera.views[v].image_id;
    s.found = camera.views[v].detection.found();
    s.corners = static_cast<int>(camera.views[v].detection.corners.size());
    s.used = count[v];
    s.rms_px = count[v] > 0 ? std::sqrt(sum[v] / count[v]) : 0.0;
    result.images.push_back(s);
  }
  return result;
}

}  // namespace

const char* CalibrationModelName(CalibrationModel model) noexcept {
  static constexpr const char* kNames[] = {"brown", "brown+aspect", "brown+affinity"};
  return EnumName<CalibrationModel::kBrownAffinity>(kNames, model, "brown");
}

CalibrationModel ParseCalibrationModel(const std::string& text, const std::string& what) {
  for (CalibrationModel m : {CalibrationModel::kBrown, CalibrationModel::kBrownAspect,
                             CalibrationModel::kBrownAffinity}) {
    if (text == CalibrationModelName(m)) return m;
  }
  throw InvalidArgumentError(what, "brown, brown+aspect or brown+affinity", "'" + text + "'");
}

std::vector<Model::Parameter> FreeParameters(CalibrationModel model) {
  std::vector<Model::Parameter> free{Model::kC,  Model::kX0, Model::kY0, Model::kK1,
                                     Model::kK2, Model::kK3, Model::kP1, Model::kP2};
  if (model != CalibrationModel::kBrown) free.push_back(Model::kB1);
  if (model == CalibrationModel::kBrownAffinity) free.push_back(Model::kB2);
  return free;
}

Eigen::VectorXd CameraResult::StandardErrors() const {
  return adjustment.cameras.at(0).StandardErrors() * adjustment.statistics.sigma0;
}

std::vector<CameraViews> DetectBoardViews(const targets::CalibrationBoard& board,
                                          const std::vector<CameraPhotographs>& cameras,
                                          const Reporter& reporter,
                                          std::vector<std::string>* warnings) {
  std::vector<CameraViews> out;
  std::int64_t total = 0, done = 0;
  for (const CameraPhotographs& c : cameras) total += static_cast<std::int64_t>(c.images.size());
  for (const CameraPhotographs& c : cameras) {
    CameraViews camera;
    camera.id = c.id;
    std::set<std::string> ids;
    for (const fs::path& path : c.images) {
      BoardView view;
      view.path = path.string();
      view.image_id = path.stem().string();
      for (int n = 2; !ids.insert(view.image_id).second; ++n) {
        view.image_id = fmt::format("{}-{}", path.stem().string(), n);
      }
      reporter.Report({"board detection", ++done, total, view.path});
      targets::GreyImage image;
      try {
        image = targets::ReadGreyImage(path);
      } catch (const InputError& e) {
        Warn(reporter, warnings,
             fmt::format("camera {}: {} left out: {}", c.id, view.path, e.what()));
        camera.views.push_back(std::move(view));
        continue;
      }
      if (camera.width_px == 0) {
        camera.width_px = image.width_px;
        camera.height_px = image.height_px;
      }
      if (image.width_px != camera.width_px || image.height_px != camera.height_px) {
        Warn(reporter, warnings,
             fmt::format("camera {}: {} left out: {} × {} pixels, the camera's are {} × {}", c.id,
                         view.path, image.width_px, image.height_px, camera.width_px,
                         camera.height_px));
      } else {
        view.detection = targets::DetectBoard(image, board);
        if (!view.detection.found()) {
          Warn(reporter, warnings,
               fmt::format("camera {}: board {} not found in {}", c.id, board.name, view.path));
        }
      }
      camera.views.push_back(std::move(view));
    }
    out.push_back(std::move(camera));
  }
  return out;
}

BoardCalibration CalibrateCameras(const targets::CalibrationBoard& board,
                                  const std::vector<CameraViews>& views,
                                  const CalibrationOptions& options, const Reporter& reporter) {
  if (!(options.pixel_pitch_m > 0) || !std::isfinite(options.pixel_pitch_m)) {
    throw InvalidArgumentError("pixel_pitch_m", "finite and > 0",
                               fmt::format("{}", options.pixel_pitch_m));
  }
  if (!(options.sigma_px > 0) || !std::isfinite(options.sigma_px)) {
    throw InvalidArgumentError("sigma_px", "finite and > 0", fmt::format("{}", options.sigma_px));
  }
  if (views.empty()) throw InvalidArgumentError("cameras", "at least one", "none");
  std::set<std::string> ids;
  for (const CameraViews& c : views) {
    if (!ids.insert(c.id).second) throw InvalidArgumentError("camera id", "unique", c.id);
  }
  BoardCalibration out;
  out.board = board;
  out.options = options;
  const auto steps = static_cast<std::int64_t>(views.size()) + (views.size() > 1 ? 1 : 0);
  for (std::size_t i = 0; i < views.size(); ++i) {
    reporter.Report({"calibration", static_cast<std::int64_t>(i), steps, views[i].id});
    out.cameras.push_back(CalibrateOne(board, views[i], options, reporter));
  }
  if (views.size() > 1 && options.rig) {
    // The rig pairs photograph k of every camera as exposure k: lists of different lengths
    // would pair the photographs of different exposures from the first gap on.
    for (const CameraViews& v : views) {
      if (v.views.size() != views[0].views.size()) {
        throw InvalidArgumentError(fmt::format("camera {} photographs (for the rig)", v.id),
                                   fmt::format("as many as camera {} has ({}), paired by position",
                                               views[0].id, views[0].views.size()),
                                   std::to_string(v.views.size()));
      }
    }
    reporter.Report({"calibration", steps - 1, steps, "rig"});
    out.rig = AdjustRig(views, out.cameras, &out.warnings, reporter);
  }
  reporter.Report({"calibration", steps, steps, "done"});
  return out;
}

std::array<double, Model::kNumParameters> ParameterScale(double s) {
  std::array<double, Model::kNumParameters> scale{};
  for (int i = 0; i < Model::kNumParameters; ++i)
    scale[i] = std::pow(s, Model::PowerOfLength(static_cast<Model::Parameter>(i)));
  return scale;
}

void Warn(const Reporter& reporter, std::vector<std::string>* warnings, const std::string& text) {
  reporter.Log(LogLevel::kWarning, text);
  if (warnings != nullptr) warnings->push_back(text);
}

}  // namespace rtcal::calibrate
