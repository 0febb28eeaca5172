#orient : forward intersection, resection, absolute(and relative) orientation.The Ceres and
#OpenCV code sits in these few translation units; least_squares.h is their private shared part.
target_sources(
    rtcal PRIVATE absolute_orientation.cc intersection.cc relative_orientation.cc resection.cc)
    target_link_libraries(rtcal PRIVATE Ceres::ceres ${OpenCV_LIBS})
