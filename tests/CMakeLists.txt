include(GoogleTest)

# rtcal_add_gtest(<module> <name> SOURCES <files…> [LIBS <targets…>])
# Builds tests/<module>/<name> and registers each TEST as ctest "<module>/<Suite.Test>".
function(rtcal_add_gtest module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target "test_${module}_${name}")
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE rtcal::rtcal GTest::gtest GTest::gmock GTest::gtest_main
                                          ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE
    RTCAL_SHARED_DATA_DIR="${RTCAL_SHARED_DATA_DIR}"
    RTCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rtcal_target_warnings(${target})
  gtest_discover_tests(${target}
    TEST_PREFIX "${module}/"
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${module}")
endfunction()

add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(surface)
add_subdirectory(apps)
add_subdirectory(consumer)
add_subdirectory(capture)
add_subdirectory(geo)
add_subdirectory(orient)
add_subdirectory(adjust)
add_subdirectory(range)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(targets)
add_subdirectory(study)
if(RTCAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
