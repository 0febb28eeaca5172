add_executable(rtcal_ba main.cc deflection_command.cc import_command.cc project_command.cc range_command.cc
                        shared.cc sim_command.cc study_command.cc surface_command.cc)
target_sources(rtcal_ba PRIVATE bal_command.cc)
target_sources(rtcal_ba PRIVATE camera_command.cc)
target_sources(rtcal_ba PRIVATE elevation_command.cc)
target_sources(rtcal_ba PRIVATE calibrate_command.cc)
target_link_libraries(rtcal_ba PRIVATE rtcal_app_common rtcal::rtcal CLI11::CLI11 fmt::fmt)
rtcal_target_warnings(rtcal_ba)
# `rtcal_ba study` in a build tree finds the scenarios there (installed: share/rtcal/calib).
target_compile_definitions(rtcal_ba PRIVATE RTCAL_CHECKOUT_CALIB_DIR="${PROJECT_SOURCE_DIR}/calib")
# Found next to the library after `cmake --install`, and in the build tree before it.
set_target_properties(rtcal_ba PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
