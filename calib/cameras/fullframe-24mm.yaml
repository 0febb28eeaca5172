# A modern wide-angle, larger-format metric set-up: a 45-megapixel full-frame digital camera
# (8256 x 5504 pixels of 4.35 um, 35.9 x 23.9 mm) with a 24 mm wide-angle lens, stopped down to
# f/8, focus fixed and taped. Coverage about 73 deg x 52 deg. This is the "wide-angle camera with a
# larger format" that the 1959 paper recommends; the simulator and the studies use it.
#
# The distortion is REPRESENTATIVE, not a certificate of one unit: magnitudes typical of a
# self-calibrated 24 mm full-frame lens (barrel with a moustache turn, about -58 px at the image
# corners; decentring below a pixel; a small affinity). Status nominal for that reason. The shear
# b2 is not significant for such sensors and is zero, which keeps the set-up expressible in
# OpenCV's model.
#
# Schema: include/rtcal/camera/camera_calibration.h. Image frame x right, y down, origin at the
# sensor centre (pixel (4127.5, 2751.5)).
format: rtcal-camera
version: 1
name: fullframe-24mm
description: "45 MP full-frame digital camera, 24 mm f/8 wide-angle lens, fixed focus (representative distortion)"
kind: digital
units:
  length: mm
  pixel_pitch: um
image_frame: x-right-y-down
lens:
  f_number: 8
interior:
  status: nominal
  c: 24.35                  # focused at about 5 m
  x0: 0.082
  y0: -0.051
distortion:
  status: nominal
  k1: -4.0e-5               # mm^-2
  k2: 6.0e-8                # mm^-4
  k3: -6.0e-11              # mm^-6
  p1: 2.1e-6                # mm^-1
  p2: -1.4e-6               # mm^-1
  b1: -2.0e-5
  b2: 0.0
sensor:
  width_px: 8256
  height_px: 5504
  pixel_pitch: {x: 4.35, y: 4.35}
