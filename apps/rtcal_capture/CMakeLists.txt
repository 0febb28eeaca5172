# The command-line logic is a library so that tests can drive it against emulated boards.
add_library(rtcal_capture_cli STATIC capture_cli.cc)
target_include_directories(rtcal_capture_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtcal_capture_cli PUBLIC rtcal_app_common PRIVATE rtcal::rtcal CLI11::CLI11
                                                                        fmt::fmt)
rtcal_target_warnings(rtcal_capture_cli)

add_executable(rtcal_capture main.cc)
target_link_libraries(rtcal_capture PRIVATE rtcal_capture_cli rtcal_app_common rtcal::rtcal
                                            CLI11::CLI11 fmt::fmt)
rtcal_target_warnings(rtcal_capture)
set_target_properties(rtcal_capture PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
