#pragma once

/// \file
/// From a photograph to image measurements: the tags of a target field detected in one image,
/// turned into measured object points (pixel coordinates with a standard error each), the same
/// as hand-measured points in a project (rtcal/io/project.h), with a message for everything that
/// was left out and why.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/targets/tag_detector.h"
#include "rtcal/targets/target_field.h"

namespace rtcal::targets {

/// One measured object point.
struct TargetMeasurement {
  std::string point_id;
  int tag_id = 0;
  int corner = -1;                                  ///< 0…3, or −1 for the centre.
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< conventions.h pixel frame.
  double sigma_px = 0.0;                            ///< Per coordinate.
};

struct ImageTargets {
  std::vector<TargetMeasurement> points;  ///< In tag id order, centre before corners.
  int tags_detected = 0;                  ///< Tags of the field's family apriltag decoded.
  /// The outline (corners 0…3, px) of every tag decoded, used or not: what a dot detector finds
  /// inside one is a tag's white cell, not a dot.
  std::vector<std::array<Eigen::Vector2d, 4>> tag_quads_px;
  /// Why something was left out, one line each: "tag 17 is seen twice (…): both left out",
  /// "tag 80 is not in the target field", "no tags found".
  std::vector<std::string> warnings;
};

/// Measures `image` against `field`. A tag seen twice in the image (a duplicate print, or a
/// reflection) is ambiguous and left out with both its sightings; a tag the field ignores
/// (`only_listed`) is left out. Each case adds a warning; so does an image without any tag.
/// Throws `InvalidArgumentError` when the detector's family is not the field's.
RTCAL_EXPORT ImageTargets MeasureTargets(const GreyImage& image, const TargetField& field,
                                         const TagDetector& detector);

}  // namespace rtcal::targets
