# Script mode: install rtcal from RTCAL_BUILD_DIR into WORK_DIR/prefix, build the consumer project
# against that prefix only, and run it. Any failing step fails the test with its output.
function(run_step description)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${description} failed (${result}):\n${out}\n${err}")
  endif()
  message(STATUS "${description}: ok\n${out}")
  set(out "${out}" PARENT_SCOPE)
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

# The range component: configured, built and run apart, then its link line and the component
# library checked for what range software must not need (libusb, apriltag, OpenCV on the link line;
# libusb, apriltag and OpenCV's image codecs, with GDAL and the rest, anywhere).
set(range_build "${WORK_DIR}/range-build")
run_step("configure range component consumer" ${CMAKE_COMMAND}
  -S "${CONSUMER_SOURCE_DIR}/../range_component" -B "${range_build}"
  -G "${CMAKE_GENERATOR}"
  "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
  "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF")
run_step("build range component consumer" ${CMAKE_COMMAND} --build "${range_build}" --verbose)
set(link_line "${out}")  # run_step leaves the step's output in `out`
string(REGEX MATCH "[^\n]*-o rtcal_range_component[^\n]*" link_command "${link_line}")
if(NOT link_command)
  message(FATAL_ERROR "no link command for rtcal_range_component in the verbose build:\n${link_line}")
endif()
foreach(unwanted opencv usb apriltag "rtcal\\.so")
  if(link_command MATCHES "${unwanted}")
    message(FATAL_ERROR "the range component's consumer links '${unwanted}':\n${link_command}")
  endif()
endforeach()
if(NOT link_command MATCHES "librtcal_range\\.so")
  message(FATAL_ERROR "the range component's consumer does not link librtcal_range:\n${link_command}")
endif()
message(STATUS "range component link line: ${link_command}")
run_step("run range component consumer" "${range_build}/rtcal_range_component"
         "${prefix}/share/rtcal/calib/range/range.yaml")

include("${CMAKE_CURRENT_LIST_DIR}/../needed_libraries.cmake")
file(GLOB range_library "${prefix}/lib*/librtcal_range.so.*.*")
rtcal_expect_not_needed("${range_library}" usb apriltag imgcodecs highgui gdal "rtcal\\.so")

# librtcal_adjust, the base of the other two and all that `rtcal_ba bal` links: no OpenCV at all,
# no libusb, no apriltag.
file(GLOB adjust_library "${prefix}/lib*/librtcal_adjust.so.*.*")
rtcal_expect_not_needed("${adjust_library}" opencv usb apriltag "rtcal\\.so" rtcal_range)
