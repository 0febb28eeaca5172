rtcal_add_gtest(report project_report
  SOURCES project_report_test.cc ../adjust/simulated_network.cc
  LIBS nlohmann_json::nlohmann_json fmt::fmt)
