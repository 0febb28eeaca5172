#pragma once

/// \file
/// The main job: a calibration project run end to end, stage by stage. The project is never
/// changed; each stage returns its results —
///   0. for a project that lists photographs (io::ProjectImage::image_path): `MeasurePhotographs`,
///      which returns a new project whose images hold the points the photographs give, as if
///      measured by hand (`ProjectRun::measured_project`; the later stages run on it), and
///      measured again once the adjustment has estimated their cameras' distortion;
///   1. interior orientation of every plate from its fiducials (comparator → image frame), pixels
///      of digital cameras into the image frame;
///   2. initial orientation (`orient::InitialiseNetwork`: resection, or relative + absolute
///      orientation, then intersection);
///   3. the bundle adjustment with its statistics (`adjust::AdjustBundle`);
///   4. the surface analysis of the adjusted points, with their covariances (`surface::AnalyseSurface`).
/// Writing the outputs is the report module's job (rtcal/report/project_report.h).
///
///     const io::Project project = io::ReadProject("calib/ohio40/project.yaml");
///     const pipeline::ProjectRun run = pipeline::RunProject(project, reporter);
///     run.adjustment.statistics.sigma0;  run.surface->analysis.best_fit.paraboloid.focal_length_m;
///     report::WriteProjectReport(project, run, "out");
///
/// Progress: one `Progress` per stage (stage "project", done/total stages, the stage's name as
/// message) and the stages' own reports (the adjustment's iterations). Cancelling stops after the
/// stage that is running: `ProjectRun::cancelled` is set and the later stages are left empty.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/camera/interior_orientation.h"
#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/measure/automatic_measurement.h"
#include "rtcal/orient/network_initialisation.h"
#include "rtcal/surface/surface_analysis.h"
#include "rtcal/targets/image_targets.h"

