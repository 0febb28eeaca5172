// Calibration boards: the file format (io's field reader) and the detection (OpenCV's chessboard
// and ChArUco detectors, private to this file).

#include "rtcal/targets/calibration_board.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rtcal/core/error.h"
#include "rtcal/io/yaml_field.h"

#include "grey_image_cv.h"

namespace rtcal::targets {
namespace {

// OpenCV's predefined ArUco dictionaries by the names of its enum.
constexpr std::array<std::pair<const char*, cv::aruco::PREDEFINED_DICTIONARY_NAME>, 17>
    kDictionaries{{{"DICT_4X4_50", cv::aruco::DICT_4X4_50},
                   {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
                   {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
                   {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
                   {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
                   {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
                   {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
                   {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
                   {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
                   {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
                   {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
                   {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
                   {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
                   {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
                   {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
                   {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
                   {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}}};

cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name) {
  for (const auto& [n, id] : kDictionaries) {
    if (name == n) return cv::aruco::getPredefinedDictionary(id);
  }
  throw InvalidArgumentError("dictionary", "one of OpenCV's predefined names", name);
}

// OpenCV's board: squares = inner corners + 1; its chessboard corner id y·(squaresX − 1) + x is
// rtcal's corner index.
cv::Ptr<cv::aruco::CharucoBoard> MakeCharuco(const CalibrationBoard& board) {
  return cv::aruco::CharucoBoard::create(
      board.columns + 1, board.rows + 1, static_cast<float>(board.square_m),
      static_cast<float>(board.marker_m), Dictionary(board.dictionary));
}

// A length of the board: {value, unit} with a length unit, or {value: 1, unit: square}.
double BoardLength(const io::Field& field, bool* in_squares) {
  field.OnlyKeys({"value", "unit"});
  if (field["unit"].String() == "square" || field["unit"].String() == "squares") {
    *in_squares = true;
    return field["value"].Positive();
  }
  *in_squares = false;
  return field.PositiveLength();
}

cv::Mat Grey8(const GreyImage& image) {
  if (image.empty()) throw InvalidArgumentError("image", "a non-empty image", "an empty one");
  cv::Mat grey;
  internal::AsMat(image).convertTo(grey, CV_8U, 255.0);
  return grey;
}

}  // namespace

const char* BoardTypeName(BoardType type) noexcept {
  return type == BoardType::kCharuco ? "charuco" : "chessboard";
}

Eigen::Vector3d CalibrationBoard::CornerInBoard(int index) const {
  return {(index % columns) * square_m, (index / columns) * square_m, 0.0};
}

std::string CalibrationBoard::CornerId(int index) const {
  return fmt::format("r{}c{}", index / columns, index % columns);
}

namespace {

CalibrationBoard BoardFromField(const io::Field& root, const std::string& source) {
  root.OnlyKeys({"rtcal_board", "name", "description", "type", "inner_corners", "square", "marker",
                 "dictionary"});
  root.RequireSchemaVersion("rtcal_board", 1);
  CalibrationBoard board;
  board.source = source;
  board.name = root["name"].String();
  if (board.name.empty()) root["name"].Fail("must not be empty");
  board.description = root.StringOr("description", "");
  board.type = root["type"].Choice<BoardType>(
      {{"chessboard", BoardType::kChessboard}, {"charuco", BoardType::kCharuco}});
  const io::Field corners = root["inner_corners"];
  corners.OnlyKeys({"columns", "rows"});
  board.columns = corners["columns"].Int();
  board.rows = corners["rows"].Int();
  for (const char* side : {"columns", "rows"}) {
    const int count = corners[side].Int();
    if (count < 2) corners[side].Fail("must be >= 2");
    if (count > kMaxBoardInnerCorners) {
      corners[side].Fail(fmt::format("must be at most {}", kMaxBoardInnerCorners));
    }
  }
  board.square_m = BoardLength(root["square"], &board.in_squares);
  if (board.in_squares && board.square_m != 1.0) {
    root["square"]["value"].Fail("must be 1 when the unit is square");
  }
  if (board.type == BoardType::kChessboard) {
    for (const char* key : {"marker", "dictionary"}) {
      if (root.Has(key)) root[key].Fail("is for charuco boards only");
    }
    return board;
  }
  bool marker_in_squares = false;
  board.marker_m = BoardLength(root["marker"], &marker_in_squares);
  if (marker_in_squares != board.in_squares) {
    root["marker"]["unit"].Fail(board.in_squares ? "must be square, as the square's is"
                                                 : "must be a length unit, as the square's is");
  }
  if (!(board.marker_m < board.square_m)) root["marker"].Fail("must be smaller than the square");
  board.dictionary = root["dictionary"].String();
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  try {
    dictionary = Dictionary(board.dictionary);
  } catch (const InvalidArgumentError&) {
    std::string names;
    for (const auto& d : kDictionaries) names += (names.empty() ? "" : ", ") + std::string(d.first);
    root["dictionary"].Fail(fmt::format("must be one of {}, got '{}'", names, board.dictionary));
  }
  const int markers = ((board.columns + 1) * (board.rows + 1)) / 2;
  if (markers > dictionary->bytesList.rows) {
    root["dictionary"].Fail(
        fmt::format("has {} markers, the board needs {}", dictionary->bytesList.rows, markers));
  }
  return board;
}

}  // namespace

CalibrationBoard ParseCalibrationBoard(const std::string& yaml_text, const std::string& source) {
  return BoardFromField(io::Field::Parse(yaml_text, source), source);
}

CalibrationBoard ReadCalibrationBoard(const std::filesystem::path& path) {
  return BoardFromField(io::Field::LoadFile(path, "calibration board file"), path.string());
}

BoardDetection DetectBoard(const GreyImage& image, const CalibrationBoard& board,
                           const BoardDetectionOptions& options) {
  const cv::Mat grey = Grey8(image);
  BoardDetection detection;
  if (board.type == BoardType::kChessboard) {
    std::vector<cv::Point2f> corners;
    const cv::Size pattern(board.columns, board.rows);
    // CALIB_CB_ACCURACY would triple the time for no gain the adjustment can see (its σ0 and
    // RMS on ../shared/data/opencv-stereo are the same within 1 %); the exhaustive search only
    // when the quick one fails.
    bool found = cv::findChessboardCornersSB(grey, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE);
    if (!found) {
      found = cv::findChessboardCornersSB(grey, pattern, corners,
                                          cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE);
    }
    if (!found || static_cast<int>(corners.size()) != board.CornerCount()) return detection;
    for (int i = 0; i < board.CornerCount(); ++i) {
      detection.corners.push_back(i);
      detection.pixels.emplace_back(corners[i].x, corners[i].y);
    }
    return detection;
  }
  const cv::Ptr<cv::aruco::CharucoBoard> charuco = MakeCharuco(board);
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, charuco->dictionary, marker_corners, marker_ids,
                           cv::aruco::DetectorParameters::create());
  if (marker_ids.empty()) return detection;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, charuco, corners, ids);
  // Two at least: the refinement's window comes from the spacing of neighbouring corners.
  if (static_cast<int>(ids.size()) < std::max(2, options.min_charuco_corners)) return detection;
  // OpenCV 4.6's interpolateCornersCharuco returns its refined corners half a pixel down and to
  // the right of the saddle point (on a drawn board: 360.0 for a corner at 359.5, where
  // cornerSubPix itself finds 359.5), which a calibration takes for a principal-point shift and
  // a bias in c. So the corners are refined again here, in a window that stays inside the white
  // margin between a corner and the markers of its two white squares: 0.8 of that margin, from
  // the median spacing of neighbouring corners.
  std::vector<double> nearest;
  for (std::size_t a = 0; a < corners.size(); ++a) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < corners.size(); ++b) {
      if (a != b) best = std::min(best, static_cast<double>(cv::norm(corners[a] - corners[b])));
    }
    nearest.push_back(best);
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  const double margin = 0.5 * (board.square_m - board.marker_m) / board.square_m;
  const int half =
      std::clamp(static_cast<int>(std::floor(0.8 * margin * nearest[nearest.size() / 2])), 2, 12);
  cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4));
  std::vector<std::pair<int, Eigen::Vector2d>> found;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    found.emplace_back(ids[k], Eigen::Vector2d(corners[k].x, corners[k].y));
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [id, pixel] : found) {
    detection.corners.push_back(id);
    detection.pixels.push_back(pixel);
  }
  return detection;
}

FlatBoardImage DrawCharucoBoard(const CalibrationBoard& board, int pixels_per_square) {
  if (board.type != BoardType::kCharuco) {
    throw InvalidArgumentError("board", "a charuco board", BoardTypeName(board.type));
  }
  if (pixels_per_square < 8) {
    throw InvalidArgumentError("pixels_per_square", ">= 8", std::to_string(pixels_per_square));
  }
  const int margin = pixels_per_square;
  const cv::Size size((board.columns + 1) * pixels_per_square + 2 * margin,
                      (board.rows + 1) * pixels_per_square + 2 * margin);
  cv::Mat drawn;
  MakeCharuco(board)->draw(size, drawn, margin, 1);
  FlatBoardImage flat;
  cv::Mat scaled;
  drawn.convertTo(scaled, CV_32F, 1.0 / 255.0);
  flat.image = internal::FromMat(scaled);
  // The first inner corner is the edge between pixels margin + pps − 1 and margin + pps.
  flat.origin_px = Eigen::Vector2d::Constant(margin + pixels_per_square - 0.5);
  flat.pixels_per_square = pixels_per_square;
  return flat;
}

}  // namespace rtcal::targets
