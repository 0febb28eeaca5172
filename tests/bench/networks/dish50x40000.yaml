# 50 convergent images of a 12 m reflector carrying about 40,000 targets on a 53.2 mm grid (39,957
# and the centre), every image seeing every target: issue 24's "many targets, few images" network
# (2·10⁶ image points; the point elimination and the output size dominate, not the camera
# system). Not a test input: written by hand with
#     build/release/apps/rtcal_ba/rtcal_ba sim tests/bench/networks/dish50x40000.yaml --output DIR
# and run as a project (DIR/project.yaml), or with rtcal_adjust_bench --project DIR/project.yaml.
rtcal_scenario: 1
name: 50 images of a 12 m reflector with 40,000 targets (speed at scale)
seed: 3
reflector:
  focal_length: {value: 4.8, unit: m}
  diameter: {value: 12, unit: m}
  deviations: {kind: random, rms: {value: 1, unit: mm}}
targets:
  kind: grid                   # ids G1 …, row by row from −y; G1 lies on −y
  spacing: {value: 53.2, unit: mm}
  centre_target: C
cameras:
  - id: ff
    calibration: ../../../calib/cameras/fullframe-24mm.yaml
    self_calibration: [c, x0, y0, K1, K2, K3, P1, P2, B1, B2]
stations:
  kind: convergent
  camera: ff
  images: 50
  distance: {value: 15, unit: m}
  elevation_deg: 55
noise:
  image_sigma: {value: 0.02, unit: px}
control:
  rim_levelling: {points: auto, sigma: {value: 0.1, unit: mm}}
  centre: C
  azimuth: {point: G1, axis: x, approximate: {value: 0.01, unit: m}}
  chaining_pins: {from: F1, to: F2, sigma: {value: 0.1, unit: mm}}
  foreground:
    sigma: {value: 0.1, unit: mm}
    unit: m
    points:
      - {id: F1, position: [0, -8, -0.5]}
      - {id: F2, position: [8, 0, -0.5]}
adjustment:
  data_snooping: false
blunders: {fraction: 0.0, size_sigmas: [10, 50]}
