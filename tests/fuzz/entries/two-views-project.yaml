# Fuzz entry (tests/fuzz/CMakeLists.txt): the smallest project that reads an image's measurement
# table and its fiducial table, so a fuzzed table is read the way a real run reads it without
# re-reading every other table of calib/ohio40 per input. Every point needs two images, so the
# measurement table is named twice: as the comparator plate it is (with its fiducials) and in the
# image frame. Copied as calib/fuzz/.
rtcal_project: 1
name: fuzz entry, one table seen twice
frame: {handedness: right, unit: m}
cameras:
  - {id: p30, calibration: ../cameras/wild-p30.yaml}
images:
  - id: left
    camera: p30
    frame: comparator
    measurements: ../ohio40/left.csv
    fiducials: ../ohio40/left-fiducials.csv
    fiducial_transform: auto
    sigma: {value: 0.0079, unit: mm}
  - {id: again, camera: p30, frame: image, measurements: ../ohio40/left.csv,
     sigma: {value: 0.0079, unit: mm}}
