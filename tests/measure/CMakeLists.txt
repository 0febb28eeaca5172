# The synthetic dish survey, shared by the tests and the matching benchmark.
add_library(rtcal_test_dish_scene STATIC dish_scene.cc)
target_link_libraries(rtcal_test_dish_scene PUBLIC rtcal::rtcal PRIVATE fmt::fmt)
target_include_directories(rtcal_test_dish_scene PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
rtcal_test_target(rtcal_test_dish_scene)

rtcal_add_gtest(measure automatic_measurement
  SOURCES automatic_measurement_test.cc
  LIBS rtcal_test_dish_scene fmt::fmt)
rtcal_add_gtest(measure dish_survey
  SOURCES dish_survey_test.cc
  LIBS rtcal_test_dish_scene fmt::fmt)
# From rendered photographs (the dot detector's dish survey) through MeasurePhotographs.
rtcal_add_gtest(measure photograph_survey
  SOURCES photograph_survey_test.cc
  LIBS rtcal_test_dish_survey fmt::fmt)
# The whole job on the 48 rendered photographs of the dish survey, against the truth.
rtcal_add_gtest(measure rendered_dish
  SOURCES rendered_dish_test.cc
  LIBS rtcal_test_dish_survey fmt::fmt)
