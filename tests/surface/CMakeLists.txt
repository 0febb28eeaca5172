rtcal_add_gtest(surface error_map SOURCES error_map_test.cc LIBS ${OpenCV_LIBS})
