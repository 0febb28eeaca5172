# rtcal calibration project (schema: docs/project-format.md)
rtcal_project: 1
name: Wing section under load (simulated, after Sherby) — epoch P1
description: 14 x 10 in wing section, 1-in grid, plugs 0.250/0.500/0.880 in, Santoni pair at 5.2 m
frame: {handedness: right, unit: m}
cameras:
  - id: santoni
    calibration: ../../cameras/santoni-100cm.yaml
images:
  - id: I01
    camera: santoni
    frame: comparator
    measurements: I01.csv
    fiducials: I01-fiducials.csv
    fiducial_transform: auto
    sigma: {value: 0.003, unit: mm}
  - id: I02
    camera: santoni
    frame: comparator
    measurements: I02.csv
    fiducials: I02-fiducials.csv
    fiducial_transform: auto
    sigma: {value: 0.003, unit: mm}
control: {file: control.csv, frame: site}
adjustment:
  datum: control
  robust_loss: {kind: none, scale: 3}
  data_snooping: false
  variance_components: false
  chi_square_alpha: 0.01
  max_iterations: 100
output: {directory: results, unit: mm}
