include(GoogleTest)

# What every test-side target gets: where the reference data and the checkout are, and warnings.
# Test code is compiled at -O1 in the release tree: the tests' time is spent in the library (still
# -O3), and -O3 on a test body costs up to a fifth more compile time for nothing it measures.
function(rtcal_test_target target)
  target_compile_definitions(${target} PRIVATE
    RTCAL_SHARED_DATA_DIR="${RTCAL_SHARED_DATA_DIR}"
    RTCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  rtcal_target_warnings(${target})
endfunction()

# rtcal_add_gtest(<module> <name> SOURCES <files…> [LIBS <targets…>])
# Builds tests/<module>/<name> and registers each TEST as ctest "<module>/<Suite.Test>".
function(rtcal_add_gtest module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target "test_${module}_${name}")
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE rtcal::rtcal GTest::gtest GTest::gmock GTest::gtest_main
                                          ${ARG_LIBS})
  rtcal_test_target(${target})
  target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # edited_copy.h
  gtest_discover_tests(${target}
    TEST_PREFIX "${module}/"
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${module}")
endfunction()

# Simulators shared by several modules' tests (and the adjust benchmark), compiled once:
# rtcal_test_network — a simulated network straight into adjust:: (tests/adjust/simulated_network.h);
# rtcal_test_sim — scenarios through sim:: and the pipeline (tests/sim/sim_test_util.h).
add_library(rtcal_test_network STATIC adjust/simulated_network.cc)
target_link_libraries(rtcal_test_network PUBLIC rtcal::rtcal PRIVATE fmt::fmt)
target_include_directories(rtcal_test_network PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/adjust")
rtcal_test_target(rtcal_test_network)
add_library(rtcal_test_sim STATIC sim/sim_test_util.cc)
target_link_libraries(rtcal_test_sim PUBLIC rtcal::rtcal)
target_include_directories(rtcal_test_sim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/sim")
rtcal_test_target(rtcal_test_sim)

add_subdirectory(core)
add_subdirectory(image_codecs)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(surface)
add_subdirectory(apps)
add_subdirectory(consumer)
add_subdirectory(layering)
add_subdirectory(capture)
add_subdirectory(geo)
add_subdirectory(orient)
add_subdirectory(adjust)
add_subdirectory(range)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(targets)
add_subdirectory(calibrate)
add_subdirectory(measure)
add_subdirectory(study)
if(RTCAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(deflection)
add_subdirectory(fuzz)
