rtcal_surface: 1
points:
  file: ../../../calib/projects/ohio-state-1959/table2_model_coordinates.tsv
design:
  focal_length: {value: 18, unit: ft}
snooping_alfa: 0.001   # misspelt on purpose: must be rejected with its line
