# A program outside rtcal's tree, linking the installed package the way range software would.
cmake_minimum_required(VERSION 3.25)
project(rtcal_consumer LANGUAGES CXX)

find_package(rtcal 0.1 CONFIG REQUIRED)
if(NOT rtcal_VERSION VERSION_EQUAL EXPECTED_VERSION)
  message(FATAL_ERROR "found rtcal ${rtcal_VERSION} at ${rtcal_DIR}, expected ${EXPECTED_VERSION}")
endif()

add_executable(rtcal_consumer main.cc)
target_link_libraries(rtcal_consumer PRIVATE rtcal::rtcal)
target_compile_definitions(rtcal_consumer PRIVATE EXPECTED_VERSION="${EXPECTED_VERSION}")

# The range example (docs/range.md): multi-station triangulation through the installed API.
find_package(Threads REQUIRED)
add_executable(rtcal_range_example range_example.cc)
target_link_libraries(rtcal_range_example PRIVATE rtcal::rtcal Threads::Threads)
