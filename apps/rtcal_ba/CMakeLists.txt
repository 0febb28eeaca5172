# rtcal_ba: the executable holds main and the bal command, on librtcal_adjust alone; every other
# command is in the plug-in rtcal_ba_commands, on librtcal, which main opens for any command line
# but `rtcal_ba bal …` (command_line.h): a BAL run loads neither OpenCV nor the rest of librtcal's
# libraries, which were half its start-up.
set(RTCAL_BA_COMMANDS_FILE "rtcal_ba_commands${CMAKE_SHARED_MODULE_SUFFIX}")

add_executable(rtcal_ba main.cc bal_command.cc command_line.cc)
target_link_libraries(rtcal_ba PRIVATE rtcal_app_common rtcal::adjust CLI11::CLI11 fmt::fmt
                                       ${CMAKE_DL_LIBS})
rtcal_target_warnings(rtcal_ba)
# Where the plug-in is: beside the executable in the build tree, in <libdir>/rtcal installed.
target_compile_definitions(rtcal_ba PRIVATE
  RTCAL_BA_COMMANDS_FILE="${RTCAL_BA_COMMANDS_FILE}"
  RTCAL_BA_COMMANDS_INSTALLED="../${CMAKE_INSTALL_LIBDIR}/rtcal/${RTCAL_BA_COMMANDS_FILE}")
# Found next to the library after `cmake --install`, and in the build tree before it.
set_target_properties(rtcal_ba PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_library(rtcal_ba_commands MODULE commands_plugin.cc command_line.cc deflection_command.cc
                                     import_command.cc project_command.cc range_command.cc
                                     shared.cc sim_command.cc study_command.cc surface_command.cc
                                     camera_command.cc elevation_command.cc calibrate_command.cc)
target_link_libraries(rtcal_ba_commands PRIVATE rtcal_app_common rtcal::rtcal CLI11::CLI11
                                                fmt::fmt)
rtcal_target_warnings(rtcal_ba_commands)
# `rtcal_ba study` in a build tree finds the scenarios there (installed: share/rtcal/calib).
target_compile_definitions(rtcal_ba_commands PRIVATE
  RTCAL_CHECKOUT_CALIB_DIR="${PROJECT_SOURCE_DIR}/calib")
set_target_properties(rtcal_ba_commands PROPERTIES
  PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  INSTALL_RPATH "$ORIGIN/..")  # installed in <libdir>/rtcal, librtcal in <libdir>
add_dependencies(rtcal_ba rtcal_ba_commands)
