rtcal_add_gtest(report project_report
  SOURCES project_report_test.cc
  LIBS rtcal_test_network nlohmann_json::nlohmann_json fmt::fmt)
