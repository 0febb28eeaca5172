# orient: forward intersection, resection, relative and absolute orientation, network
# initialisation. The Ceres and OpenCV code sits in the four solver translation units;
# least_squares.h is their private shared part (network_initialisation.cc uses only the public API).
target_sources(rtcal PRIVATE
  absolute_orientation.cc
  intersection.cc
  network_initialisation.cc
  relative_orientation.cc
  resection.cc)
target_link_libraries(rtcal PRIVATE Ceres::ceres ${OpenCV_LIBS})
