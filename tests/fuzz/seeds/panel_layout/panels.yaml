rtcal_panels: 1
frame: dish
unit: m
angle_unit: rad
panels:
  - id: square
    polygon: [[1, 1], [3, 1], [3, 2], [1, 2]]
    adjusters: [{id: a, at: [1.1, 1.1]}, {id: b, at: [2.9, 1.1]}, {id: c, at: [2, 1.9]}]
  - id: wedge
    sector: {inner: 4, outer: 5, start: 0, end: 0.5}
    adjusters: [{id: a, at: [4.1, 0.1]}, {id: b, at: [4.9, 0.1]}, {id: c, at: [4.5, 1.0]}]
