# cost_functions_test includes the private src/adjust/cost_functions.h and uses Ceres directly.
rtcal_add_gtest(adjust cost_functions SOURCES cost_functions_test.cc LIBS Ceres::ceres)
target_include_directories(test_adjust_cost_functions PRIVATE "${RTCAL_STAGE_DIR}/private/adjust")
rtcal_add_gtest(adjust bundle_adjustment
  SOURCES bundle_adjustment_test.cc LIBS rtcal_test_network fmt::fmt)
# Ceres' numeric-differentiation templates trip GCC 12's -Wmaybe-uninitialized inside Ceres.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_adjust_cost_functions PRIVATE -Wno-maybe-uninitialized)
endif()
rtcal_add_gtest(adjust covariance
  SOURCES covariance_test.cc LIBS rtcal_test_network Ceres::ceres fmt::fmt)
target_include_directories(test_adjust_covariance PRIVATE "${RTCAL_STAGE_DIR}/private/adjust")
rtcal_add_gtest(adjust statistics SOURCES statistics_test.cc LIBS rtcal_test_network fmt::fmt)
rtcal_add_gtest(adjust pipeline SOURCES pipeline_test.cc LIBS rtcal_test_network fmt::fmt)
# dense_cholesky_test includes the private src/adjust/dense_cholesky.h and compiles its source:
# the library does not export it.
rtcal_add_gtest(adjust dense_cholesky
  SOURCES dense_cholesky_test.cc "${PROJECT_SOURCE_DIR}/src/adjust/dense_cholesky.cc"
          "${PROJECT_SOURCE_DIR}/src/adjust/block_kernels.cc")
target_include_directories(test_adjust_dense_cholesky PRIVATE "${RTCAL_STAGE_DIR}/private/adjust")
# block_kernels_test likewise: src/adjust/block_kernels.h is private.
rtcal_add_gtest(adjust block_kernels
  SOURCES block_kernels_test.cc "${PROJECT_SOURCE_DIR}/src/adjust/block_kernels.cc")
target_include_directories(test_adjust_block_kernels PRIVATE "${RTCAL_STAGE_DIR}/private/adjust")
# sparse_statistics_test includes the private src/adjust/reduced_inverse.h and compiles its
# source (the library does not export it) beside the adjustments it compares.
rtcal_add_gtest(adjust sparse_statistics
  SOURCES sparse_statistics_test.cc "${PROJECT_SOURCE_DIR}/src/adjust/reduced_inverse.cc"
          "${PROJECT_SOURCE_DIR}/src/adjust/dense_cholesky.cc"
          "${PROJECT_SOURCE_DIR}/src/adjust/block_kernels.cc"
  LIBS rtcal_test_network fmt::fmt)
target_include_directories(test_adjust_sparse_statistics PRIVATE "${RTCAL_STAGE_DIR}/private/adjust")
