# rtcal calibration project (schema: docs/project-format.md)
rtcal_project: 1
name: Ohio State 40-ft reflector (simulated Wild P-30 plate pair, Ockert 1959)
description: Simulated plate pair of the Ohio State University 40-ft radio-telescope reflector in the 1959 geometry; true surface from Table II (x, y) and Table IV (dz) of Ockert (1959).
frame: {handedness: right, unit: m}
cameras:
  - id: p30
    calibration: ../cameras/wild-p30.yaml
images:
  - id: left
    camera: p30
    frame: comparator
    measurements: left.csv
    fiducials: left-fiducials.csv
    fiducial_transform: auto
    sigma: {value: 0.0079, unit: mm}
  - id: right
    camera: p30
    frame: comparator
    measurements: right.csv
    fiducials: right-fiducials.csv
    fiducial_transform: auto
    sigma: {value: 0.0079, unit: mm}
control: {file: control.csv, frame: site}
distances:
  - {from: 5, to: 13, distance: {value: 12.1615179683, unit: m}, sigma: {value: 2, unit: mm}}
adjustment:
  datum: control
  robust_loss: {kind: none, scale: 3}
  data_snooping: {alpha: 0.001, power: 0.8, max_removals: 1000}
  variance_components: false
  chi_square_alpha: 0.01
  max_iterations: 100
surface:
  reference: {focal_length: {value: 17.7, unit: ft}, sigma: {value: 0.02, unit: ft}, source: "Ockert (1959), all least-squares surfaces"}
  design:
    focal_length: {value: 5.4864, unit: m}
  construction_axes:
    kind: rim
    rim_points: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
    estimate_vertex_height: true
  best_fit:
    focal_length: free
    fix_tilts: false
    fix_lateral_shift: false
    residual: normal
    use_point_covariances: false
  general_quadric: true
  snooping_alpha: 0.001
  taper: {edge_db: 10, exponent: 2}
  focal_zones: 4
  ruze_frequencies: {values: [1.42, 5, 10], unit: GHz}
  error_map: {interval: {value: 10, unit: mm}, axes: construction}
output: {directory: results, unit: mm}
