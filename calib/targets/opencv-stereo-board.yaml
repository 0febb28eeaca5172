# The printed chessboard of OpenCV's stereo sample photographs (../shared/data/opencv-stereo,
# samples/data/left01.jpg … right14.jpg): 10 × 7 squares, 9 × 6 inner corners. Its square size
# is not stated anywhere, so lengths are in board squares (docs/calibration.md).
# Board frame: right-handed, origin at the first inner corner, x along the columns, y along the
# rows, z = x × y into the board.
rtcal_board: 1
name: opencv-stereo
description: "OpenCV's sample stereo chessboard, 9 x 6 inner corners, square size unknown"
type: chessboard
inner_corners: {columns: 9, rows: 6}
square: {value: 1, unit: square}
