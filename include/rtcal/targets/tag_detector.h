#pragma once

/// \file
/// AprilTag detection with sub-pixel refinement of the corners and centre.
///
/// The apriltag 3.3 library finds and decodes the tags (its quad fit is good to a few tenths of
/// a pixel); rtcal then refines each corner (`CornerRefinement`) and derives the centre, a
/// quality figure and a standard error for every measured point.
///
/// ## Corners and centre
/// Corner k of a tag is a corner of its outer black square (apriltag's "tag size" square, the
/// border at `width_at_border` cells), numbered as the tag is printed upright (as the family's
/// bitmap shows it): 0 top-left, 1 top-right, 2 bottom-right, 3 bottom-left. The tag's own frame
/// is x to the right, y down (as printed), z = x × y into the printed face, origin at the centre;
/// corner 0 is (−s/2, −s/2), s the tag size. The centre is the intersection of the diagonals of
/// the refined corners: for a planar tag that is the image of the tag centre exactly under any
/// perspective view (a homography keeps incidence). Lens distortion curves the edges and the
/// diagonals; given the camera (`TagDetectorOptions::camera`) the lines are fitted and crossed
/// in the undistorted image, where they are straight. Without it, corners and centres err by a
/// few hundredths of a pixel on large tags in strongly distorted corners of the image (0.05 px
/// RMS on 100 px tags with 25 px of distortion, tests/targets/detection_accuracy_test.cc).
///
/// Pixel coordinates follow rtcal/camera/conventions.h ((0, 0) at the centre of the top-left
/// pixel, u right, v down).
///
///     TagDetector detector;                        // tag36h11, edge refinement
///     GreyImage image = ReadGreyImage("photos/IMG_0001.tif");
///     for (const TagDetection& tag : detector.Detect(image)) {
///       tag.id; tag.corners_px[0]; tag.centre_px; tag.sigma_px;
///     }
///
/// Thread safety: a `TagDetector` may not be used by two threads at once (apriltag keeps work
/// memory in the detector); use one per thread.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/export.h"
#include "rtcal/targets/grey_image.h"

namespace rtcal::targets {

/// How the corners found by apriltag are refined.
enum class CornerRefinement {
  kNone,          ///< apriltag's quad fit as it comes (with its edge refinement).
  kCornerSubPix,  ///< OpenCV's `cv::cornerSubPix` on each corner (gradient-orthogonality).
  /// rtcal's default: each of the four edges is located to sub-pixel precision as the centroid of
  /// the image gradient across it, in a strip along the edge, and fitted with a straight line;
  /// adjacent lines intersect in the corners. Uses every pixel of the edges rather than the few
  /// round one corner, so noise averages down, and a symmetric blur moves no edge (cornerSubPix
  /// at a convex corner is pulled inwards by blur). See the accuracy table in docs/targets.md.
  kEdgeLines,
};

/// The camera the images come from, as far as it is known (its calibration, or the estimate of
/// a self-calibrating adjustment).
struct DetectorCamera {
  camera::CollinearityModel model;
  camera::DigitalSensor sensor;
};

/// "none", "cornersubpix" or "edge_lines".
RTCAL_EXPORT const char* CornerRefinementName(CornerRefinement refinement) noexcept;

struct TagDetectorOptions {
  /// One of the tag families apriltag 3.3 provides, by the names its tools use: "tag36h11",
  /// "tag36h10", "tag25h9", "tag16h5", "tagCircle21h7", "tagCircle49h12", "tagStandard41h12",
  /// "tagStandard52h13", "tagCustom48h12".
  std::string family = "tag36h11";
  /// Bit errors corrected when decoding (apriltag's `bits_corrected`); 0 … 3. More finds more
  /// damaged tags and more false ones.
  int max_bit_errors = 2;
  /// apriltag's `quad_decimate`: ≥ 1; 2 quarters the time of the quad search on large images at
  /// the cost of missing small tags. The refinement always runs at full resolution.
  double decimate = 1.0;
  /// apriltag's `quad_sigma`: Gaussian blur before the quad search, px, ≥ 0 (helps on noise).
  double quad_blur_px = 0.0;
  int threads = 1;  ///< apriltag's worker threads, ≥ 1.
  CornerRefinement refinement = CornerRefinement::kEdgeLines;
  /// Tags whose apriltag decision margin is below this are not reported (apriltag's own
  /// suggestion is to reject low margins; 0 keeps everything that decodes).
  double min_decision_margin = 10.0;
  /// Smallest standard error reported for a corner or centre, px: the noise-free figure the edge
  /// fit would report is not the accuracy of the model (straight edges, symmetric blur).
  double min_sigma_px = 0.01;
  /// The camera, when known (kEdgeLines): the edges are then fitted in the undistorted image,
  /// where a tag's edges are straight, and the corners mapped back. Without it the straight lines
  /// are fitted to edges that the lens distortion curves, which moves the corners along the
  /// diagonal: about 0.007 px outwards for the tests' 45 px tags with 25 px of distortion at the
  /// image corners — a bias, not noise, that pulls a calibration's c by several σ.
  std::optional<DetectorCamera> camera;
};

struct TagDetection {
  int id = 0;
  /// Corners 0…3 as in the file comment, pixels.
  std::array<Eigen::Vector2d, 4> corners_px{};
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  int hamming = 0;               ///< Bit errors corrected when decoding.
  double decision_margin = 0.0;  ///< apriltag's decoding quality (grey levels, 0 … 255 scale).
  /// Quality of the refinement: RMS of the edge points about the four fitted lines, px (kEdgeLines;
  /// 0 for the other methods).
  double edge_rms_px = 0.0;
  /// Standard error of each coordinate of a corner, px: from the scatter of the edge points
  /// about their lines, propagated into the intersection (kEdgeLines); for the other methods a
  /// fixed 0.1 px (apriltag) or 0.05 px (cornerSubPix), their typical accuracy in the tests.
  /// Never below `TagDetectorOptions::min_sigma_px`.
  double sigma_px = 0.0;
  /// Standard error of each coordinate of the centre, px (the diagonals average the corners:
  /// about sigma_px / √2).
  double centre_sigma_px = 0.0;
};

/// An apriltag detector for one family, with rtcal's refinement. Movable, not copyable.
class RTCAL_EXPORT TagDetector {
 public:
  /// Throws `InvalidArgumentError` for an unknown family or an option outside its range.
  explicit TagDetector(const TagDetectorOptions& options = {});
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  const TagDetectorOptions& options() const noexcept;

  /// The tags in `image`, sorted by id (a tag seen twice appears twice: the caller decides what
  /// that means). Tags with a corner closer to the image border than one cell (at least 2 px)
  /// are left out: the border cuts their edges, and apriltag's corners for them are wrong. A tag whose refinement fails (an edge too short or too faint to fit) keeps
  /// apriltag's corners with the kNone sigma. Throws `InvalidArgumentError` for an empty image.
  std::vector<TagDetection> Detect(const GreyImage& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rtcal::targets
