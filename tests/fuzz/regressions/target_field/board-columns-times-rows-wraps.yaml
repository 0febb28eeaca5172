rtcal_targets: 1
name: calibration board 10 x 7, 30 mm tag36h11
family: tag36h11
tag_size: {value: 30, unit: mm}
measure: corners
coordinates: {unit: mm, handedness: right, sigma: {value: 0, unit: mm}}
board:
  columns: 65536
  rows: 65536
  first_id: 0
  pitch: {value: 40, unit: mm}
