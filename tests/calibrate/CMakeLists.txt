rtcal_add_gtest(calibrate opencv_stereo SOURCES opencv_stereo_test.cc LIBS ${OpenCV_LIBS})
