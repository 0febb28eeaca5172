# Fuzz entry (tests/fuzz/CMakeLists.txt): a range job of one camera, whose table is fuzzed, with
# the first 40 exposures of its log (range-camera-exposures.tsv). Copied as calib/fuzz/.
rtcal_range: 1
units: {length: m, angle: deg, time: s}
frame: east-north-up
site: {latitude_deg: 32.38, longitude_deg: -106.48, height_m: 1200.0}
stations:
  - id: C1
    kind: camera
    camera: ../cameras/fullframe-24mm.yaml
    image_sigma_px: 0.2
    control: ../range/C1-control.csv
    observations: ../range/C1.csv
    exposure_log: range-camera-exposures.tsv
    exposure_log_origin_ns: 1000000000000
