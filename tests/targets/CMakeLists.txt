rtcal_add_gtest(targets detector SOURCES tag_detector_test.cc LIBS ${OpenCV_LIBS})
rtcal_add_gtest(targets target_field SOURCES target_field_test.cc)
rtcal_add_gtest(targets detection_accuracy SOURCES detection_accuracy_test.cc LIBS fmt::fmt)
rtcal_add_gtest(targets calibration SOURCES calibration_test.cc LIBS fmt::fmt ${OpenCV_LIBS})
