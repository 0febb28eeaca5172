#pragma once

/// \file
/// The handedness a file states for its coordinate frame. The library works in right-handed
/// frames; a left-handed file frame (the Wild A-7 machine axes) is made right-handed at the io
/// boundary by negating y.

#include <string>

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::io {

/// Handedness of the frame a file's coordinates are given in.
enum class Handedness { kRight, kLeft };

/// Parses "right" or "left"; throws `InvalidArgumentError` naming `what` otherwise.
RTCAL_EXPORT Handedness ParseHandedness(const std::string& text, const std::string& what);

/// "right" or "left", as files write it.
RTCAL_EXPORT const char* HandednessName(Handedness handedness) noexcept;

/// `point_in_file`, given in a frame of `file_handedness`, in the right-handed frame: y negated
/// when the file is left-handed.
inline Eigen::Vector3d ToRightHanded(const Eigen::Vector3d& point_in_file,
                                     Handedness file_handedness) {
  const bool left = file_handedness == Handedness::kLeft;
  return {point_in_file.x(), left ? -point_in_file.y() : point_in_file.y(), point_in_file.z()};
}

/// A right-handed point in a file's frame of `file_handedness`: the same reflection, its own
/// inverse.
inline Eigen::Vector3d FromRightHanded(const Eigen::Vector3d& point, Handedness file_handedness) {
  return ToRightHanded(point, file_handedness);
}

}  // namespace rtcal::io
