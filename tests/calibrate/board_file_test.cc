// Board definition files: the fields, the corners' frame, and the located errors.

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/targets/calibration_board.h"

namespace rtcal::targets {
namespace {

TEST(CalibrationBoardFile, ReadsTheBundledOpenCvStereoBoard) {
  const CalibrationBoard b = ReadCalibrationBoard(std::string(RTCAL_SOURCE_DIR) +
                                                  "/calib/targets/opencv-stereo-board.yaml");
  EXPECT_EQ(b.type, BoardType::kChessboard);
  EXPECT_EQ(b.columns, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_TRUE(b.in_squares);
  EXPECT_EQ(b.square_m, 1.0);
  EXPECT_STREQ(b.LengthUnitName(), "squares");
  // Corner 10 is row 1, column 1: one square along x and y.
  EXPECT_EQ(b.CornerInBoard(10), Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(b.CornerId(10), "r1c1");
}

TEST(CalibrationBoardFile, ReadsAMetricCharucoBoard) {
  const CalibrationBoard b = ParseCalibrationBoard(
      "rtcal_board: 1\nname: c\ntype: charuco\ninner_corners: {columns: 4, rows: 3}\n"
      "square: {value: 40, unit: mm}\nmarker: {value: 30, unit: mm}\ndictionary: DICT_5X5_100\n",
      "t");
  EXPECT_EQ(b.type, BoardType::kCharuco);
  EXPECT_DOUBLE_EQ(b.square_m, 0.040);
  EXPECT_DOUBLE_EQ(b.marker_m, 0.030);
  EXPECT_FALSE(b.in_squares);
  EXPECT_DOUBLE_EQ(b.CornerInBoard(5).x(), 0.040);
}

// The error names the field and the line.
void ExpectError(const std::string& yaml, const std::string& field, const std::string& text) {
  try {
    ParseCalibrationBoard(yaml, "board.yaml");
    FAIL() << "accepted:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, field) << e.what();
    EXPECT_GT(e.location().line, 0) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("board.yaml"), std::string::npos) << e.what();
  }
}

TEST(CalibrationBoardFile, RefusesMalformedBoardsWithLocatedErrors) {
  const std::string head = "rtcal_board: 1\nname: b\n";
  ExpectError(head +
                  "type: circles\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 1, unit: square}\n",
              "type", "chessboard, charuco");
  ExpectError(head +
                  "type: chessboard\ninner_corners: {columns: 1, rows: 6}\n"
                  "square: {value: 1, unit: square}\n",
              "inner_corners.columns", ">= 2");
  // A side too many to print, and one whose (columns + 1) × (rows + 1) overflowed an int when the
  // charuco board's markers were counted.
  ExpectError(head +
                  "type: chessboard\ninner_corners: {columns: 9, rows: 1001}\n"
                  "square: {value: 1, unit: square}\n",
              "inner_corners.rows", "at most 1000");
  ExpectError(head +
                  "type: charuco\ninner_corners: {columns: 2147483647, rows: 6}\n"
                  "square: {value: 25, unit: mm}\nmarker: {value: 20, unit: mm}\n"
                  "dictionary: DICT_4X4_50\n",
              "inner_corners.columns", "at most 1000");
  ExpectError(head +
                  "type: chessboard\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 2, unit: square}\n",
              "square.value", "must be 1");
  ExpectError(head +
                  "type: chessboard\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 25, unit: mm}\ndictionary: DICT_4X4_50\n",
              "dictionary", "charuco boards only");
  ExpectError(head +
                  "type: charuco\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 25, unit: mm}\nmarker: {value: 30, unit: mm}\n"
                  "dictionary: DICT_4X4_50\n",
              "marker", "smaller than the square");
  ExpectError(head +
                  "type: charuco\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 25, unit: mm}\nmarker: {value: 20, unit: mm}\n"
                  "dictionary: DICT_9X9_1\n",
              "dictionary", "DICT_4X4_50");
  // 10 × 7 squares hold 35 markers; DICT_4X4_50 has enough, a 15 × 13 board needs 97.
  ExpectError(head +
                  "type: charuco\ninner_corners: {columns: 14, rows: 12}\n"
                  "square: {value: 25, unit: mm}\nmarker: {value: 20, unit: mm}\n"
                  "dictionary: DICT_4X4_50\n",
              "dictionary", "the board needs 97");
  ExpectError(head +
                  "type: chessboard\ninner_corners: {columns: 9, rows: 6}\n"
                  "square: {value: 1, unit: square}\nsquares: 3\n",
              "squares", "is not a known field here");
}

}  // namespace
}  // namespace rtcal::targets
