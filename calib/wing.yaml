# The bundled wing-deflection example: a simulated measurement after Sherby (the seed's third
# system, ../shared/seed/NOTES.md section 3). A 14" x 10" wing section flush in a plywood board
# with a scribed 1-inch grid, three machined height plugs, two Santoni phototheodolites with
# 100 cm lenses on a bar, a reference epoch, three static load cases of a cantilever under a tip
# load, and a dynamic series of eight stereo pairs of the wing oscillating after release.
# Regenerate the folder calib/wing/ with
#   rtcal_ba deflection-sim calib/wing.yaml --force
# and analyse it with
#   rtcal_ba deflection calib/wing/epochs.yaml --output build/wing
# Schema: include/rtcal/deflection/wing_simulation.h.
rtcal_deflection_scenario: 1
name: Wing section under load (simulated, after Sherby)
description: "14 x 10 in wing section, 1-in grid, plugs 0.250/0.500/0.880 in, Santoni pair at 5.2 m"
seed: 1963
unit: in                        # of every bare layout number below
camera: {id: santoni, calibration: cameras/santoni-100cm.yaml}
stations: {distance: {value: 5.2, unit: m}, elevation_deg: 80}   # base about 1.8 m on the bar
noise:
  image_sigma: {value: 0.003, unit: mm}       # comparator reading of a target image
  fiducial_sigma: {value: 0.002, unit: mm}
  plate_placement: {shift: {value: 2, unit: mm}, rotation_deg: 0.5}
wing: {chord: 10, span: 14, chord_targets: 5, span_targets: 7}
board:
  half_width: 6                 # the grid's measured part: x in [-6, 6], y in [-8, 8]
  half_length: 8
  grid: 1                       # scribed 1-inch grid
  control_every: 2              # every second intersection off the wing is measured control
  sigma: {value: 0.001, unit: in}
plugs:
  - {id: H1, height: 0.250, at: [-5, -8]}
  - {id: H2, height: 0.500, at: [5, -8]}
  - {id: H3, height: 0.880, at: [5, 8]}
loads:                          # the first is the reference; tip: deflection of the tip along +z
  - {id: ref, load: "no load", tip: {value: 0, unit: mm}}
  - {id: P1, load: "tip load 1 (0.5 mm down)", tip: {value: -0.5, unit: mm}}
  - {id: P2, load: "tip load 2 (1.0 mm down)", tip: {value: -1.0, unit: mm}}
  - {id: P3, load: "tip load 3 (2.0 mm down)", tip: {value: -2.0, unit: mm}}
dynamic:                        # released from 1.5 mm: a decaying 6 Hz oscillation
  samples: 8
  interval_s: 0.02
  frequency_hz: 6
  damping_per_s: 2
  amplitude: {value: -1.5, unit: mm}
  simultaneity: {bias_ms: 0.4, sigma_ms: 0.3}   # second camera after the first
analysis: {alpha: 0.05}
