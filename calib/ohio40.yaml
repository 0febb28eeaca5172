# The bundled default: a simulated Wild P-30 plate pair of the Ohio State University 40-ft
# reflector in the geometry of Ockert (Photogrammetric Engineering, 1959), whose true surface is
# the one the paper measured. `rtcal_ba sim calib/ohio40.yaml --force` regenerates the directory
# calib/ohio40/ exactly (project.yaml, its CSV files, truth.json); a ctest checks it.
#
# Geometry (the paper: plates roughly perpendicular to the base, "as close to the dish as full
# coverage allows, base as long as stereo coverage allows"), the dish looking up (+z), both
# cameras above it looking down its axis, image x along the base:
#   - distance 25.0 m from the projection centres to the vertex: the rim (r = 6.096 m, 1.693 m
#     above the vertex) spans ±43.2 mm of the 88.4 mm short side, 1 mm inside the format;
#   - base 6.8 m: the far side of the rim reaches 67.2 mm of the 68.35 mm half long side in
#     both images (1.1 mm inside); base : distance = 1 : 3.7.
# Noise: the A-7 operator's reading error of ±0.02 mm at model scale 1:60 is ±1.2 mm on the
# dish; at the image scale c / D = 0.165 / 25.0 that is 1.2 mm × 0.0066 = 0.0079 mm per image
# coordinate. Comparator fiducial readings ±0.002 mm; each plate lies on the comparator shifted
# by some mm and rotated by a fraction of a degree, and the glass is affinely deformed by
# ~1e-5 (removed by the affine interior orientation on the four fiducials).
# Targets: Table II x, y at full scale (model 1:60, left-handed A-7 machine axes, the assigned
# centre (200, 200) on the dish axis), as printed (transcription errors included), plus the
# centre target C at the vertex. True z: the design paraboloid (f = 18 ft) plus the Table IV
# dz of that point (C: 0).
# Datum as in 1959: levelled by the rim (heights of the 16 rim targets 1–16, ±1 mm), the
# centre's x, y assigned, the azimuth by target 1's x (it lies on the +y side; its y, known to
# ±0.1 m, only says which of the two rotations that hold that x is meant), the scale by the
# taped distance between two chaining pins (targets 5 and 13, across the dish, ±2 mm). Two more
# taped distances, centre ring to rim, are checks (truth.json only).
# The two tables are copies of shared/data/ockert1959 (see their headers).
rtcal_scenario: 1
name: Ohio State 40-ft reflector (simulated Wild P-30 plate pair, Ockert 1959)
description: >-
  Simulated plate pair of the Ohio State University 40-ft radio-telescope reflector in the
  1959 geometry; true surface from Table II (x, y) and Table IV (dz) of Ockert (1959).
seed: 1959
reflector:
  focal_length: {value: 18, unit: ft}      # design x² + y² = 72 z (feet)
  diameter: {value: 40, unit: ft}
  deviations: {kind: table, file: projects/ohio-state-1959/table4_z_errors.tsv}
targets:
  kind: file
  file: projects/ohio-state-1959/table2_model_coordinates.tsv # columns x_mm y_mm z_mm (z not used)
  scale: 60
  handedness: left
  axis: [200, 200]                         # the assigned centre, model mm
  centre_target: C
cameras:
  - {id: p30, calibration: cameras/wild-p30.yaml}
stations:
  kind: stereo_normal
  camera: p30
  base: {value: 6.8, unit: m}
  distance: {value: 25.0, unit: m}
noise:
  image_sigma: {value: 0.0079, unit: mm}
  fiducial_sigma: {value: 0.002, unit: mm}
  plate_placement: {shift: {value: 5, unit: mm}, rotation_deg: 0.5}
  plate_deformation: {scale_difference: 2.0e-5, shear: 1.0e-5}
control:
  rim_levelling:
    points: ["1", "2", "3", "4", "5", "6", "7", "8", "9", "10", "11", "12", "13", "14", "15", "16"]
    sigma: {value: 1, unit: mm}
  centre: C
  azimuth: {point: "1", axis: x, approximate: {value: 0.1, unit: m}}
  chaining_pins: {from: "5", to: "13", sigma: {value: 2, unit: mm}}
  check_distances:
    - {from: "57", to: "1", sigma: {value: 2, unit: mm}}
    - {from: "60", to: "9", sigma: {value: 2, unit: mm}}
adjustment:
  data_snooping: {alpha: 0.001}
blunders: {fraction: 0.0, size_sigmas: [10, 50]}   # the printed tables carry their own
surface:                                   # the project's analysis; design from the reflector
  taper: {edge_db: 10, exponent: 2}
  focal_zones: 4
  # Unit weights, as the paper fitted: the surface's own deviations (tens of mm, Table IV) dwarf
  # the points' measurement errors (~3 mm), so weighting by the adjustment's covariances would
  # let the best-measured points' bumps decide the focal length.
  best_fit: {focal_length: free, residual: normal, use_point_covariances: false}
  reference: {focal_length: {value: 17.70, unit: ft}, sigma: {value: 0.02, unit: ft}, source: "Ockert (1959), all least-squares surfaces"}
  ruze_frequencies: {values: [1.42, 5.0, 10.0], unit: GHz}
  error_map: {interval: {value: 10, unit: mm}, axes: construction}   # the paper's Fig. 5
