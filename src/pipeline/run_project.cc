#include "rtcal/pipeline/run_project.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/find_by.h"
#include "rtcal/orient/absolute_orientation.h"
#include "rtcal/targets/dot_detector.h"
#include "rtcal/targets/image_targets.h"

namespace rtcal::pipeline {
namespace {

using adjust::kFreeAxis;

constexpr int kStages = 4;

// Reports the start of a stage; false when the caller asked to stop.
bool BeginStage(const Reporter& reporter, int index, std::string_view name) {
  reporter.Log(LogLevel::kInfo, fmt::format("stage {}/{}: {}", index + 1, kStages, name));
  return reporter.Report({"project", index, kStages, name}) == ProgressAction::kContinue;
}

void Warn(std::vector<std::string>& warnings, const Reporter& reporter, std::string text) {
  reporter.Log(LogLevel::kWarning, text);
  warnings.push_back(std::move(text));
}

// The camera of `image`. RunProject takes hand-built projects too: what ReadProject checks is
// checked again here, so that a wrong one is an error, not an out-of-range lookup.
const io::ProjectCamera& CameraOf(const io::Project& project, const io::ProjectImage& image) {
  const io::ProjectCamera* camera =
      FindBy(project.cameras, &io::ProjectCamera::id, image.camera_id);
  if (!camera) {
    throw InvalidArgumentError(fmt::format("image {} camera", image.id),
                               "one of the project's cameras", "'" + image.camera_id + "'");
  }
  return *camera;
}

}  // namespace

bool HasPhotographs(const io::Project& project) {
  return std::any_of(project.images.begin(), project.images.end(),
                     [](const io::ProjectImage& i) { return !i.image_path.empty(); });
}

namespace {

// A photograph kept, its detections, and whether its points take their own sigmas.
struct KeptPhotograph {
  std::size_t image = 0;  // in the new project's images
  const PhotographDetections* detections = nullptr;
  bool own_sigmas = true;
};

// A point measured in a photograph, with its own sigma unless the image gives one for all.
io::ImagePointRecord PhotographPoint(const std::string& id, const Eigen::Vector2d& pixel,
                                     double sigma_px, bool own_sigma) {
  io::ImagePointRecord record{id, pixel, std::nullopt};
  if (own_sigma) record.sigma = sigma_px;
  return record;
}

// The dots of the kept photographs matched (measure::MeasureAutomatically), corrected for
// eccentricity and added to their images' points; false when the reporter asked to stop.
bool MatchDots(const std::vector<KeptPhotograph>& photographs, const DetectionCameras& models,
               const Reporter& reporter, PhotographMeasurement& measured) {
  io::Project& project = measured.project;
  const targets::TargetField& field = *project.targets;
  std::vector<measure::MeasureImage> inputs;
  for (const KeptPhotograph& kept : photographs) {
    const io::ProjectImage& image = project.images[kept.image];
    const io::ProjectCamera& camera = CameraOf(project, image);
    if (!camera.calibration.sensor) {
      throw InvalidArgumentError(fmt::format("image {} camera", image.id),
                                 "a digital camera (with a sensor) for its dots",
                                 "'" + image.camera_id + "'");
    }
    measure::MeasureImage in;
    in.id = image.id;
    const auto given = models.find(camera.id);
    in.model = given != models.end() ? given->second : camera.calibration.model;
    in.sensor = *camera.calibration.sensor;
    for (const auto& m : kept.detections->targets.points)
      in.coded.push_back({m.point_id, m.pixel, m.sigma_px > 0 ? m.sigma_px : 0.1});
    in.tag_quads_px = kept.detections->targets.tag_quads_px;
    in.dots = kept.detections->dots.dots;
    inputs.push_back(std::move(in));
  }
  std::vector<targets::KnownPoint> known = field.KnownPoints();
  std::set<std::string> known_ids;
  for (const auto& k : known) known_ids.insert(k.id);
  for (const auto& c : project.control) {
    if (known_ids.insert(c.control.point_id).second)
      known.push_back({c.control.point_id, c.control.point_in_world});
  }
  measure::MatchingOptions options;
  options.point_name = field.dots->point_name;
  measure::AutomaticMeasurement m;
  try {
    m = measure::MeasureAutomatically(inputs, known, options, reporter);
  } catch (const GeometryError& e) {
    // The coded targets orient nothing the dots could be matched in; the coded points stay.
    Warn(measured.warnings, reporter,
         fmt::format("dots not matched: {}; the photographs keep their coded targets", e.what()));
    return true;
  }
  if (m.cancelled) return false;
  for (const auto& w : m.warnings) Warn(measured.warnings, reporter, w);
  // A dot given the name of a coded or control point would silently become that point.
  std::set<std::string> taken = known_ids;
  for (const measure::MeasureImage& in : inputs)
    for (const measure::CodedPoint& c : in.coded) taken.insert(c.point_id);
  for (const auto& [name, position] : m.points_in_world) {
    if (taken.count(name)) {
      throw InputError(fmt::format("matched dot {} has the name of a coded target's or control "
                                   "point; give the dots a pattern of their own",
                                   name),
                       {field.path.string(), 0, 0, "dots.point_name"});
    }
  }
  const measure::EccentricityCorrection eccentricity =
      measure::CorrectEccentricity(inputs, m, field.dots->diameter_m);
  DotMeasurementSummary summary;
  for (std::size_t k = 0; k < photographs.size(); ++k) {
    io::ProjectImage& image = project.images[photographs[k].image];
    const measure::ImageMatches& matches = m.images[k];
    for (std::size_t j = 0; j < matches.points.size(); ++j) {
      image.points.push_back(
          PhotographPoint(matches.points[j].point_id, eccentricity.corrected_px[k][j],
                          matches.points[j].sigma_px, photographs[k].own_sigmas));
    }
    reporter.Log(LogLevel::kInfo,
                 fmt::format("  image {}: {} dots, {} matched, {} ambiguous, {} near tags",
                             image.id, matches.dots_found, matches.matched, matches.ambiguous,
                             matches.dots_near_tags));
    summary.images.push_back(matches);
    summary.images.back().points.clear();
    summary.images.back().blobs_rejected =
        static_cast<int>(photographs[k].detections->dots.rejected.size());
  }
  summary.points = static_cast<int>(m.points_in_world.size());
  summary.eccentricity_rms_px = eccentricity.rms_px;
  summary.eccentricity_largest_px = eccentricity.largest_px;
  summary.eccentricity_corrected = eccentricity.corrected;
  summary.eccentricity_skipped = eccentricity.skipped;
  measured.dots = std::move(summary);
  return true;
}

// What cannot be used is left out and the run goes on: an image without points cannot be
// oriented, and a point that one image sees and no control holds would make the network
// undetermined. `unread` gives why a photograph without detections has none.
PhotographMeasurement Assemble(const io::Project& input,
                               const std::vector<PhotographDetections>& detections,
                               const std::map<std::string, std::string>& unread,
                               const DetectionCameras& models, const Reporter& reporter) {
  PhotographMeasurement measured;
  measured.project = input;
  io::Project& project = measured.project;
  const targets::TargetField& field = *project.targets;
  std::map<std::string, const PhotographDetections*> by_image;
  for (const auto& d : detections) by_image[d.image_id] = &d;
  std::vector<io::ProjectImage> kept;
  std::vector<KeptPhotograph> photographs;
  for (std::size_t i = 0; i < project.images.size(); ++i) {
    io::ProjectImage image = project.images[i];
    if (image.image_path.empty()) {
      kept.push_back(std::move(image));
      continue;
    }
    const std::string name = fmt::format("image {} ({})", image.id, image.image_path.string());
    const auto it = by_image.find(image.id);
    if (it == by_image.end()) {
      const auto why = unread.find(image.id);
      Warn(measured.warnings, reporter,
           fmt::format("{}: {}; left out", name,
                       why != unread.end() ? why->second : "no detections"));
      continue;
    }
    const targets::ImageTargets& found = it->second->targets;
    for (const auto& w : found.warnings)
      Warn(measured.warnings, reporter, fmt::format("{}: {}", name, w));
    const bool own_sigmas = !(image.sigma > 0);
    for (const auto& m : found.points)
      image.points.push_back(PhotographPoint(m.point_id, m.pixel, m.sigma_px, own_sigmas));
    reporter.Log(LogLevel::kInfo, fmt::format("  {}: {} tags, {} points", name, found.tags_detected,
                                              image.points.size()));
    if (image.points.empty()) {
      Warn(measured.warnings, reporter,
           fmt::format("{}: no target points measured; left out", name));
      continue;
    }
    if (!(image.sigma > 0)) image.sigma = 1.0;  // unused: every point has its own sigma
    photographs.push_back({kept.size(), it->second, own_sigmas});
    kept.push_back(std::move(image));
  }
  project.images = std::move(kept);
  if (field.dots && !photographs.empty() && !MatchDots(photographs, models, reporter, measured)) {
    measured.cancelled = true;
    return measured;
  }

  std::map<std::string, int> seen;
  for (const auto& image : project.images)
    for (const auto& p : image.points) ++seen[p.point_id];
  std::set<std::string> in_control;
  for (const auto& c : project.control) in_control.insert(c.control.point_id);
  for (const targets::KnownPoint& known : field.KnownPoints()) {
    // Known points no photograph sees would only be unknowns that nothing but control fixes.
    if (in_control.count(known.id) || !seen.count(known.id)) continue;
    io::ProjectControlPoint control;
    control.control = {known.id, known.position_m, Eigen::Vector3d::Constant(field.sigma_m)};
    project.control.push_back(control);
    in_control.insert(known.id);
  }
  // Seen in two photographs or held by control.
  const auto measured_point = [&](const std::string& id) {
    return seen[id] > 1 || in_control.count(id) > 0;
  };
  for (auto& image : project.images) {
    auto& points = image.points;
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const io::ImagePointRecord& p) {
                                  if (measured_point(p.point_id)) return false;
                                  Warn(measured.warnings, reporter,
                                       fmt::format("point {} is seen in image {} only and has no "
                                                   "control; left out",
                                                   p.point_id, image.id));
                                  return true;
                                }),
                 points.end());
  }
  // Scale bars: distances between points the photographs measure.
  for (const targets::ScaleBar& bar : field.scale_bars) {
    if (!measured_point(bar.from) || !measured_point(bar.to)) {
      Warn(measured.warnings, reporter,
           fmt::format("scale bar {}–{}: an end is not measured in two photographs; left out",
                       bar.from, bar.to));
      continue;
    }
    project.distances.push_back({bar.from, bar.to, bar.length_m, bar.sigma_m});
  }
  if (project.images.empty()) {
    throw InputError("none of the project's photographs gave target measurements",
                     {project.path.string(), 0, 0, "images"});
  }
  return measured;
}

