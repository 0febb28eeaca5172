# What every rtcal command-line tool shares: exit codes, the end of a parse (help, version, usage
# error) and the error-to-exit-code guard.
add_library(rtcal_app_common STATIC run_guarded.cc)
target_include_directories(rtcal_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtcal_app_common PUBLIC rtcal::adjust PRIVATE CLI11::CLI11 fmt::fmt)
# Linked into rtcal_ba's plug-in too.
set_target_properties(rtcal_app_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
rtcal_target_warnings(rtcal_app_common)
