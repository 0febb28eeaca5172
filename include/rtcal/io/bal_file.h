#pragma once

/// \file
/// Reading "Bundle Adjustment in the Large" problems (BAL; Agarwal, Snavely, Seitz and Szeliski,
/// "Bundle Adjustment in the Large", ECCV 2010), the standard benchmark of bundle adjusters.
/// bal_network.h turns them into an rtcal network so that rtcal's own engine solves them.
///
/// ## The file format
/// Plain text, numbers separated by white space (one per line in the camera and point sections,
/// but any white space is accepted), optionally bzip2-compressed (recognised by its "BZh" magic,
/// whatever the file is called):
///
///     <num_cameras> <num_points> <num_observations>
///     <camera_index> <point_index> <x> <y>           num_observations lines
///     <9 camera parameters>                          num_cameras times
///     <3 point coordinates>                          num_points times
///
/// Camera parameters, in this order (`BalCamera` indices): Rodrigues rotation vector (rx, ry, rz;
/// radians), translation (tx, ty, tz), focal length f (pixels), radial distortion k1, k2
/// (dimensionless, on the normalised image point). Points and translations are in the problem's
/// own, arbitrary length unit.
///
/// ## BAL's camera model (not rtcal's conventions)
/// The camera looks down its −z axis (x right, y up):
///
///     P = R·X + t                    R from the Rodrigues vector, world → camera
///     p = −P / P.z                   (p.x, p.y): the normalised image point
///     predicted = f · (1 + k1·‖p‖² + k2·‖p‖⁴) · p
///     residual  = predicted − observed      pixels, origin at the image centre
///
/// A point is in front of the camera when P.z < 0. `BalCost` is ½·Σ‖residual‖² over every
/// observation, in front or not, as the published initial costs are.
///
/// ## Reading, solving and writing
///
///     rtcal::io::BalProblem problem = rtcal::io::ReadBalProblem("problem-49-7776-pre.txt.bz2");
///     double initial = rtcal::io::BalCost(problem);           // 8.509125e+05
///     // bal_network.h: converted to an rtcal network, adjusted as a free network, converted back
///     rtcal::io::BalSolution solution = rtcal::io::SolveBalProblem(problem);
///     double final_cost = rtcal::io::BalCost(solution.adjusted);   // = solution.final_cost
///     rtcal::io::WriteBalProblem(solution.adjusted, "problem-49-7776-adjusted.txt");

#include <array>
#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rtcal/export.h"

namespace rtcal::io {

/// One BAL camera's nine parameters, in the file's order (see the file comment). A contiguous
/// block, so that it can serve as a Ceres parameter block as it is.
using BalCamera = std::array<double, 9>;

/// Indices into a `BalCamera`.
enum BalCameraParameter : int {
  kBalRx = 0,
  kBalRy,
  kBalRz,
  kBalTx,
  kBalTy,
  kBalTz,
  kBalF,
  kBalK1,
  kBalK2
};

/// One image measurement: point `point_index` seen by camera `camera_index`.
struct BalObservation {
  int camera_index = 0;  ///< Into `BalProblem::cameras`.
  int point_index = 0;   ///< Into `BalProblem::points`.
  /// BAL image coordinates, pixels: origin at the image centre, x right, y up.
  Eigen::Vector2d xy_px = Eigen::Vector2d::Zero();
};

/// A BAL problem as the file states it, in BAL's conventions and units.
struct BalProblem {
  std::vector<BalCamera> cameras;
  std::vector<Eigen::Vector3d> points;  ///< World frame, the problem's length unit.
  std::vector<BalObservation> observations;
};

/// Reads a BAL problem, plain text or bzip2-compressed (detected by its "BZh" magic). Throws
/// `InputError` naming the file, line, column and field ("observations[12].point",
/// "cameras[3].f", "points[7].z", "point count") for: a file that cannot be opened, corrupt or
/// truncated bzip2 data, a count that is not an integer ≥ 1 (observations ≥ 1 too), a file that
/// ends before every value was read, a camera or point index out of range, a value that is not a
/// finite number, and anything but white space after the last point.
RTCAL_EXPORT BalProblem ReadBalProblem(const std::filesystem::path& path);

/// Writes `problem` to `path` in the format above, so that `ReadBalProblem(path)` returns it
/// with every double bit for bit the same: each number in the shortest text that reads back as
/// exactly its value (`FormatNumber`, text_table.h; "0.1", "-0", "1e-05"), the counts on the
/// first line, one observation per line, then one camera parameter and one point coordinate per
/// line, as the published files are laid out. bzip2-compressed when the file name ends in ".bz2"
/// (a published problem's file is a quarter of its text), plain text otherwise.
///
/// Written atomically (rtcal/core/atomic_file.h): a failure leaves an earlier file at `path` as
/// it was. Throws, before anything is written, `InvalidArgumentError` for a problem the reader
/// would refuse: no camera, point or observation, an index out of range, a value that is not
/// finite (naming it as the reader does: "cameras[3].f"); and `OutputError` naming `path` when the
/// file cannot be written (its directory missing or read-only, a directory at `path`, a full
/// disk).
RTCAL_EXPORT void WriteBalProblem(const BalProblem& problem, const std::filesystem::path& path);

/// `P = R·point + t`: `point_in_world` in BAL's camera frame of `camera` (camera looking down −z).
RTCAL_EXPORT Eigen::Vector3d BalPointInCamera(const BalCamera& camera,
                                              const Eigen::Vector3d& point_in_world);

/// BAL's predicted image point of `point_in_world` (pixels, x right, y up), by the formula in the
/// file comment; for any point with P.z ≠ 0, in front of the camera or not.
RTCAL_EXPORT Eigen::Vector2d BalProject(const BalCamera& camera,
                                        const Eigen::Vector3d& point_in_world);

/// ½·Σ‖predicted − observed‖² over all observations, pixels² (BAL's cost; no normalisation).
/// Throws `InvalidArgumentError` when an observation's index is out of range (a problem built by
/// hand; `ReadBalProblem` never returns one).
RTCAL_EXPORT double BalCost(const BalProblem& problem);
/// BalCost over the listed observations (indices into `problem.observations`, summed in that
/// order): the same as BalCost of a problem holding only those. Throws `InvalidArgumentError` for
/// an index out of range.
RTCAL_EXPORT double BalCost(const BalProblem& problem, const std::vector<int>& observations);

/// R of `P = R·X + t`, from the camera's Rodrigues vector (world → BAL camera).
RTCAL_EXPORT Eigen::Quaterniond BalRotation(const BalCamera& camera);

/// Throws `InvalidArgumentError` for an observation whose indices do not resolve (a problem built
/// by hand; `ReadBalProblem` never returns one).
RTCAL_EXPORT void CheckBalIndices(const BalProblem& problem);

}  // namespace rtcal::io
