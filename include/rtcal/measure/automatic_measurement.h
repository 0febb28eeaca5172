#pragma once

/// \file
/// Automatic measurement of a target field with coded and uncoded targets: the coded targets
/// (AprilTags, their points named by the target definition) orient the images, and the uncoded
/// dots, which carry no identity, are matched across the images by their geometry and given
/// names ("D1", "D2", … from the field's pattern).
///
/// The procedure (the classical one of industrial photogrammetry systems):
///   1. orientation from the coded targets: `orient::InitialiseNetwork` (resection of images
///      with ≥ 4 known points, else relative orientation of a start pair, then intersection and
///      resection until nothing changes);
///   2. matching of the dots between oriented images: each unmatched dot of an image and the
///      dots near its epipolar line in a partner image (inside the object's bounding sphere)
///      give hypotheses; each is triangulated and projected into every further oriented image,
///      where the nearest dot within `tolerance_px` (spatial grid, one per image) agrees. A
///      hypothesis is kept when ≥ `min_rays` images agree and at least `min_support_fraction`
///      of the images that should see it do; a dot with two such hypotheses, or an image with two
///      dots within the tolerance of one projection, is ambiguous and held back, not guessed;
///   3. driveback, until nothing changes: each point re-intersected from all its rays, every
///      point projected into every oriented image and the unmatched dots assigned (unambiguous
///      nearest within the tolerance), images not yet oriented resected from their coded points
///      and the matched points (RANSAC; with three known coded points, P3P's candidates judged by
///      the dots they assign), and matching again with the new images.
///
/// Dots inside or near a detected tag (its quad grown by `tag_margin` of its size about its
/// centre) are left out first: an AprilTag's white cells look like dots.
///
/// Cost: each dot makes hypotheses only until it is matched, each hypothesis is checked with one
/// grid look-up per image, so 50 images × 2,000 dots take about 2 s on one core (tests/bench).
///
///     std::vector<MeasureImage> images = …;          // coded points, tag quads, dots per image
///     const AutomaticMeasurement m = MeasureAutomatically(images, known, {}, reporter);
///     for (const ImageMatches& i : m.images) i.points;  // "D17" at (u, v) px, sigma
///
/// Pixels: rtcal/camera/conventions.h; world frame of the known points (or, without them, of the
/// relative orientation's model), right-handed metres; poses cam_from_world.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/progress.h"
#include "rtcal/core/rigid.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/targets/dot_detector.h"
#include "rtcal/targets/target_field.h"

