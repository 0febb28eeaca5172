rtcal_add_gtest(report project_report
  SOURCES project_report_test.cc
  LIBS rtcal_test_network nlohmann_json::nlohmann_json fmt::fmt)
rtcal_add_gtest(report toolkit SOURCES toolkit_test.cc)
rtcal_add_gtest(report error_map_figure SOURCES error_map_figure_test.cc LIBS ${OpenCV_LIBS})
target_include_directories(test_report_error_map_figure PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../surface")
rtcal_add_gtest(report elevation_report SOURCES elevation_report_test.cc
  LIBS nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(test_report_elevation_report PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../surface")
rtcal_add_gtest(report panel_files SOURCES panel_files_test.cc)
target_include_directories(test_report_panel_files PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../surface")
rtcal_add_gtest(report surface_report SOURCES surface_report_test.cc LIBS fmt::fmt)
target_include_directories(test_report_surface_report PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../surface")
