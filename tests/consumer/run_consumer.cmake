# Script mode: install rtcal from RTCAL_BUILD_DIR into WORK_DIR/prefix, build the consumer project
# against that prefix only, and run it. Any failing step fails the test with its output.
function(run_step description)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${description} failed (${result}):\n${out}\n${err}")
  endif()
  message(STATUS "${description}: ok\n${out}")
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")

run_step("install rtcal" ${CMAKE_COMMAND} --install "${RTCAL_BUILD_DIR}" --prefix "${prefix}")
foreach(installed
    "include/rtcal/core/error.h" "include/rtcal/export.h" "include/rtcal/version_config.h"
    "include/rtcal/camera/collinearity_model.h" "include/rtcal/camera/opencv.h"
    "share/rtcal/calib/cameras/wild-p30.yaml"
    "lib/cmake/rtcal/rtcalConfig.cmake" "lib/cmake/rtcal/rtcalConfigVersion.cmake")
  if(NOT EXISTS "${prefix}/${installed}")
    message(FATAL_ERROR "cmake --install did not install ${installed}")
  endif()
endforeach()

run_step("configure consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}"
  -G "${CMAKE_GENERATOR}"
  "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
  "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"
  "-DEXPECTED_VERSION=${EXPECTED_VERSION}")
run_step("build consumer" ${CMAKE_COMMAND} --build "${consumer_build}")
run_step("run consumer" "${consumer_build}/rtcal_consumer")
run_step("run range example" "${consumer_build}/rtcal_range_example"
         "${prefix}/share/rtcal/calib/range/range.yaml")
