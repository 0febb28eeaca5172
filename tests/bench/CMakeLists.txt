# Benchmarks: built with the release tree, run by hand (never by ctest: speed is not a test).
add_executable(rtcal_surface_bench surface_bench.cc)
target_link_libraries(rtcal_surface_bench PRIVATE rtcal::rtcal benchmark::benchmark)
rtcal_target_warnings(rtcal_surface_bench)
