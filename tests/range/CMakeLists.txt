# The range module: unit tests with answers computed by independent code, the Monte Carlo
# consistency suites, and the bundled simulated range through the library and the CLI.
rtcal_add_gtest(range range_session SOURCES range_session_test.cc)
rtcal_add_gtest(range track_monte_carlo SOURCES track_monte_carlo_test.cc)
rtcal_add_gtest(range range_example SOURCES range_example_test.cc)

# The CLI on the bundled example writes its report (stdout lists the files written).
add_test(NAME range/cli.writes_report
         COMMAND ${CMAKE_COMMAND}
                 "-DCOMMAND=$<TARGET_FILE:rtcal_ba>|range|${PROJECT_SOURCE_DIR}/calib/range/range.yaml|--output|${CMAKE_CURRENT_BINARY_DIR}/range-report|--force|--quiet"
                 -DEXPECTED_EXIT=0
                 "-DEXPECTED_OUTPUT=relative precision.*radar: azimuth bias.*wrote .*report.md"
                 -P ${PROJECT_SOURCE_DIR}/tests/apps/expect_exit.cmake)
set_tests_properties(range/cli.writes_report PROPERTIES LABELS range)
