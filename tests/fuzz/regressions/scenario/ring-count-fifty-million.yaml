# The accuracy study's modern network (docs/accuracy-studies.md, `rtcal_ba study modern-network`):
# a 12 m reflector (f/D 0.4) with 289 retro-reflective targets in eight rings and one at the
# vertex, photographed by a calibrated 45 MP full-frame camera with a 24 mm lens from 40 stations
# on a ring 15 m from a point on the axis, 55 deg above the aperture plane, every other image
# rolled 90 deg; image noise 1/50 px, the commercial systems' target-centring figure; the
# camera self-calibrated (all ten parameters free).
#
# The study turns the datum into a free network (inner constraints over all targets, no
# control, no distances) and compares shape with the truth; the control below is what a run of
# this scenario as a project (`rtcal_ba sim`, then `rtcal_ba`) uses: levelled rim, the centre, an
# azimuth target and a 12 m scale bar (±0.1 mm).
rtcal_scenario: 1
name: modern 12 m reflector network (accuracy study)
seed: 1
reflector:
  focal_length: {value: 4.8, unit: m}
  diameter: {value: 12, unit: m}
  deviations: {kind: random, rms: {value: 1, unit: mm}}
targets:
  kind: rings                  # ids R1-01 …; ring 1 innermost, target 01 on +x
  rings:
    - {radius: {value: 0.75, unit: m}, count: 50000000}
    - {radius: {value: 1.50, unit: m}, count: 16}
    - {radius: {value: 2.25, unit: m}, count: 24}
    - {radius: {value: 3.00, unit: m}, count: 32}
    - {radius: {value: 3.75, unit: m}, count: 40}
    - {radius: {value: 4.50, unit: m}, count: 48}
    - {radius: {value: 5.25, unit: m}, count: 56}
    - {radius: {value: 5.95, unit: m}, count: 64}
  centre_target: C
cameras:
  - id: ff
    calibration: ../cameras/fullframe-24mm.yaml
    self_calibration: [c, x0, y0, K1, K2, K3, P1, P2, B1, B2]
stations:
  kind: convergent
  camera: ff
  images: 40
  distance: {value: 15, unit: m}
  elevation_deg: 55
noise:
  image_sigma: {value: 0.02, unit: px}
control:
  rim_levelling: {points: auto, sigma: {value: 0.1, unit: mm}}
  centre: C
  azimuth: {point: R8-01, axis: y, approximate: {value: 0.01, unit: m}}   # R8-01 lies on +x
  chaining_pins: {from: R8-01, to: R8-33, sigma: {value: 0.1, unit: mm}}
adjustment:
  data_snooping: {alpha: 0.001}
blunders: {fraction: 0.0, size_sigmas: [10, 50]}
