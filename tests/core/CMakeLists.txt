rtcal_add_gtest(core errors SOURCES error_test.cc)
rtcal_add_gtest(core units SOURCES units_test.cc)
rtcal_add_gtest(core progress SOURCES progress_test.cc)
rtcal_add_gtest(core atomic_file SOURCES atomic_file_test.cc)
