rtcal_add_gtest(core errors SOURCES error_test.cc)
rtcal_add_gtest(core units SOURCES units_test.cc)
rtcal_add_gtest(core progress SOURCES progress_test.cc)
rtcal_add_gtest(core atomic_file SOURCES atomic_file_test.cc)
rtcal_add_gtest(core output_directory SOURCES output_directory_test.cc)
rtcal_add_gtest(core statistics SOURCES statistics_test.cc)
# The geometry kernel is Eigen-only; its tests use ceres::Jet to show the templates take it.
rtcal_add_gtest(core rigid SOURCES rigid_test.cc LIBS Ceres::ceres)
rtcal_add_gtest(core geometry SOURCES geometry_test.cc LIBS Ceres::ceres)
