rtcal_targets: 1
name: dish survey, coded targets and dots
family: tag36h11
tag_size: {value: 120, unit: mm}
measure: centre
point_names: {centre: "C{id}", corner: "C{id}-{k}"}
coordinates: {unit: m, sigma: {value: 0, unit: mm}}
tags:
  - {id: 0, point: BAR1A}
  - {id: 1, point: BAR1B}
  - {id: 2, centre: [0, 0, 0]}
dots:
  diameter: {value: 12, unit: mm}
  centre: ellipse-fit
  point_name: "D{n}"
  detector: {min_diameter_px: 4, max_diameter_px: 40, min_contrast: 0.1, min_axis_ratio: 0.3,
             max_ellipse_rms_px: 0.3}
scale_bars:
  - {from: BAR1A, to: BAR1B, length: {value: 1500.12, unit: mm}, sigma: {value: 0.05, unit: mm}}
  - {from: C5, to: C6, length: {value: 2, unit: m}, sigma: {value: 0.1, unit: mm}}