void RequireTargets(const io::Project& project) {
  if (!project.targets) {
    throw InvalidArgumentError("project targets", "a target definition for its photographs",
                               "none");
  }
}

}  // namespace

PhotographMeasurement MeasureDetections(const io::Project& project,
                                        const std::vector<PhotographDetections>& detections,
                                        const Reporter& reporter) {
  RequireTargets(project);
  return Assemble(project, detections, {}, {}, reporter);
}

PhotographMeasurement MeasurePhotographs(const io::Project& input, const Reporter& reporter,
                                         const DetectionCameras& detection_cameras) {
  RequireTargets(input);
  const targets::TargetField& field = *input.targets;
  // One detector per camera: it fits the tags' edges where the camera's distortion is removed.
  std::map<std::string, targets::TagDetector> detectors;
  for (const io::ProjectCamera& camera : input.cameras) {
    targets::TagDetectorOptions options;
    options.family = field.family;
    if (camera.calibration.sensor) {
      const auto given = detection_cameras.find(camera.id);
      options.camera = targets::DetectorCamera{
          given != detection_cameras.end() ? given->second : camera.calibration.model,
          *camera.calibration.sensor};
    }
    detectors.emplace(camera.id, targets::TagDetector(options));
  }
  std::vector<PhotographDetections> detections;
  std::map<std::string, std::string> unread;
  const auto total = static_cast<std::int64_t>(input.images.size());
  // A cancel stops before the stages, like one during any stage (run_project.h).
  const auto cancelled = [&] {
    PhotographMeasurement out;
    out.project = input;
    out.cancelled = true;
    return out;
  };
  for (std::size_t i = 0; i < input.images.size(); ++i) {
    const io::ProjectImage& image = input.images[i];
    if (reporter.Report({"target detection", static_cast<std::int64_t>(i), total, image.id}) ==
        ProgressAction::kCancel) {
      return cancelled();
    }
    if (image.image_path.empty()) continue;
    // Every camera has its detector (above); CameraOf refuses an image of no camera.
    const targets::TagDetector& detector = detectors.at(CameraOf(input, image).id);
    try {
      const targets::GreyImage grey = targets::ReadGreyImage(image.image_path);
      PhotographDetections found;
      found.image_id = image.id;
      found.targets = targets::MeasureTargets(grey, field, detector);
      if (field.dots) {
        if (reporter.Report({"dot detection", static_cast<std::int64_t>(i), total, image.id}) ==
            ProgressAction::kCancel) {
          return cancelled();
        }
        found.dots = targets::DetectDots(grey, field.dots->detector);
      }
      detections.push_back(std::move(found));
    } catch (const InputError& e) {
      unread[image.id] = e.problem();
    }
  }
  return Assemble(input, detections, unread, detection_cameras, reporter);
}