namespace rtcal::measure {

/// A coded target's measured point in one image.
struct CodedPoint {
  std::string point_id;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 0.1;  ///< Per coordinate, > 0.
};

/// One image's input.
struct MeasureImage {
  std::string id;
  camera::CollinearityModel model;
  camera::DigitalSensor sensor{1, 1, 1e-6, 1e-6};
  std::vector<CodedPoint> coded;
  /// The outlines of the tags detected (corners 0…3, px), whatever the field makes of them.
  std::vector<std::array<Eigen::Vector2d, 4>> tag_quads_px;
  std::vector<targets::DotObservation> dots;
};

struct MatchingOptions {
  /// A projected point and a dot agree within this distance, px.
  double tolerance_px = 1.0;
  /// Half-width of the band about an epipolar line searched for partners, px (the orientation
  /// from the coded targets alone is less certain than the final one).
  double epipolar_tolerance_px = 2.0;
  /// A point needs agreeing rays in this many images (≥ 3: two rays always intersect).
  int min_rays = 3;
  /// …and in at least this fraction of the oriented images it projects into (inside the frame,
  /// in front): a wrong hypothesis agrees with a dot here and there, a right one almost
  /// everywhere.
  double min_support_fraction = 0.5;
  /// Smallest angle between the two rays of a hypothesis, radians.
  double min_intersection_angle_rad = 3.0 * kDegree;
  /// Partner images tried for each dot (the best by angle and common coded points).
  int partners = 3;
  /// Dots within this fraction of a tag's size outside its quad are left out.
  double tag_margin = 0.5;
  /// Name of the n-th matched point (contains `{n}`; targets::FieldDots::point_name).
  std::string point_name = "D{n}";
  /// Driveback rounds at most (each stops early when nothing changed).
  int max_rounds = 6;
};

/// A matched dot in one image.
struct MatchedDot {
  std::string point_id;
  int dot = 0;  ///< Index into the image's `MeasureImage::dots`.
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 0.0;
};

/// One image's outcome.
struct ImageMatches {
  std::string image_id;
  std::optional<Rigid3d> cam_from_world;  ///< Empty: not oriented.
  /// How it was oriented: "coded targets", "driveback", or empty.
  std::string oriented_by;
  std::vector<MatchedDot> points;  ///< In dot order.
  int coded_points = 0;            ///< Coded target points given.
  int dots_found = 0;              ///< Dots detected.
  int dots_near_tags = 0;          ///< Left out as inside or near a tag.
  int matched = 0;                 ///< Dots matched (`points.size()`).
  int ambiguous = 0;               ///< Held back as ambiguous (and not matched later).
  int unmatched = 0;               ///< The rest: clutter, dots seen in too few images.
  /// Blobs the detector left out (targets::DotDetection::rejected); set by the caller that ran
  /// the detector (pipeline::MeasurePhotographs), 0 here.
  int blobs_rejected = 0;
};

/// The outcome of `MeasureAutomatically`.
struct AutomaticMeasurement {
  std::vector<ImageMatches> images;  ///< In input order.
  /// The matched dots' intersected positions (world frame, metres), by point id.
  std::map<std::string, Eigen::Vector3d> points_in_world;
  /// The coded points' positions from the orientation (control included).
  std::map<std::string, Eigen::Vector3d> coded_in_world;
  bool model_frame_only = false;  ///< No known points: the world is a model frame.
  std::vector<std::string> warnings;
  int rounds = 0;          ///< Driveback rounds run.
  bool cancelled = false;  ///< The reporter asked to stop; the rest is incomplete.
};

/// Measures the images as the file comment describes. Progress stage "dot matching" (one step
/// per image per round). Images without a usable orientation are left unmatched with a warning,
/// never an error. Throws `InvalidArgumentError` for options out of range (tolerances ≤ 0,
/// `min_rays` < 3, a name pattern without `{n}`) or duplicate image ids, `GeometryError` when the
/// coded targets orient no image at all.
RTCAL_EXPORT AutomaticMeasurement MeasureAutomatically(
    const std::vector<MeasureImage>& images, const std::vector<targets::KnownPoint>& known,
    const MatchingOptions& options = {}, const Reporter& reporter = {});

/// The eccentricity correction of the matched dots, once the images are oriented.
struct EccentricityCorrection {
  /// Per image (input order) and matched dot (`ImageMatches::points` order): the corrected pixel
  /// (measured centre − targets::EccentricityOffsetPx).
  std::vector<std::vector<Eigen::Vector2d>> corrected_px;
  /// Per point: the unit normal used (towards the cameras that see it).
  std::map<std::string, Eigen::Vector3d> normals;
  double rms_px = 0.0;      ///< RMS of the correction's length over every matched dot.
  double largest_px = 0.0;  ///< Its largest length.
  int corrected = 0;        ///< Measurements corrected.
  int skipped = 0;          ///< Left as measured: too few neighbours for a plane, edge-on.
};

/// Estimates each matched dot's normal from the plane through its `neighbours` nearest matched
/// dots (itself included; at least 3 needed, else it is left uncorrected), turned towards the
/// mean of the cameras that see it, and the offset of each measured centre from the image of
/// the circle's centre for a dot of `diameter_m`. `images` and `measurement` as given to and
/// returned by `MeasureAutomatically`. Throws `InvalidArgumentError` for a diameter ≤ 0 or
/// mismatched inputs.
RTCAL_EXPORT EccentricityCorrection CorrectEccentricity(const std::vector<MeasureImage>& images,
                                                        const AutomaticMeasurement& measurement,
                                                        double diameter_m, int neighbours = 8);

}  // namespace rtcal::measure
