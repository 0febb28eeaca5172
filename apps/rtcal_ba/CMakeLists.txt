add_executable(rtcal_ba main.cc deflection_command.cc project_command.cc range_command.cc
                        shared.cc sim_command.cc study_command.cc surface_command.cc)
target_link_libraries(rtcal_ba PRIVATE rtcal_app_common rtcal::rtcal CLI11::CLI11 fmt::fmt)
rtcal_target_warnings(rtcal_ba)
# Found next to the library after `cmake --install`, and in the build tree before it.
set_target_properties(rtcal_ba PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
