rtcal_add_gtest(pipeline run_project
  SOURCES run_project_test.cc LIBS rtcal_test_network fmt::fmt)
