# A wide-angle plate camera with a larger format: 100 mm principal distance on 13 x 18 cm glass
# plates. The camera of the accuracy study's variant (b): Ockert (1959) expected "a wide-angle
# camera with a larger format" and foreground control to bring the standard error of a point on a
# 40-ft dish to +-3 mm. Not a particular instrument: a representative metric camera of the kind
# (terrestrial phototheodolites and small-format aerial cameras of the 1950s used 100 mm lenses on
# 13 x 18 cm plates), with the P-30's fiducial layout.
#
# Every value here is NOMINAL. Image format 170 x 120 mm (coverage 2 atan(85/100) = 80 deg by
# 2 atan(60/100) = 62 deg), a nominally distortion-free lens.
#
# Schema: include/rtcal/camera/camera_calibration.h. Image frame x right, y down (positive, seen
# looking at the scene), origin at the fiducial centre.
format: rtcal-camera
version: 1
name: wide-angle-plate-100mm
description: "Wide-angle plate camera, 100 mm, 13 x 18 cm glass plates (nominal values)"
kind: plate
units:
  length: mm
image_frame: x-right-y-down
lens:
  f_number: 8
interior:
  status: nominal
  c: 100.0
  x0: 0.0
  y0: 0.0
distortion:
  status: nominal
  k1: 0.0                   # mm^-2
  k2: 0.0                   # mm^-4
  k3: 0.0                   # mm^-6
  p1: 0.0                   # mm^-1
  p2: 0.0                   # mm^-1
  b1: 0.0
  b2: 0.0
plate:
  size: {width: 180.0, height: 130.0}      # glass plate
  format: {width: 170.0, height: 120.0}    # image area
  fiducial_tolerance: 0.015                # mm; a comparator reads to 0.001-0.002 mm
  fiducials:
    status: nominal
    marks:
      - {id: "left", x: -84.0, y: 0.0}
      - {id: "right", x: 84.0, y: 0.0}
      - {id: "top", x: 0.0, y: -59.0}
      - {id: "bottom", x: 0.0, y: 59.0}
