rtcal_epochs: 1
name: "Wing section, two epochs (fuzz seed: the bundled set reads twelve projects per input)"
reference: ref
exposure_log: exposures.tsv
model: {unit: in, outline: [[-5, -7], [5, -7], [5, 7], [-5, 7]], span_axis: y, root: -7}
analysis: {alpha: 0.05, data_snooping: true}
epochs:
  - {id: ref, load: no load, project: ref/project.yaml}
  - {id: T01, load: "oscillation, t = 0.000 s", project: T01/project.yaml, exposure: 1}
