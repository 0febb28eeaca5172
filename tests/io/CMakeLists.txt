rtcal_add_gtest(io points_file SOURCES points_file_test.cc)
rtcal_add_gtest(io surface_job SOURCES surface_job_test.cc)
rtcal_add_gtest(io surface_results SOURCES surface_results_test.cc LIBS nlohmann_json::nlohmann_json)
rtcal_add_gtest(io bal_file SOURCES bal_file_test.cc LIBS BZip2::BZip2)
