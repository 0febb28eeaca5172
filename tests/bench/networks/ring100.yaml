# A convergent ring of 100 images round a 12 m reflector of 2,000 targets, every image seeing every
# target: the network issue 24 measures speed at scale on (its start pair search, its dense
# reduced camera system, its output size). Not a test input: written by hand with
#     build/release/apps/rtcal_ba/rtcal_ba sim tests/bench/networks/ring100.yaml --output DIR
# and run as a project (DIR/project.yaml). Derived from calib/studies/modern-12m.yaml.
rtcal_scenario: 1
name: ring of 100 images, 2000 targets (speed at scale)
seed: 1
reflector:
  focal_length: {value: 4.8, unit: m}
  diameter: {value: 12, unit: m}
  deviations: {kind: random, rms: {value: 1, unit: mm}}
targets:
  kind: rings                  # ids R1-01 …; ring 1 innermost, target 01 on +x
  rings:
    - {radius: {value: 0.75, unit: m}, count: 50}
    - {radius: {value: 1.50, unit: m}, count: 100}
    - {radius: {value: 2.25, unit: m}, count: 150}
    - {radius: {value: 3.00, unit: m}, count: 200}
    - {radius: {value: 3.75, unit: m}, count: 300}
    - {radius: {value: 4.50, unit: m}, count: 350}
    - {radius: {value: 5.25, unit: m}, count: 400}
    - {radius: {value: 5.95, unit: m}, count: 450}
  centre_target: C
cameras:
  - id: ff
    calibration: ../../../calib/cameras/fullframe-24mm.yaml
    self_calibration: [c, x0, y0, K1, K2, K3, P1, P2, B1, B2]
stations:
  kind: convergent
  camera: ff
  images: 100
  distance: {value: 15, unit: m}
  elevation_deg: 55
noise:
  image_sigma: {value: 0.02, unit: px}
control:
  rim_levelling: {points: auto, sigma: {value: 0.1, unit: mm}}
  centre: C
  azimuth: {point: R8-01, axis: y, approximate: {value: 0.01, unit: m}}   # R8-01 lies on +x
  chaining_pins: {from: R8-01, to: R8-226, sigma: {value: 0.1, unit: mm}}
adjustment:
  data_snooping: false
blunders: {fraction: 0.0, size_sigmas: [10, 50]}
