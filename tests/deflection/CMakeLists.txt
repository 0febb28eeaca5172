# deflection: epochs, displacements and their tests, congruence, plugs, series, report, simulation.
rtcal_add_gtest(deflection epoch_set SOURCES epoch_set_test.cc)
rtcal_add_gtest(deflection wing_scenario SOURCES wing_scenario_test.cc)
# The simulated wing of both suites, compiled once.
add_library(rtcal_test_wing STATIC wing_test_util.cc)
target_link_libraries(rtcal_test_wing PUBLIC rtcal::rtcal)
rtcal_test_target(rtcal_test_wing)
rtcal_add_gtest(deflection analysis SOURCES deflection_analysis_test.cc LIBS rtcal_test_wing)
rtcal_add_gtest(deflection monte_carlo SOURCES deflection_monte_carlo_test.cc LIBS rtcal_test_wing)

# The CLI: the bundled example regenerates byte for byte and its report is written.
add_test(NAME deflection/cli_regenerates_and_reports
         COMMAND ${CMAKE_COMMAND} -DBA=$<TARGET_FILE:rtcal_ba> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_report.cmake)
set_tests_properties(deflection/cli_regenerates_and_reports PROPERTIES LABELS deflection)
