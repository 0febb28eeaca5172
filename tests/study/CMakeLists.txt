# The accuracy studies in their reduced, seeded forms (the full ones: rtcal_ba study all).
rtcal_add_gtest(study monte_carlo SOURCES monte_carlo_test.cc LIBS rtcal_test_sim)
rtcal_add_gtest(study accuracy_studies SOURCES accuracy_studies_test.cc LIBS rtcal_test_sim)

# rtcal_ba study from a working directory that is not the checkout: the bundled scenarios are
# found, and the study's files land in study-NAME/ there (--force: ctest runs it again).
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/elsewhere")
add_test(NAME "study/rtcal_ba.study_from_elsewhere"
  COMMAND ${CMAKE_COMMAND}
          "-DCOMMAND=$<TARGET_FILE:rtcal_ba>|study|axes-from-shape|--trials|2|--quiet|--force"
          -DEXPECTED_EXIT=0 "-DEXPECTED_OUTPUT=wrote study-axes-from-shape/axes-from-shape\\.md"
          -P "${PROJECT_SOURCE_DIR}/tests/apps/expect_exit.cmake"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/elsewhere")
set_tests_properties("study/rtcal_ba.study_from_elsewhere" PROPERTIES LABELS study)
