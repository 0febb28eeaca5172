# Benchmarks: built with the release tree, run by hand (never by ctest: speed is not a test).
add_executable(rtcal_surface_bench surface_bench.cc)
target_link_libraries(rtcal_surface_bench PRIVATE rtcal::rtcal benchmark::benchmark)
rtcal_target_warnings(rtcal_surface_bench)

# rtcal's bundle adjustment against plain Ceres on the BAL problems (adjust_bench.cc says how).
add_executable(rtcal_adjust_bench adjust_bench.cc network_covariance_baseline.cc)
target_link_libraries(rtcal_adjust_bench PRIVATE rtcal::rtcal Ceres::ceres)
target_compile_definitions(rtcal_adjust_bench PRIVATE
  RTCAL_SHARED_DATA_DIR="${RTCAL_SHARED_DATA_DIR}")
rtcal_target_warnings(rtcal_adjust_bench)
# The covariance benchmark's network comes from the tests' simulator.
target_sources(rtcal_adjust_bench PRIVATE simulated_covariance_network.cc)
target_link_libraries(rtcal_adjust_bench PRIVATE rtcal_test_network fmt::fmt)

# Tag detection on a 24-megapixel image with 200 tags.
add_executable(rtcal_targets_bench targets_bench.cc)
target_link_libraries(rtcal_targets_bench PRIVATE rtcal::rtcal benchmark::benchmark)
rtcal_target_warnings(rtcal_targets_bench)

# Data snooping: one removal per round, batched, family-wise (snooping_bench.cc says how).
add_executable(rtcal_snooping_bench snooping_bench.cc)
target_link_libraries(rtcal_snooping_bench PRIVATE rtcal::rtcal rtcal_test_network)
rtcal_target_warnings(rtcal_snooping_bench)

# The automatic measurement's matching: 50 images × about 2,000 dots (synthetic detections).
add_executable(rtcal_measure_bench measure_bench.cc)
target_link_libraries(rtcal_measure_bench PRIVATE rtcal::rtcal rtcal_test_dish_scene
                                                  benchmark::benchmark)
rtcal_target_warnings(rtcal_measure_bench)

# Dot detection on a 45-megapixel image of the dish survey (dots_bench.cc says how).
add_executable(rtcal_dots_bench dots_bench.cc)
target_link_libraries(rtcal_dots_bench PRIVATE rtcal::rtcal rtcal_test_dish_survey
                                               benchmark::benchmark)
rtcal_target_warnings(rtcal_dots_bench)

# The statistics of a large sparse network in the dense and the sparse form (the file says how).
add_executable(rtcal_sparse_statistics_bench sparse_statistics_bench.cc)
target_link_libraries(rtcal_sparse_statistics_bench PRIVATE rtcal::rtcal rtcal_test_network)
rtcal_target_warnings(rtcal_sparse_statistics_bench)
