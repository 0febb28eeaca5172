# The Ohio State University 40-ft radio-telescope reflector, measured by Ockert (1959) with a
# Wild P-30 phototheodolite and a Wild A-7 Autograph. Table II: 62 points of the levelled model,
# model scale 1:60, millimetres, left-handed machine axes (copied from ../shared/data/ockert1959,
# exactly as printed — including its transcription errors, which the fit must find).
rtcal_surface: 1
name: Ohio State 40-ft reflector (Ockert 1959, Table II)
points:
  file: table2_model_coordinates.tsv   # columns x_mm y_mm z_mm: unit from the header
  scale: 60                            # model 1:60 -> full scale
  handedness: left                     # Wild A-7 machine axes
design:
  k: {value: 72, unit: ft}             # x^2 + y^2 = 72 z (feet): f = 18 ft
construction_axes:                     # Ockert's axes A: the model as the operator levelled it
  kind: given
  vertex: [200, 200, 166.70]           # the assigned centre, model mm in the machine frame
  estimate_vertex_height: true
best_fit:
  focal_length: free
  residual: normal
general_quadric: true
paper_mode: true
snooping_alpha: 0.001
taper: {edge_db: 10, exponent: 2}
focal_zones: 4
ruze_frequencies: {values: [1.42, 5.0, 10.0], unit: GHz}
reference: {focal_length: {value: 17.70, unit: ft}, sigma: {value: 0.02, unit: ft}, source: "Ockert (1959), all least-squares surfaces"}
error_map: {interval: {value: 10, unit: mm}, axes: construction}   # the paper's Fig. 5
output:
  directory: results
  unit: mm
