target_sources(rtcal PRIVATE
  camera_calibration.cc
  collinearity_model.cc
  digital_sensor.cc
  interior_orientation.cc
  opencv_intrinsics.cc)
# yaml-cpp reads the calibration files. OpenCV is not linked: rtcal/camera/opencv.h is an inline,
# opt-in adapter over the plain numbers of opencv_intrinsics.h.
target_link_libraries(rtcal PRIVATE yaml-cpp)