namespace rtcal::pipeline {

/// Interior orientation of one image.
struct ImageReduction {
  std::string image_id;
  io::MeasurementFrame frame = io::MeasurementFrame::kImage;
  /// The fiducial fit of a comparator-measured plate; empty for the other frames.
  std::optional<camera::InteriorOrientation> fiducial_fit;
};

/// The surface stage: the adjusted reflector points (site frame, with covariances) and their
/// analysis.
struct SurfaceStage {
  MeasuredPoints points;
  surface::SurfaceAnalysis analysis;
};

/// The automatic measurement of a field with dots (targets::FieldDots), for the report: per
/// photograph its counts (`measure::ImageMatches` without the points, which are in the
/// project), and the size of the eccentricity correction.
struct DotMeasurementSummary {
  std::vector<measure::ImageMatches> images;  ///< `points` empty; counts and orientation only.
  int points = 0;                             ///< Dots matched and named.
  /// The eccentricity correction subtracted from the dots' measured centres, px.
  double eccentricity_rms_px = 0.0;
  double eccentricity_largest_px = 0.0;
  int eccentricity_corrected = 0;  ///< Measurements corrected.
  int eccentricity_skipped = 0;    ///< Left as measured (no plane of neighbours, edge-on).
};

/// Stage 0's result.
struct PhotographMeasurement {
  /// The input project with the photographs' target points in its images (sigma from each
  /// target's measurement), the images whose photographs gave nothing left out, and the target
  /// field's known points that the photographs see added to the control (unless the control
  /// already gives them).
  io::Project project;
  std::vector<std::string> warnings;  ///< What was left out, and why (also logged).
  bool cancelled = false;             ///< The reporter asked to stop; `project` is incomplete.
  /// When the field has dots.
  std::optional<DotMeasurementSummary> dots;
};

/// What the detectors found in one photograph of the project.
struct PhotographDetections {
  std::string image_id;
  targets::ImageTargets targets;  ///< targets::MeasureTargets.
  targets::DotDetection dots;     ///< targets::DetectDots; empty for a field without dots.
};

/// Camera models by camera id.
using DetectionCameras = std::map<std::string, camera::CollinearityModel>;

/// Whether any of the project's images is a photograph still to be measured.
RTCAL_EXPORT bool HasPhotographs(const io::Project& project);

/// Stage 0: detects and measures the targets of every photograph (targets::MeasureTargets with
/// the project's target definition) and returns the project as if they had been measured by hand.
/// The tags are measured with each camera's distortion removed (targets::TagDetectorOptions::
/// camera): the model `detection_cameras` gives for the camera, or else its calibration's.
/// Progress stage "target detection", one step per image. An unreadable photograph, one without
/// targets, tags seen twice in one photograph and points that only one image sees and no control
/// holds are left out with a warning. Throws `InvalidArgumentError` for a project with
/// photographs but no target definition, `InputError` when no photograph gives a measurement.
///
/// A field with dots (targets::FieldDots) has its photographs' dots detected too, and matched by
/// `measure::MeasureAutomatically` (progress stage "dot matching"); the matched dots, named by the
/// field's pattern, join the images' points with their eccentricity corrected
/// (`measure::CorrectEccentricity`, the field's dot diameter), and `PhotographMeasurement::dots`
/// says how it went; when the coded targets orient no photograph (`GeometryError` of the
/// matching) the dots are left out with a warning and `dots` stays empty. The field's scale bars
/// whose ends two photographs see (or the control holds) become distances. A matched dot whose
/// name (the field's pattern) is a coded target's or control point's is an `InputError` at
/// `dots.point_name`: it would silently become that point.
RTCAL_EXPORT PhotographMeasurement
MeasurePhotographs(const io::Project& project, const Reporter& reporter = {},
                   const DetectionCameras& detection_cameras = {});

/// `MeasurePhotographs` from detections made already (one entry per photograph that could be
/// read, by image id; a photograph without an entry counts as unreadable and is left out with a
/// warning). Throws as `MeasurePhotographs`, and `InvalidArgumentError` for a photograph whose
/// camera is not digital.
RTCAL_EXPORT PhotographMeasurement
MeasureDetections(const io::Project& project, const std::vector<PhotographDetections>& detections,
                  const Reporter& reporter = {});

/// What the stages found. The project is not in it: the report takes the project beside it
/// (report::WriteProjectReport).
struct ProjectRun {
  /// Stage 0's project, when the input listed photographs: what the later stages ran on.
  std::optional<io::Project> measured_project;
  /// Stage 0's automatic measurement, when the target field has dots.
  std::optional<DotMeasurementSummary> dot_measurement;
  std::vector<ImageReduction> interior;  ///< In the project's image order.
  orient::NetworkInitialisation initialisation;
  adjust::Network network;  ///< What was adjusted: start values from the initialisation.
  adjust::AdjustmentResult adjustment;
  std::optional<SurfaceStage> surface;  ///< When the project asks for the analysis.
  std::vector<std::string> warnings;    ///< Noted along the way (also logged as warnings).
  bool cancelled = false;               ///< The reporter asked to stop; later stages not run.

  /// The project the stages ran on: `measured_project`, or else `input` (the project given to
  /// RunProject).
  const io::Project& StagesProject(const io::Project& input) const {
    return measured_project ? *measured_project : input;
  }
};

/// Runs the stages. When photographs were measured and the adjustment estimated their cameras'
/// distortion (self-calibration), the photographs are measured again with the adjusted models
/// and the stages run once more (logged); the run returned is the second.
/// Throws `InputError` for measurements that do not fit their calibration
/// (fiducials beyond tolerance, unknown fiducial ids), `GeometryError`/`RankDefectError` for a
/// network that cannot be oriented or is undetermined (e.g. a point measured in one image only,
/// no datum), `SolveError` when the adjustment fails.
RTCAL_EXPORT ProjectRun RunProject(const io::Project& project, const Reporter& reporter = {});

}  // namespace rtcal::pipeline
