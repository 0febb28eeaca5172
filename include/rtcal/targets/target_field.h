#pragma once

/// \file
/// Target definitions: which AprilTag is which object point, the tags' size, and the known 3-D
/// coordinates of a control or calibration field. YAML, schema `rtcal_targets: 1`, bundled files
/// in calib/targets/; the format with every field is in docs/targets.md.
///
/// ```yaml
/// rtcal_targets: 1
/// name: calibration board 9 × 6               # free text (required)
/// family: tag36h11                            # default tag36h11 (tag_detector.h names)
/// tag_size: {value: 30, unit: mm}             # edge of the black square (required)
/// measure: corners                            # centre | corners | centre_and_corners (default centre)
/// point_names: {centre: "T{id}", corner: "T{id}-{k}"}   # default names; {id}, {k} replaced
/// only_listed: false                          # true: tags neither listed nor on a board are ignored
/// coordinates:                                # of every coordinate below
///   unit: mm
///   handedness: right                         # left: y negated on reading
///   sigma: {value: 0, unit: mm}               # per axis; 0 holds them fixed (the default)
/// board:                                      # optional: a planar board of tags
///   columns: 9
///   rows: 6
///   first_id: 0                               # ids row by row
///   pitch: {value: 40, unit: mm}              # centre to centre
///   origin: [0, 0, 0]                         # of tag first_id's centre; board x along a row,
///                                             # y down the columns, z = x × y into the board
/// tags:                                       # optional, per tag
///   - {id: 60, point: C}                      # the centre of tag 60 is object point C
///   - {id: 61, corner_points: [A1, A2, A3, A4]}
///   - {id: 62, centre: [100, 0, 5]}           # known centre coordinates
///   - {id: 63, corners: [[..], [..], [..], [..]]}   # known corners 0…3 (tag_detector.h)
/// dots:                                       # optional: uncoded retro-reflective dots
///   diameter: {value: 12, unit: mm}           # of the printed circle (required)
///   centre: ellipse-fit                       # grey-centroid | ellipse-fit (default)
///   point_name: "D{n}"                        # names of matched dots, n = 1, 2, … (default)
///   detector: {min_diameter_px: 3, max_diameter_px: 80, min_contrast: 0.05,
///              min_axis_ratio: 0.25, max_ellipse_rms_px: 0.35}   # dot_detector.h, optional
/// scale_bars:                                 # optional: distances between coded points
///   - {from: T1, to: T2, length: {value: 1500.12, unit: mm}, sigma: {value: 0.05, unit: mm}}
/// ```
///
/// Inside: SI metres, right-handed. Corner numbering and the tag frame: tag_detector.h.

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/targets/dot_detector.h"

namespace rtcal::targets {

/// The schema version `ReadTargetField` reads.
inline constexpr int kTargetFieldSchemaVersion = 1;

/// Which features of a tag are object points.
enum class TagFeatures { kCentre, kCorners, kCentreAndCorners };

/// One tag's object points: names and, when known, coordinates (field frame, metres).
struct FieldTag {
  int id = 0;
  std::string centre_point;                  ///< Object point id of the centre.
  std::array<std::string, 4> corner_points;  ///< Of corners 0…3.
  std::optional<Eigen::Vector3d> centre_m;
  std::optional<std::array<Eigen::Vector3d, 4>> corners_m;
};

/// A point whose coordinates the field knows.
struct KnownPoint {
  std::string id;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

/// The field's uncoded dots: what the detector looks for and how matched dots are named.
struct RTCAL_EXPORT FieldDots {
  double diameter_m = 0.0;  ///< Of the printed circle, > 0.
  /// The detector's settings; `method` from `centre`, the limits from `detector`.
  DotDetectorOptions detector;
  /// Name of the n-th matched dot (n = 1, 2, …); contains `{n}`.
  std::string point_name = "D{n}";

  /// `point_name` with `{n}` replaced by `n`.
  std::string PointName(int n) const;
};

/// A scale bar: a calibrated distance between two coded-target points of the field.
struct ScaleBar {
  std::string from;  ///< Point names (a coded target's centre or corner).
  std::string to;
  double length_m = 0.0;  ///< > 0.
  double sigma_m = 0.0;   ///< > 0.
};

/// A target field as read: SI, right-handed.
struct RTCAL_EXPORT TargetField {
  std::filesystem::path path;  ///< Of the file (empty when built in memory).
  std::string name;
  std::string family = "tag36h11";
  double tag_size_m = 0.0;
  TagFeatures measure = TagFeatures::kCentre;
  std::string centre_name = "T{id}";  ///< Pattern for tags without their own names.
  std::string corner_name = "T{id}-{k}";
  bool only_listed = false;
  /// Per-axis sigma of the known coordinates, metres; 0: held fixed.
  double sigma_m = 0.0;
  std::map<int, FieldTag> tags;   ///< Listed or on a board, by id.
  std::optional<FieldDots> dots;  ///< When the object carries uncoded dots too.
  std::vector<ScaleBar> scale_bars;

  /// The tag's entry, or (unless `only_listed`) one with the default names; empty when the field
  /// ignores that id.
  std::optional<FieldTag> Tag(int id) const;
  /// Every point with known coordinates, in id order of the tags (centre, then corners 0…3),
  /// restricted to the features `measure` names.
  std::vector<KnownPoint> KnownPoints() const;
};

/// Reads and validates a target definition. Throws `InputError` naming file, line and field for
/// a missing file, YAML syntax, missing or unknown fields, wrong units, a family apriltag does not
/// have, a tag id outside the family, duplicate tag ids or point names, a point name pattern
/// without `{id}` (dots: without `{n}`), dot detector limits out of range, and a scale bar whose
/// ends are not measured points of the field's tags, are one point, or whose length or sigma is
/// not > 0.
RTCAL_EXPORT TargetField ReadTargetField(const std::filesystem::path& path);

/// As `ReadTargetField`, from text in memory; `source` names it in errors, and relative paths
/// (none yet) would resolve against its directory.
RTCAL_EXPORT TargetField ParseTargetField(const std::string& yaml_text,
                                          const std::filesystem::path& source);

}  // namespace rtcal::targets