namespace {

// Stage 1: every image's measurements in the image frame (metres), with their sigmas.
std::vector<adjust::ImagePointObservation> ReduceImages(const io::Project& project,
                                                        ProjectRun& run) {
  std::vector<adjust::ImagePointObservation> observations;
  std::size_t measurements = 0;
  for (const auto& image : project.images) measurements += image.points.size();
  observations.reserve(measurements);
  for (const auto& image : project.images) {
    // As for the camera (CameraOf), a frame without its calibration section is an error, not an
    // empty optional.
    const camera::CameraCalibration& calibration = CameraOf(project, image).calibration;
    if (image.frame == io::MeasurementFrame::kComparator && !calibration.plate) {
      throw InvalidArgumentError(fmt::format("image {} frame", image.id),
                                 "comparator only for a plate camera", "a digital camera");
    }
    if (image.frame == io::MeasurementFrame::kPixels && !calibration.sensor) {
      throw InvalidArgumentError(fmt::format("image {} frame", image.id),
                                 "pixels only for a digital camera", "a plate camera");
    }
    ImageReduction reduction;
    reduction.image_id = image.id;
    reduction.frame = image.frame;
    double sigma_scale = 1.0;  // measurement unit → image-frame metres
    std::function<Eigen::Vector2d(const Eigen::Vector2d&)> to_image =
        [](const Eigen::Vector2d& xy) { return xy; };
    switch (image.frame) {
      case io::MeasurementFrame::kComparator: {
        camera::InteriorOrientationOptions options = calibration.FiducialOptions();
        options.transform = image.fiducial_transform;
        options.measurement_source = image.fiducials_path.string();
        reduction.fiducial_fit = camera::InteriorOrientation::Fit(calibration.plate->fiducials,
                                                                  image.fiducials, options);
        const camera::InteriorOrientation& fit = *reduction.fiducial_fit;
        to_image = [&fit](const Eigen::Vector2d& xy) { return fit.ImageFromComparator(xy); };
        // The sigma of a comparator reading maps with the transformation's mean scale.
        sigma_scale =
            std::sqrt(std::abs(fit.image_from_comparator().topLeftCorner<2, 2>().determinant()));
        break;
      }
      case io::MeasurementFrame::kPixels: {
        const camera::DigitalSensor& sensor = *calibration.sensor;
        to_image = [&sensor](const Eigen::Vector2d& xy) { return sensor.ImageFromPixel(xy); };
        sigma_scale = sensor.mean_pitch_m();
        break;
      }
      case io::MeasurementFrame::kImage:
        break;
    }
    // A point far outside the image area is a wrong unit or frame, not a measurement: refused at
    // its line here rather than found later as a rank defect (coordinates ×1000 once read as "rank
    // defect of 3 … rotation about camera y"). The margin (half the area again on every side)
    // leaves room for a principal point off centre and a plate laid off its nominal position.
    constexpr double kAreaMargin = 2.0;
    const Eigen::Vector2d area_m = calibration.format_size_m();
    for (const auto& point : image.points) {
      const Eigen::Vector2d xy = to_image(point.xy);
      if (area_m.minCoeff() > 0.0 && (std::abs(xy.x()) > 0.5 * kAreaMargin * area_m.x() ||
                                      std::abs(xy.y()) > 0.5 * kAreaMargin * area_m.y())) {
        throw InputError(
            fmt::format("point '{}' lies at ({:.6g}, {:.6g}) mm in the image frame, far outside "
                        "the {:.6g} × {:.6g} mm image area of camera '{}': a wrong unit or frame?",
                        point.point_id, xy.x() * 1e3, xy.y() * 1e3, area_m.x() * 1e3,
                        area_m.y() * 1e3, image.camera_id),
            {image.measurements_path.string(), point.line, 0, "point"});
      }
      observations.push_back(
          {image.id, point.point_id, xy, point.sigma.value_or(image.sigma) * sigma_scale});
    }
    run.interior.push_back(std::move(reduction));
  }
  return observations;
}

orient::ControlPoint StartControl(const adjust::ControlPoint& c, bool* usable) {
  // Fixed axes get a small sigma: the start only needs them as heavily weighted.
  constexpr double kHeld = 1e-4;
  orient::ControlPoint out;
  out.id = c.point_id;
  out.point_in_world = c.point_in_world;
  for (int k = 0; k < 3; ++k) out.sigma_m[k] = c.sigma_m[k] == 0.0 ? kHeld : c.sigma_m[k];
  const bool x = c.sigma_m.x() != kFreeAxis, y = c.sigma_m.y() != kFreeAxis,
             z = c.sigma_m.z() != kFreeAxis;
  *usable = !c.check_only && ((x && y) || z);
  out.kind = x && y && z ? orient::ControlKind::kFull
             : x && y    ? orient::ControlKind::kPlan
                         : orient::ControlKind::kHeight;
  for (int k = 0; k < 3; ++k)
    if (out.sigma_m[k] == kFreeAxis) out.sigma_m[k] = 1.0;
  return out;
}

// Stage 2: start values of every image and point. The initialisation works from the fully
// controlled points; when it can only build a model frame (the 1959 case: rim levelling, a
// taped distance and plan control), the model is taken into the world by an absolute
// orientation from whatever partial control and distances the project has. False: cancelled.
bool InitialOrientation(const io::Project& project,
                        const std::vector<adjust::ImagePointObservation>& observations,
                        ProjectRun& run, const Reporter& reporter) {
  std::map<std::string, camera::CollinearityModel> models;
  for (const auto& c : project.cameras) models[c.id] = c.calibration.model;
  std::vector<orient::NetworkImage> images;
  std::map<std::string, std::size_t> image_index;
  for (const auto& image : project.images) {
    image_index[image.id] = images.size();
    images.push_back({image.id, models.at(image.camera_id), {}});
  }
  for (const auto& o : observations) {
    images[image_index.at(o.image_id)].measurements.push_back(
        {o.point_id, {o.point_in_image_m, o.sigma_m}});
  }
  std::vector<orient::NetworkControlPoint> full_control;
  for (const auto& c : project.control) {
    const auto& s = c.control.sigma_m;
    if (!c.control.check_only && s.x() != kFreeAxis && s.y() != kFreeAxis && s.z() != kFreeAxis)
      full_control.push_back({c.control.point_id, c.control.point_in_world});
  }
  run.initialisation = orient::InitialiseNetwork(images, full_control, reporter);
  auto& start = run.initialisation;
  if (start.cancelled) return false;
  if (!start.undetermined.empty()) {
    std::string list;
    for (const auto& u : start.undetermined) {
      list += fmt::format("\n  {} {}: {}",
                          u.kind == orient::Undetermined::Kind::kImage ? "image" : "point", u.id,
                          u.reason);
    }
    throw GeometryError(
        fmt::format("the initial orientation could not determine {} image(s) or point(s):{}",
                    start.undetermined.size(), list));
  }
  if (!start.model_frame_only) return true;

  bool any_control = false;
  orient::AbsoluteOrientationProblem problem;
  for (const auto& [id, point] : start.points_in_world) problem.model_points.push_back({id, point});
  for (const auto& c : project.control) {
    if (!start.points_in_world.count(c.control.point_id)) continue;
    bool usable = false;
    orient::ControlPoint control = StartControl(c.control, &usable);
    if (usable) problem.control.push_back(control);
    any_control |= usable;
  }
  for (const auto& d : project.distances) {
    if (start.points_in_world.count(d.point_a) && start.points_in_world.count(d.point_b))
      problem.distances.push_back({d.point_a, d.point_b, d.distance_m, d.sigma_m});
  }
  if (!any_control && problem.distances.empty()) {
    if (project.adjustment.datum.kind != adjust::DatumKind::kInnerConstraints) {
      Warn(run.warnings, reporter,
           "no control or distance reaches the model: the start values stay in the relative "
           "orientation's model frame");
    }
    return true;
  }
  // Which side of a levelled plane is up, when no full control says it: the side the cameras
  // are on (a reflector is photographed from in front of its concave side).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& [id, point] : start.points_in_world) centroid += point;
  centroid /= static_cast<double>(start.points_in_world.size());
  Eigen::Vector3d cameras_side = Eigen::Vector3d::Zero();
  for (const auto& [id, pose] : start.cam_from_world)
    cameras_side += pose.OriginOfBInA() - centroid;
  orient::AbsoluteOrientationOptions options;
  if (cameras_side.norm() > 0) options.up_hint_in_model = cameras_side.normalized();
  if (problem.distances.empty() && problem.control.size() < 3) {
    throw GeometryError(
        "the project's control cannot take the relative orientation's model into the world: "
        "it needs 3 full control points, or levelling/height control with a distance");
  }
  const orient::AbsoluteOrientationResult absolute = orient::OrientAbsolutely(problem, options);
  for (const auto& held : absolute.datum_defined) {
    reporter.Log(LogLevel::kInfo,
                 fmt::format("start values: {} held at a definition (the adjustment's control "
                             "fixes it)",
                             held));
  }
  const Similarity3d& world_from_model = absolute.world_from_model;
  for (auto& [id, point] : start.points_in_world) point = world_from_model * point;
  for (auto& [id, pose] : start.cam_from_world) pose = world_from_model.MapPose(pose);
  start.model_frame_only = false;
  return true;
}

adjust::Network BuildNetwork(const io::Project& project,
                             std::vector<adjust::ImagePointObservation> observations,
                             const orient::NetworkInitialisation& start) {
  adjust::Network network;
  for (const auto& c : project.cameras) {
    network.cameras.push_back({c.id, c.calibration.model, c.self_calibration});
  }
  for (const auto& image : project.images) {
    network.images.push_back({image.id, image.camera_id, start.cam_from_world.at(image.id)});
  }
  std::set<std::string> added;
  auto add_point = [&](const std::string& id, const Eigen::Vector3d& fallback) {
    if (!added.insert(id).second) return;
    const auto it = start.points_in_world.find(id);
    network.points.push_back({id, it != start.points_in_world.end() ? it->second : fallback});
  };
  for (const auto& o : observations) add_point(o.point_id, Eigen::Vector3d::Zero());
  for (const auto& c : project.control) {
    add_point(c.control.point_id, c.control.point_in_world);
    network.control.push_back(c.control);
  }
  network.image_points = std::move(observations);
  network.distances = project.distances;
  return network;
}

SurfaceStage AnalyseAdjustedSurface(const io::Project& project,
                                    const adjust::AdjustmentResult& adjustment,
                                    const Reporter& reporter) {
  const io::ProjectSurface& options = *project.surface;
  const std::set<std::string> excluded(options.exclude_points.begin(),
                                       options.exclude_points.end());
  SurfaceStage stage;
  std::vector<double> variances;
  for (const auto& p : adjustment.points) {
    if (excluded.count(p.id)) continue;
    MeasuredPoint point{p.id, p.point_in_world, std::nullopt};
    if (p.has_covariance) {
      point.covariance_m2 = p.covariance;
      variances.push_back(p.covariance.trace() / 3);
    }
    stage.points.push_back(std::move(point));
  }
  // A held control point has zero covariance: its coordinates define the datum, they are not a
  // measurement of the surface without error. It enters the fit with the median variance of the
  // adjusted points instead of an infinite weight.
  if (!variances.empty()) {
    std::nth_element(variances.begin(), variances.begin() + variances.size() / 2, variances.end());
    const double median = variances[variances.size() / 2];
    for (auto& point : stage.points) {
      if (!point.covariance_m2) continue;
      const double smallest =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(*point.covariance_m2).eigenvalues()[0];
      if (smallest < 1e-6 * median) *point.covariance_m2 += median * Eigen::Matrix3d::Identity();
    }
  }
  // The fits' passes over the points use the threads the adjustment was given.
  surface::SurfaceAnalysisOptions analysis = options.analysis;
  analysis.best_fit.num_threads = project.adjustment.num_threads;
  stage.analysis = surface::AnalyseSurface(stage.points, analysis, reporter);
  return stage;
}

// The stages into `run`, the photographs measured with `detection_cameras`; false when the
// reporter asked to stop. A run the photographs' second measurement will replace
// (`last_pass` false) stops after the adjustment: its surface analysis would be thrown away.
bool RunStagesOnce(const io::Project& input, const Reporter& reporter,
                   const DetectionCameras& detection_cameras, bool last_pass, ProjectRun& run) {
  if (HasPhotographs(input)) {
    PhotographMeasurement measured = MeasurePhotographs(input, reporter, detection_cameras);
    run.warnings = std::move(measured.warnings);
    if (measured.cancelled) return false;
    run.dot_measurement = std::move(measured.dots);
    run.measured_project = std::move(measured.project);
  }
  const io::Project& project = run.StagesProject(input);

  if (!BeginStage(reporter, 0, "interior orientation")) return false;
  std::vector<adjust::ImagePointObservation> observations = ReduceImages(project, run);
  for (const auto& r : run.interior) {
    if (r.fiducial_fit) {
      reporter.Log(LogLevel::kInfo,
                   fmt::format("  image {}: {} fiducial transformation, rms {:.1f} µm", r.image_id,
                               camera::FiducialTransformName(r.fiducial_fit->transform()),
                               r.fiducial_fit->rms_m() / kMicrometre));
    }
  }

  if (!BeginStage(reporter, 1, "initial orientation")) return false;
  if (!InitialOrientation(project, observations, run, reporter)) return false;
  run.network = BuildNetwork(project, std::move(observations), run.initialisation);

  if (!BeginStage(reporter, 2, "bundle adjustment")) return false;
  run.adjustment = adjust::AdjustBundle(run.network, project.adjustment, reporter);
  if (run.adjustment.solver.cancelled) return false;
  if (!run.adjustment.statistics.chi_square_passed) {
    Warn(run.warnings, reporter,
         fmt::format("the global χ² test rejects the a-priori sigmas (σ0 = {:.3f})",
                     run.adjustment.statistics.sigma0));
  }

  if (project.surface && last_pass) {
    if (!BeginStage(reporter, 3, "surface analysis")) return false;
    run.surface = AnalyseAdjustedSurface(project, run.adjustment, reporter);
    if (run.surface->analysis.cancelled) return false;
    for (const std::string& w : run.surface->analysis.warnings) {
      Warn(run.warnings, reporter, "surface analysis, " + w);
    }
  }
  reporter.Report({"project", kStages, kStages, "done"});
  return true;
}

// The cameras whose photographs are measured again after the adjustment: photographed, with
// their distortion (or affinity) self-calibrated, so that the adjustment knows it better than
// the calibration the photographs were first measured with.
std::set<std::string> CamerasToMeasureAgain(const io::Project& project) {
  using Model = camera::CollinearityModel;
  std::set<std::string> photographed;
  for (const io::ProjectImage& image : project.images)
    if (!image.image_path.empty()) photographed.insert(image.camera_id);
  std::set<std::string> ids;
  for (const io::ProjectCamera& camera : project.cameras) {
    if (photographed.count(camera.id) &&
        std::any_of(camera.self_calibration.begin(), camera.self_calibration.end(),
                    [](Model::Parameter p) { return p >= Model::kK1; })) {
      ids.insert(camera.id);
    }
  }
  return ids;
}

}  // namespace

ProjectRun RunProject(const io::Project& input, const Reporter& reporter) {
  // Photographs measured with a distortion the adjustment then estimates afresh (a calibration
  // from nominal values) are measured once more with the estimate, and the stages run again:
  // the tags' edges are then fitted where they are straight. Once is enough: what is left is
  // second order in the change of the distortion.
  const std::set<std::string> again = CamerasToMeasureAgain(input);
  ProjectRun run;
  run.cancelled = !RunStagesOnce(input, reporter, {}, again.empty(), run);
  if (run.cancelled || again.empty()) return run;
  DetectionCameras adjusted;
  for (const adjust::AdjustedCamera& camera : run.adjustment.cameras)
    if (again.count(camera.id)) adjusted[camera.id] = camera.model;
  reporter.Log(LogLevel::kInfo,
               "photographs measured again with the adjusted distortion of their cameras");
  ProjectRun second;
  second.cancelled = !RunStagesOnce(input, reporter, adjusted, true, second);
  return second;
}

}  // namespace rtcal::pipeline
