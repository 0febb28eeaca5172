# A convergent digital network for end-to-end tests: 8 images of a 12 m dish (grid targets at
# 1.5 m and the centre) from a ring 16 m away at 60° elevation, alternately rolled 90°; rim
# heights, centre, azimuth, two foreground control points with a taped distance; 2 % blunders
# of 10–50 sigma, all detectable.
rtcal_scenario: 1
name: convergent digital network
seed: 11
reflector:
  focal_length: {value: 4.8, unit: m}
  diameter: {value: 12, unit: m}
targets:
  kind: grid
  spacing: {value: 1.5, unit: m}
  centre_target: C
cameras:
  - {id: ff, calibration: ../../../calib/cameras/fullframe-24mm.yaml}
stations:
  kind: convergent
  camera: ff
  images: 8
  distance: {value: 16, unit: m}
  elevation_deg: 60
noise:
  image_sigma: {value: 0.1, unit: px}
control:
  rim_levelling: {points: auto, sigma: {value: 1, unit: mm}}
  centre: C
  azimuth: {point: G1, axis: x, approximate: {value: 0.1, unit: m}}   # G1 lies on −y
  chaining_pins: {from: F1, to: F2, sigma: {value: 1, unit: mm}}
  foreground:
    sigma: {value: 1, unit: mm}
    unit: m
    points:
      - {id: F1, position: [0, -8, -0.5]}
      - {id: F2, position: [8, 0, -0.5]}
adjustment:
  data_snooping: {alpha: 0.001}
blunders: {fraction: 0.02, size_sigmas: [10, 50]}
