target_sources(rtcal PRIVATE
  camera_calibration.cc
  collinearity_model.cc
  digital_sensor.cc
  interior_orientation.cc)
# yaml-cpp reads the calibration files.
target_link_libraries(rtcal PRIVATE yaml-cpp)
