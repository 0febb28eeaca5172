rtcal_add_gtest(targets detector SOURCES tag_detector_test.cc LIBS ${OpenCV_LIBS})
rtcal_add_gtest(targets target_field SOURCES target_field_test.cc)
rtcal_add_gtest(targets detection_accuracy SOURCES detection_accuracy_test.cc LIBS fmt::fmt)
rtcal_add_gtest(targets calibration SOURCES calibration_test.cc LIBS fmt::fmt ${OpenCV_LIBS})
rtcal_add_gtest(targets reflector_end_to_end
  SOURCES reflector_end_to_end_test.cc LIBS rtcal_test_sim fmt::fmt)
rtcal_add_gtest(targets photo_project SOURCES photo_project_test.cc LIBS fmt::fmt)
rtcal_add_gtest(targets dot_eccentricity SOURCES dot_eccentricity_test.cc)
rtcal_add_gtest(targets dot_detector SOURCES dot_detector_test.cc)
