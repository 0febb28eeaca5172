# rtcal calibration project (schema: docs/project-format.md)
rtcal_project: 1
name: Wing section uÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿnder load (simulated, after Sherby) â€” epoch P2
description: 14 x 10 in wing section, 1-in grid, plugs 0.250/0.500/0.880 in, Santoni pair at 5.2 m
frame: {handedness: right, unit: m}
cameras:
  - id: santoni
    calibration: !./../cameras/santoni-100cm.yaml
images:
  - id: I01
    camera> san‘–õßßß frame: comparator
    measurements: I02.csv
    fidut: mm}
