# Registers "consumer/find_package": installs this build of rtcal into a private prefix, then
# configures, builds and runs tests/consumer/project against it with find_package(rtcal CONFIG).
# This is how range-instrumentation software links rtcal.
set(work_dir "${CMAKE_CURRENT_BINARY_DIR}/work")
add_test(NAME consumer/find_package
  COMMAND ${CMAKE_COMMAND}
    -DRTCAL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${work_dir}
    -DEXPECTED_VERSION=${PROJECT_VERSION}
    -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer/find_package PROPERTIES LABELS consumer TIMEOUT 600)
