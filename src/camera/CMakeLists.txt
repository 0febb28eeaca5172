target_sources(rtcal PRIVATE
  camera_calibration.cc
  collinearity_model.cc
  digital_sensor.cc
  interior_orientation.cc
  opencv_intrinsics.cc)
# The calibration files are read through io's YAML field reader. OpenCV is not linked:
# rtcal/camera/opencv.h is an inline, opt-in adapter over the plain numbers of opencv_intrinsics.h.
