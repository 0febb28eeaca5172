# rtcal_expect_exit(<name> EXIT <code> [STDOUT <regex>] [STDERR <regex>] COMMAND <args…>)
# A ctest "apps/<name>" that runs a command and checks its exit code and output.
function(rtcal_expect_exit name)
  cmake_parse_arguments(ARG "" "EXIT;STDOUT;STDERR" "COMMAND" ${ARGN})
  set(defines -DEXPECTED_EXIT=${ARG_EXIT})
  if(DEFINED ARG_STDOUT)
    list(APPEND defines "-DEXPECTED_OUTPUT=${ARG_STDOUT}")
  endif()
  if(DEFINED ARG_STDERR)
    list(APPEND defines "-DEXPECTED_ERROR=${ARG_STDERR}")
  endif()
  string(JOIN "|" command ${ARG_COMMAND})  # expect_exit.cmake splits it again
  add_test(NAME "apps/${name}"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" ${defines}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake")
  set_tests_properties("apps/${name}" PROPERTIES LABELS apps)
endfunction()

set(ba $<TARGET_FILE:rtcal_ba>)
rtcal_expect_exit(rtcal_ba.version EXIT 0 STDOUT "^rtcal_ba ${PROJECT_VERSION}\n$"
                  COMMAND ${ba} --version)
rtcal_expect_exit(rtcal_ba.help EXIT 0 STDOUT "Usage:.*Exit codes:.*bad input.*internal error"
                  COMMAND ${ba} --help)
rtcal_expect_exit(rtcal_ba.unknown_option EXIT 2 STDERR "--no-such-option"
                  COMMAND ${ba} --no-such-option)
# A missing project file is bad input like any missing file (exit 3); a word that is no path is a
# mistyped subcommand (exit 2); the project run's options before a subcommand are refused.
rtcal_expect_exit(rtcal_ba.missing_project EXIT 3
                  STDERR "input error: cannot open the project file: no such file .*no-such-project\\.yaml"
                  COMMAND ${ba} ${CMAKE_CURRENT_SOURCE_DIR}/data/no-such-project.yaml)
rtcal_expect_exit(rtcal_ba.mistyped_subcommand EXIT 2
                  STDERR "'surfce' is neither a subcommand \\(surface, sim.*\\) nor a project file"
                  COMMAND ${ba} surfce job.yaml)
rtcal_expect_exit(rtcal_ba.output_before_subcommand EXIT 2
                  STDERR "--output: belongs to the project run; give it after 'surface'"
                  COMMAND ${ba} --output elsewhere surface job.yaml)

# The mapping from rtcal::Error kinds to exit codes, for every kind (the CLI tests above reach only
# some of them).
rtcal_add_gtest(apps exit_codes SOURCES run_guarded_test.cc LIBS rtcal_app_common)

set(capture $<TARGET_FILE:rtcal_capture>)
rtcal_expect_exit(rtcal_capture.help EXIT 0
                  STDOUT "Usage: rtcal_capture.*list.*fire.*stereo.*sequence.*Exit codes:"
                  COMMAND ${capture} --help)
rtcal_expect_exit(rtcal_capture.no_subcommand EXIT 0 STDOUT "Usage: rtcal_capture" COMMAND ${capture})
rtcal_expect_exit(rtcal_capture.bad_camera EXIT 2 STDERR "NAME=BOARD:RELAY"
                  COMMAND ${capture} fire --camera left)

# rtcal_ba surface on the bundled 1959 job, into the build tree.
set(ohio ${PROJECT_SOURCE_DIR}/calib/projects/ohio-state-1959/surface.yaml)
rtcal_expect_exit(rtcal_ba.surface_ohio_state EXIT 0
  STDOUT "best-fit focal length +5\\.3[0-9]+ m.*best-fit sigma0 +[0-9.]+ mm \\(RMS normal residual, unit weights\\).*set aside by the fit +[0-9].*refocused \\(best fit\\) +RMS axial.*design, axes B.*hyperboloid.*wrote .*error-map-refocused\\.svg.*wrote .*report\\.html"
  COMMAND ${ba} surface ${ohio} --quiet --force --output ${CMAKE_CURRENT_BINARY_DIR}/ohio-state-1959)
# Without --force the same run refuses the directory it wrote, which is left as it was.
rtcal_expect_exit(rtcal_ba.surface_output_exists EXIT 3 STDERR "output directory exists and is not empty; use --force"
  COMMAND ${ba} surface ${ohio} --quiet --output ${CMAKE_CURRENT_BINARY_DIR}/ohio-state-1959)
