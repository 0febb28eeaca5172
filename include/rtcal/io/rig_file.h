#pragma once

/// \file
/// Rig files: cameras mounted together, each with its pose relative to the rig's reference camera
/// and the covariance of that pose, and the camera calibration file of each. `rtcal_ba
/// calibrate` writes them (docs/calibration.md); `ReadRigFile` reads them back.
///
/// ## Frames
/// Camera frames are rtcal's (rtcal/camera/conventions.h: x right, y down, z forward,
/// right-handed). `cam_from_ref` maps a point from the reference camera's frame into the
/// camera's: x_cam = R·x_ref + t. R is written as a rotation vector (axis × angle, rad), t in the
/// file's length unit. The covariance is of (δ, t): δ the small rotation about the camera's axes
/// that perturbs R as R' = exp([δ]×)·R (rad), t as written; 6 × 6, row-major, a posteriori (σ0²
/// applied). Its diagonal's square roots are the `sigma` lists.
///
/// ## Schema (version 1)
///
///     rtcal_rig: 1
///     name: opencv-stereo
///     units: {length: squares, angle: rad}   # length: m, mm, um, ft, in, or squares (a board
///                                             # of unknown size: lengths in its squares)
///     frames: right-handed                    # required, exactly this
///     reference: left                         # the id of the reference camera
///     cameras:                                # ids unique; the reference among them
///       - id: left
///         calibration: left.yaml              # relative to the rig file's folder
///       - id: right
///         calibration: right.yaml
///         cam_from_ref:                       # required for every camera but the reference
///           rotation_vector: [rx, ry, rz]     # rad
///           translation: [tx, ty, tz]         # units.length
///           sigma: {rotation: [..], translation: [..]}  # informative; rad, units.length
///           covariance: [36 numbers]          # (δ, t), row-major, rad and units.length
///
/// Every problem is an `InputError` naming the file, the line and the field.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/rigid.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"

namespace rtcal::io {

struct RigCamera {
  std::string id;
  /// The camera file as written in the rig file (relative to its folder, or absolute).
  std::string calibration;
  /// Identity for the reference camera. Translation in metres (or squares, `Rig::in_squares`).
  Rigid3d cam_from_ref;
  /// Of (δ rotation, translation), rad and metres (squares); zero for the reference camera.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

struct RTCAL_EXPORT Rig {
  std::string source;  ///< The file read, or the name given to the parser.
  std::string name;
  std::string reference;
  /// Lengths are in board squares, carried as 1 m a square (an unscaled calibration board).
  bool in_squares = false;
  /// The unit the translations are written in (when not `in_squares`).
  LengthUnit unit = LengthUnit::kMetres;
  std::vector<RigCamera> cameras;

  /// The camera file of camera `index`, resolved against the folder of `source`.
  std::filesystem::path CalibrationPath(std::size_t index) const;
};

/// Reads and validates a rig file (see the file comment). Throws `InputError`.
RTCAL_EXPORT Rig ReadRigFile(const std::filesystem::path& path);
/// The same from memory; `source` names the text in errors and is the folder camera files are
/// relative to.
RTCAL_EXPORT Rig ParseRigFile(const std::string& yaml_text, const std::string& source);
/// `rig` as a rig file: the schema above after two comment lines; numbers as the shortest text
/// that reads back exactly. Throws `InvalidArgumentError` when the reference is not among the
/// cameras or an id is repeated.
RTCAL_EXPORT std::string RigFileYaml(const Rig& rig);

}  // namespace rtcal::io
