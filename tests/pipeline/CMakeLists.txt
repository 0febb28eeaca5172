rtcal_add_gtest(pipeline run_project
  SOURCES run_project_test.cc ../adjust/simulated_network.cc LIBS fmt::fmt)
