# A printed calibration board: 10 x 7 tag36h11 tags (ids 0-69) of 30 mm (edge of the black
# square) at 40 mm pitch, measured at their corners. Board frame: x along a row, y down the
# columns, z = x cross y into the board (right-handed), origin at the centre of tag 0.
# Schema: docs/targets.md (include/rtcal/targets/target_field.h).
rtcal_targets: 1
name: calibration board 10 x 7, 30 mm tag36h11
family: tag36h11
tag_size: {value: 30, unit: mm}
measure: corners
coordinates: {unit: mm, handedness: right, sigma: {value: 0, unit: mm}}
board:
  columns: 10
  rows: 7
  first_id: 0
  pitch: {value: 40, unit: mm}
