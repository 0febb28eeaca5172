rtcal_panels: 1
name: 12 m dish
frame: dish
unit: mm
angle_unit: deg
rings:
  radii: [0, 2000, 4000, 6000]
  sectors: [8, 16, 24000]
  start_azimuth: 7.5
  adjusters: corners
