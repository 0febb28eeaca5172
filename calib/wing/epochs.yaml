rtcal_epochs: 1
name: Wing section under load (simulated, after Sherby)
reference: ref
exposure_log: exposures.tsv
model:
  unit: in
  outline: [[-5, -7], [5, -7], [5, 7], [-5, 7]]
  span_axis: y
  root: -7
analysis: {alpha: 0.05, data_snooping: true}
epochs:
  - {id: ref, load: no load, project: ref/project.yaml}
  - {id: P1, load: tip load 1 (0.5 mm down), project: P1/project.yaml}
  - {id: P2, load: tip load 2 (1.0 mm down), project: P2/project.yaml}
  - {id: P3, load: tip load 3 (2.0 mm down), project: P3/project.yaml}
  - {id: T01, load: "oscillation, t = 0.000 s", project: T01/project.yaml, exposure: 1}
  - {id: T02, load: "oscillation, t = 0.020 s", project: T02/project.yaml, exposure: 2}
  - {id: T03, load: "oscillation, t = 0.040 s", project: T03/project.yaml, exposure: 3}
  - {id: T04, load: "oscillation, t = 0.060 s", project: T04/project.yaml, exposure: 4}
  - {id: T05, load: "oscillation, t = 0.080 s", project: T05/project.yaml, exposure: 5}
  - {id: T06, load: "oscillation, t = 0.100 s", project: T06/project.yaml, exposure: 6}
  - {id: T07, load: "oscillation, t = 0.120 s", project: T07/project.yaml, exposure: 7}
  - {id: T08, load: "oscillation, t = 0.140 s", project: T08/project.yaml, exposure: 8}
