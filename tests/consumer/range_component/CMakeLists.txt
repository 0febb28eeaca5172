# Range-instrumentation software that links only the range component: the same example as
# ../project/range_example.cc, against rtcal::range. run_consumer.cmake checks what its link line
# and the component's library need.
cmake_minimum_required(VERSION 3.25)
project(rtcal_range_component LANGUAGES CXX)

find_package(rtcal 0.1 CONFIG REQUIRED COMPONENTS range)
find_package(Threads REQUIRED)
add_executable(rtcal_range_component "${CMAKE_CURRENT_SOURCE_DIR}/../project/range_example.cc")
target_link_libraries(rtcal_range_component PRIVATE rtcal::range Threads::Threads)

# A component that does not exist is refused by find_package.
find_package(rtcal 0.1 CONFIG QUIET COMPONENTS no_such_component)
if(rtcal_FOUND)
  message(FATAL_ERROR "find_package(rtcal COMPONENTS no_such_component) succeeded")
endif()
