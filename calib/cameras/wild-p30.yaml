# Wild P-30 phototheodolite: a metric plate camera on a Wild T-2 one-second theodolite.
# The camera of the Ohio State 40-ft reflector survey (Ockert, Photogrammetric Engineering 1959):
# principal distance 165 mm, f/12, 150 x 100 mm glass plates, fixed focus, nominally
# distortion-free lens, coverage about 45 deg x 30 deg.
#
# Every value here is NOMINAL (a design or published figure), none is calibrated: the paper gives
# no calibration certificate. The image format is derived from the stated coverage
# (2 * 165 mm * tan(22.5 deg) = 136.7 mm, 2 * 165 mm * tan(15 deg) = 88.4 mm); the fiducial layout
# is the phototheodolite's usual one, four marks at the middle of the format edges, whose
# connecting lines cross at the principal point. Replace them with the plate camera's certificate
# values when there is one, and set the status to calibrated.
#
# Schema: include/rtcal/camera/camera_calibration.h. Image frame x right, y down (positive, seen
# looking at the scene), origin at the fiducial centre.
format: rtcal-camera
version: 1
name: wild-p30
description: "Wild P-30 phototheodolite, 165 mm f/12, 150 x 100 mm glass plates (nominal values)"
kind: plate
units:
  length: mm
image_frame: x-right-y-down
lens:
  f_number: 12
interior:
  status: nominal
  c: 165.0
  x0: 0.0
  y0: 0.0
distortion:
  status: nominal           # "nominally distortion-free": every coefficient zero
  k1: 0.0                   # mm^-2
  k2: 0.0                   # mm^-4
  k3: 0.0                   # mm^-6
  p1: 0.0                   # mm^-1
  p2: 0.0                   # mm^-1
  b1: 0.0
  b2: 0.0
plate:
  size: {width: 150.0, height: 100.0}      # glass plate
  format: {width: 136.7, height: 88.4}     # image area, from the coverage 45 deg x 30 deg
  fiducial_tolerance: 0.015                # mm; a comparator reads to 0.001-0.002 mm
  fiducials:
    status: nominal
    marks:
      - {id: "left", x: -68.0, y: 0.0}
      - {id: "right", x: 68.0, y: 0.0}
      - {id: "top", x: 0.0, y: -44.0}
      - {id: "bottom", x: 0.0, y: 44.0}
