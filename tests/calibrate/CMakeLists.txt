rtcal_add_gtest(calibrate opencv_stereo SOURCES opencv_stereo_test.cc LIBS ${OpenCV_LIBS})
rtcal_add_gtest(calibrate charuco SOURCES charuco_test.cc LIBS ${OpenCV_LIBS})
rtcal_add_gtest(calibrate board_file SOURCES board_file_test.cc)
rtcal_add_gtest(calibrate rig_file SOURCES rig_file_test.cc)
