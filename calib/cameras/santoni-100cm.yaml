# Santoni phototheodolite with a 100 cm auxiliary lens: a metric plate camera for close-range
# stereo work on 10 x 15 cm glass plates. The camera pair of the wing-deflection measurements
# (Sherby; the seed's third system, ../shared/seed/NOTES.md section 3).
#
# Every value here is NOMINAL (a design figure), none is calibrated: the principal distance is the
# auxiliary lens's 100 cm, the format the plate less a 5 mm margin, the fiducials the usual four
# marks at the middle of the format edges. Replace them with the certificate values when there
# is one, and set the status to calibrated.
#
# Schema: include/rtcal/camera/camera_calibration.h. Image frame x right, y down (positive, seen
# looking at the scene), origin at the fiducial centre.
format: rtcal-camera
version: 1
name: santoni-100cm
description: "Santoni phototheodolite, 100 cm auxiliary lens, 150 x 100 mm glass plates (nominal values)"
kind: plate
units:
  length: mm
image_frame: x-right-y-down
lens:
  f_number: 16
interior:
  status: nominal
  c: 1000.0
  x0: 0.0
  y0: 0.0
distortion:
  status: nominal           # a long-focus lens: every coefficient zero
  k1: 0.0                   # mm^-2
  k2: 0.0                   # mm^-4
  k3: 0.0                   # mm^-6
  p1: 0.0                   # mm^-1
  p2: 0.0                   # mm^-1
  b1: 0.0
  b2: 0.0
plate:
  size: {width: 150.0, height: 100.0}      # glass plate
  format: {width: 140.0, height: 90.0}     # image area
  fiducial_tolerance: 0.015                # mm; a comparator reads to 0.001-0.002 mm
  fiducials:
    status: nominal
    marks:
      - {id: "left", x: -70.0, y: 0.0}
      - {id: "right", x: 70.0, y: 0.0}
      - {id: "top", x: 0.0, y: -45.0}
      - {id: "bottom", x: 0.0, y: 45.0}