set_tests_properties(apps/rtcal_ba.surface_ohio_state PROPERTIES FIXTURES_SETUP surface_output)
set_tests_properties(apps/rtcal_ba.surface_output_exists PROPERTIES FIXTURES_REQUIRED surface_output)
rtcal_expect_exit(rtcal_ba.surface_missing_job EXIT 3 STDERR "input error: cannot open the surface job file: no such file .*no-such-job\\.yaml"
  COMMAND ${ba} surface ${CMAKE_CURRENT_SOURCE_DIR}/data/no-such-job.yaml)
rtcal_expect_exit(rtcal_ba.surface_bad_job EXIT 3
  STDERR "input error: snooping_alfa is not a known field.*unknown_field\\.yaml: line 6"
  COMMAND ${ba} surface ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_field.yaml --quiet)

# rtcal_ba PROJECT: the bundled default, then each kind of bad input on a broken copy of it (one
# message with file, line and field; its exit code; the earlier output directory unchanged).
rtcal_expect_exit(rtcal_ba.project_ohio40 EXIT 0
  STDOUT "relative precision +1 : [0-9,]+ per coordinate, 1 : [0-9,]+ 3-D.*best-fit focal length +5\\.3[0-9]+ m.*against the design +5\\.4864 m: .*differs.*against published +5\\.3950 m ± 0\\.0061 m .*consistent.*best-fit sigma0 +[0-9.]+ mm \\(RMS normal residual, unit weights\\).*feed move \\(design axes\\).*refocused \\(best fit\\).*Ruze at +1\\.42 GHz +gain 0\\.[0-9]+ \\(loss.*aperture efficiency.*Ruze at +10\\.00 GHz +not valid.*warning: surface analysis, best fit: vertex_x and tilt_y are correlated.*wrote [0-9]+ files"
  COMMAND ${ba} ${PROJECT_SOURCE_DIR}/calib/ohio40/project.yaml --quiet --force
          --output ${CMAKE_CURRENT_BINARY_DIR}/ohio40)
