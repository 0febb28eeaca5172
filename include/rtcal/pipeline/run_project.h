#pragma once

/// \file
/// The main job: a calibration project run end to end, stage by stage —
///   0. for a project that lists photographs (io::ProjectImage::image_path): their targets
///      detected and measured (targets::MeasureTargets), the points they give put into the
///      images as if measured by hand (`ProjectRun::project` holds them), the target field's
///      known coordinates added to the control; progress stage "target detection", one step
///      per image. An unreadable photograph, one without targets, tags seen twice and points
///      only one image sees (without control) are left out with a warning;
///   1. interior orientation of every plate from its fiducials (comparator → image frame), pixels
///      of digital cameras into the image frame;
///   2. initial orientation (`orient::InitialiseNetwork`: resection, or relative + absolute
///      orientation, then intersection);
///   3. the bundle adjustment with its statistics (`adjust::AdjustBundle`);
///   4. the surface analysis of the adjusted points, with their covariances (`surface::AnalyseSurface`).
/// Writing the outputs is the report module's job (rtcal/report/project_report.h).
///
///     io::Project project = io::ReadProject("calib/ohio40/project.yaml");
///     pipeline::ProjectRun run = pipeline::RunProject(project, reporter);
///     run.adjustment.statistics.sigma0;  run.surface->analysis.best_fit.paraboloid.focal_length_m;
///
/// Progress: one `Progress` per stage (stage "project", done/total stages, the stage's name as
/// message) and the stages' own reports (the adjustment's iterations). Cancelling stops after the
/// stage that is running: `ProjectRun::cancelled` is set and the later stages are left empty.

#include <optional>
#include <string>
#include <vector>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/camera/interior_orientation.h"
#include "rtcal/core/measured_point.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"
#include "rtcal/io/project.h"
#include "rtcal/orient/network_initialisation.h"
#include "rtcal/surface/surface_analysis.h"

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

struct ProjectRun {
  io::Project project;
  std::vector<ImageReduction> interior;  ///< In the project's image order.
  orient::NetworkInitialisation initialisation;
  adjust::Network network;  ///< What was adjusted: start values from the initialisation.
  adjust::AdjustmentOptions adjustment_options;
  adjust::AdjustmentResult adjustment;
  std::optional<SurfaceStage> surface;  ///< When the project asks for the analysis.
  std::vector<std::string> warnings;    ///< Noted along the way (also logged as warnings).
  bool cancelled = false;               ///< The reporter asked to stop; later stages not run.
};

/// Runs the stages. Throws `InputError` for measurements that do not fit their calibration
/// (fiducials beyond tolerance, unknown fiducial ids), `GeometryError`/`RankDefectError` for a
/// network that cannot be oriented or is undetermined (e.g. a point measured in one image only,
/// no datum), `SolveError` when the adjustment fails.
RTCAL_EXPORT ProjectRun RunProject(const io::Project& project, const Reporter& reporter = {});

}  // namespace rtcal::pipeline
