rtcal_add_gtest(io points_file SOURCES points_file_test.cc)