foreach(case missing_file malformed_row unknown_camera point_in_one_image no_datum gross_blunder
             mixed_units unknown_fiducial far_control tiny_sigma output_holds_inputs output_exists)
  add_test(NAME "apps/rtcal_ba.project_${case}"
           COMMAND ${CMAKE_COMMAND} -DBA=$<TARGET_FILE:rtcal_ba> -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/project_${case} -DCASE=${case}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/project_case.cmake")
  set_tests_properties("apps/rtcal_ba.project_${case}" PROPERTIES LABELS apps)
endforeach()

# Progress: one updating line on a terminal, plain lines into a file, figures with their units.
add_test(NAME apps/rtcal_ba.terminal_progress
         COMMAND ${CMAKE_COMMAND} -DBA=${ba} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/terminal-progress
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/terminal_progress.cmake)
set_tests_properties(apps/rtcal_ba.terminal_progress PROPERTIES LABELS apps)

# rtcal_ba bal on each shared BAL problem at 2 threads: its printed costs are BalCost of its input
# and of the file it wrote, read back (rtcal_test_bal_cost); the shrunk Ladybug writes the default
# name in the working directory, the others plain and bzip2 files named by --output. Then bad
# input and what the command refuses (bal_case.cmake).
add_executable(rtcal_test_bal_cost bal_cost.cc)
target_link_libraries(rtcal_test_bal_cost PRIVATE rtcal::rtcal)
rtcal_test_target(rtcal_test_bal_cost)
set(bal_data ${RTCAL_SHARED_DATA_DIR}/bal)
function(rtcal_bal_case name case input output)
  add_test(NAME "apps/rtcal_ba.bal_${name}"
           COMMAND ${CMAKE_COMMAND} -DBA=$<TARGET_FILE:rtcal_ba>
                   -DCOST=$<TARGET_FILE:rtcal_test_bal_cost> -DINPUT=${input}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bal_${name} -DCASE=${case}
                   -DOUTPUT=${output} -P "${CMAKE_CURRENT_SOURCE_DIR}/bal_case.cmake")
  set_tests_properties("apps/rtcal_ba.bal_${name}" PROPERTIES LABELS apps)
endfunction()
set(shrunk ${bal_data}/bal-ladybug-problem-49-7776-pre-shrink-1800.txt.bz2)
rtcal_bal_case(shrunk_ladybug solve ${shrunk} "")
rtcal_bal_case(ladybug_49 solve ${bal_data}/problem-49-7776-pre.txt.bz2 adjusted.txt)
rtcal_bal_case(trafalgar_21 solve ${bal_data}/problem-21-11315-pre.txt.bz2 adjusted.txt.bz2)
rtcal_bal_case(trafalgar_39 solve ${bal_data}/problem-39-18060-pre.txt.bz2 adjusted.txt)
foreach(case missing_file corrupt_text corrupt_bzip2 output_is_input iteration_limit keep_at_limit)
  rtcal_bal_case(${case} ${case} ${shrunk} "")
endforeach()
rtcal_expect_exit(rtcal_ba.bal_bad_threads EXIT 2 STDERR "--threads"
                  COMMAND ${ba} bal ${shrunk} --threads -1)

# rtcal_ba without its commands' plug-in (a copy of the executable alone, the build tree's
# libraries found by its RPATH): `bal` still runs, and any other command line is an internal
# error naming where the plug-in was looked for.
set(lonely_ba ${CMAKE_CURRENT_BINARY_DIR}/without_plugin/rtcal_ba)
add_test(NAME apps/rtcal_ba.copy_without_plugin
         COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:rtcal_ba> ${lonely_ba})
set_tests_properties(apps/rtcal_ba.copy_without_plugin PROPERTIES
                     LABELS apps FIXTURES_SETUP ba_without_plugin)
rtcal_expect_exit(rtcal_ba.bal_without_plugin EXIT 3 STDERR "input error:.*no-such-problem\\.txt"
                  COMMAND ${lonely_ba} bal ${CMAKE_CURRENT_SOURCE_DIR}/data/no-such-problem.txt)
rtcal_expect_exit(rtcal_ba.help_without_plugin EXIT 70
                  STDERR "internal error: rtcal_ba cannot open its commands \\(rtcal_ba_commands.*without_plugin/rtcal_ba_commands.*without_plugin/\\.\\./"
                  COMMAND ${lonely_ba} --help)
set_tests_properties(apps/rtcal_ba.bal_without_plugin apps/rtcal_ba.help_without_plugin
                     PROPERTIES FIXTURES_REQUIRED ba_without_plugin)

# What the executable itself links (a BAL run loads nothing more): librtcal_adjust, not librtcal,
# OpenCV, apriltag or libusb.
add_test(NAME apps/rtcal_ba.links_the_adjustment_only
         COMMAND ${CMAKE_COMMAND} -DFILE=$<TARGET_FILE:rtcal_ba>
                 "-DUNWANTED=librtcal\\.so|opencv|apriltag|usb"
                 -P ${PROJECT_SOURCE_DIR}/tests/needed_libraries.cmake)
set_tests_properties(apps/rtcal_ba.links_the_adjustment_only PROPERTIES LABELS apps)

# rtcal_ba camera convert: a bundled camera to OpenCV's YAML and back, Metashape's XML, refusals.
add_test(NAME apps/rtcal_ba.camera_convert
         COMMAND ${CMAKE_COMMAND} -DBA=$<TARGET_FILE:rtcal_ba> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/camera_convert
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/camera_convert.cmake")
set_tests_properties(apps/rtcal_ba.camera_convert PROPERTIES LABELS apps)

# rtcal_ba PROJECT --export colmap, rtcal_ba import colmap and the imported project's run; the
# import's refusals.
add_test(NAME apps/rtcal_ba.colmap_trip
         COMMAND ${CMAKE_COMMAND} -DBA=$<TARGET_FILE:rtcal_ba> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/colmap_trip
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/colmap_trip.cmake")
set_tests_properties(apps/rtcal_ba.colmap_trip PROPERTIES LABELS apps)

# rtcal_ba elevation on a simulated series written as surface jobs (tests/surface/elevation_dish.h).
rtcal_add_gtest(apps elevation_command SOURCES elevation_command_test.cc
  LIBS nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(test_apps_elevation_command PRIVATE "${PROJECT_SOURCE_DIR}/tests/surface")
target_compile_definitions(test_apps_elevation_command PRIVATE RTCAL_BA="$<TARGET_FILE:rtcal_ba>")
add_dependencies(test_apps_elevation_command rtcal_ba)

rtcal_add_gtest(apps calibrate_command SOURCES calibrate_command_test.cc LIBS ${OpenCV_LIBS})
target_compile_definitions(test_apps_calibrate_command PRIVATE RTCAL_BA="$<TARGET_FILE:rtcal_ba>")
add_dependencies(test_apps_calibrate_command rtcal_ba)
