#pragma once

/// \file
/// Camera calibration boards: a chessboard or a ChArUco board as a target definition, its file
/// format, and its detection in a photograph. OpenCV does the detecting
/// (`cv::findChessboardCornersSB`; the contrib aruco module's `detectMarkers` and
/// `interpolateCornersCharuco`) and stays private to the module: this header includes none of it.
/// docs/calibration.md describes the format and the commands that use it.
///
/// ## Board frame
/// Right-handed: origin at the first inner corner (the top-left one as the board is printed,
/// OpenCV's first object point), x along the columns of inner corners, y along the rows, z = x × y
/// into the board (away from a camera that sees the printed side). The inner corner in column j,
/// row i (both from 0) has index i·columns + j and lies at (j·s, i·s, 0) for the square side s.
///
/// ## File (version 1)
///
///     rtcal_board: 1                       # required, exactly 1
///     name: opencv-stereo                  # required
///     description: "…"                     # optional
///     type: chessboard                     # required: chessboard or charuco
///     inner_corners: {columns: 9, rows: 6} # required, integers ≥ 2 (charuco: squares − 1)
///     square: {value: 25, unit: mm}        # required, > 0: m, mm, um, ft, in — or
///                                          # {value: 1, unit: square} when the size is unknown
///     marker: {value: 18, unit: mm}        # charuco only, required: the ArUco marker's side,
///                                          # smaller than the square, same unit kind as square
///     dictionary: DICT_4X4_50              # charuco only, required: OpenCV's predefined name
///
/// A board in squares (`unit: square`, value exactly 1) has no metric size: every length derived
/// from it (object coordinates, camera positions, a rig's baseline) is in board squares, carried
/// inside the library as 1 m per square and labelled "squares" in files and reports
/// (`CalibrationBoard::in_squares`). Unknown keys are rejected. Every problem is an `InputError`
/// naming the file, the line and the field.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/export.h"
#include "rtcal/targets/grey_image.h"

namespace rtcal::targets {

enum class BoardType { kChessboard, kCharuco };

/// "chessboard" or "charuco".
RTCAL_EXPORT const char* BoardTypeName(BoardType type) noexcept;

/// The most inner corners a board file may give a side: far beyond any printed board (OpenCV's
/// largest ArUco dictionary holds 1000 markers), and small enough that corner counts stay ints.
inline constexpr int kMaxBoardInnerCorners = 1000;

struct RTCAL_EXPORT CalibrationBoard {
  std::string source;  ///< The file it was read from (or the name given to the parser).
  std::string name;
  std::string description;
  BoardType type = BoardType::kChessboard;
  int columns = 0;  ///< Inner corners along x (≥ 2).
  int rows = 0;     ///< Inner corners along y (≥ 2).
  /// Side of a square, metres; 1 when `in_squares` (the unit is then one square).
  double square_m = 0.0;
  /// The board's size is unknown: lengths are in squares (see the file comment).
  bool in_squares = false;
  double marker_m = 0.0;   ///< ChArUco: the marker's side, same unit as `square_m`.
  std::string dictionary;  ///< ChArUco: OpenCV's predefined dictionary ("DICT_4X4_50").

  int CornerCount() const { return columns * rows; }
  /// Corner `index` (0 … CornerCount() − 1) in the board frame, metres (squares).
  Eigen::Vector3d CornerInBoard(int index) const;
  /// The point id of corner `index` in networks and reports: "r{row}c{column}" ("r0c0").
  std::string CornerId(int index) const;
  /// The name of the length unit of the board's coordinates: "m", or "squares".
  const char* LengthUnitName() const { return in_squares ? "squares" : "m"; }
};

/// Reads and validates a board file (see the file comment). Throws `InputError`.
RTCAL_EXPORT CalibrationBoard ReadCalibrationBoard(const std::filesystem::path& path);
/// The same from memory; `source` names the text in errors.
RTCAL_EXPORT CalibrationBoard ParseCalibrationBoard(const std::string& yaml_text,
                                                    const std::string& source);

/// The board's corners found in one image: corner indices (ascending) and their positions in the
/// pixel frame (rtcal/camera/conventions.h: (0, 0) the centre of the top-left pixel, which is
/// OpenCV's convention too).
struct BoardDetection {
  std::vector<int> corners;
  std::vector<Eigen::Vector2d> pixels;
  bool found() const { return !corners.empty(); }
};

/// What a detection needs to count as found.
struct BoardDetectionOptions {
  /// A ChArUco board with fewer interpolated corners is "not found" (a chessboard is found whole
  /// or not at all).
  int min_charuco_corners = 6;
};

/// Finds `board` in `image`: a chessboard by `cv::findChessboardCornersSB` (all inner corners,
/// or none), a ChArUco board by its markers and the chessboard corners between them. An image
/// without the board gives an empty detection (not an error). Throws `InvalidArgumentError`
/// for an empty image.
RTCAL_EXPORT BoardDetection DetectBoard(const GreyImage& image, const CalibrationBoard& board,
                                        const BoardDetectionOptions& options = {});

/// The flat ChArUco board as printed (`cv::aruco::CharucoBoard::draw`): `pixels_per_square`
/// pixels a square, a margin of one square; for tests and for printing. Grey values 0 … 1.
/// Throws `InvalidArgumentError` for a chessboard or pixels_per_square < 8. The returned
/// `origin_px` is where the board frame's origin (the first inner corner) lies in the image.
struct FlatBoardImage {
  GreyImage image;
  Eigen::Vector2d origin_px = Eigen::Vector2d::Zero();
  double pixels_per_square = 0.0;
};
RTCAL_EXPORT FlatBoardImage DrawCharucoBoard(const CalibrationBoard& board, int pixels_per_square);

}  // namespace rtcal::targets
