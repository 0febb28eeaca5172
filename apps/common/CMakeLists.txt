# What every rtcal command-line tool shares: exit codes and the error-to-exit-code guard.
add_library(rtcal_app_common STATIC run_guarded.cc)
target_include_directories(rtcal_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtcal_app_common PUBLIC rtcal::rtcal PRIVATE fmt::fmt)
rtcal_target_warnings(rtcal_app_common)
