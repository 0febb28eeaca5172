# Fuzz targets: one per reader, each keeping the rule of fuzz_support.h.
#
# Every tree builds them with replay_main.cc and runs each as the test fuzz/<name>.replay: its
# seeds and every input a fuzzer found (regressions/<name>/) through the reader once. The fuzz
# preset (clang, ASan + UBSan, RTCAL_FUZZ=ON) links them with libFuzzer instead, and the test
# fuzz/<name> replays the same inputs, then fuzzes from the seeds for RTCAL_FUZZ_SECONDS.
# By hand (README "Fuzzing"):
#     tests/fuzz/run_fuzzer.sh build/fuzz/tests/fuzz/fuzz_project \
#         build/fuzz/tests/fuzz/project.seeds -runs=1000000

set(RTCAL_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz/<name> test fuzzes (fuzz preset)")

# rtcal_add_fuzzer(<name> SOURCE <file> [FILE <path under calib/> [ENTRY <path under calib/>]]
#                  SEEDS <globs…> [LIBS <…>])
# FILE: the bundled input the fuzzed bytes replace (a file target); without it the target reads
# memory. ENTRY: the file the reader is given, when not FILE itself: for a fuzzed table one of
# entries/ (copied as calib/fuzz/), the smallest project or range job naming it. SEEDS: globs relative to the checkout; each must match something.
function(rtcal_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;FILE;ENTRY" "SEEDS;LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCE} fuzz_support.cc)
  target_link_libraries(${target} PRIVATE rtcal::rtcal ${ARG_LIBS})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  rtcal_test_target(${target})
  if(ARG_FILE)
    if(NOT ARG_ENTRY)
      set(ARG_ENTRY "${ARG_FILE}")
    endif()
    target_compile_definitions(${target} PRIVATE RTCAL_FUZZ_FILE_PATH="${ARG_FILE}"
                                                 RTCAL_FUZZ_ENTRY_PATH="${ARG_ENTRY}")
  endif()
  if(RTCAL_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cc)
  endif()

  set(inputs)
  foreach(glob ${ARG_SEEDS})
    file(GLOB matched CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${glob}")
    if(NOT matched)
      message(FATAL_ERROR "fuzz target ${name}: seed pattern ${glob} matches no file")
    endif()
    list(APPEND inputs ${matched})
  endforeach()
  set(regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
  if(EXISTS "${regressions}")
    list(APPEND inputs "${regressions}")
  endif()
  list(JOIN inputs "\n" input_lines)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds" "${input_lines}\n")

  if(RTCAL_FUZZ)
    set(test fuzz/${name})
    add_test(NAME ${test}
             COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh" $<TARGET_FILE:${target}>
                     "${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds"
                     -max_total_time=${RTCAL_FUZZ_SECONDS})
  else()
    set(test fuzz/${name}.replay)
    add_test(NAME ${test} COMMAND ${target} ${inputs})
  endif()
  set_tests_properties(${test} PROPERTIES LABELS fuzz)
endfunction()

# The project reader, on project.yaml and on each kind of table a project names.
rtcal_add_fuzzer(project SOURCE project_fuzzer.cc FILE ohio40/project.yaml
  SEEDS calib/ohio40/project.yaml calib/wing/*/project.yaml tests/apps/data/*.yaml)
rtcal_add_fuzzer(project_measurements SOURCE project_fuzzer.cc FILE ohio40/left.csv
  ENTRY fuzz/two-views-project.yaml
  SEEDS calib/ohio40/left.csv calib/ohio40/right.csv calib/wing/T01/I0?.csv)
rtcal_add_fuzzer(project_fiducials SOURCE project_fuzzer.cc FILE ohio40/left-fiducials.csv
  ENTRY fuzz/two-views-project.yaml
  SEEDS calib/ohio40/*-fiducials.csv calib/wing/T01/*-fiducials.csv)
# The control table is read through the bundled project: a smaller one would leave some control
# point in no image, which the project refuses before the table's end.
rtcal_add_fuzzer(project_control SOURCE project_fuzzer.cc FILE ohio40/control.csv
  ENTRY ohio40/project.yaml
  SEEDS calib/ohio40/control.csv calib/wing/T01/control.csv)
rtcal_add_fuzzer(camera SOURCE camera_fuzzer.cc FILE cameras/wild-p30.yaml
  SEEDS calib/cameras/*.yaml)
# Other programs' camera files (rtcal/io/camera_formats.h), read from memory.
rtcal_add_fuzzer(opencv_calibration SOURCE opencv_calibration_fuzzer.cc
  SEEDS tests/fuzz/seeds/opencv_calibration/*)
rtcal_add_fuzzer(metashape_calibration SOURCE metashape_calibration_fuzzer.cc
  SEEDS tests/fuzz/seeds/metashape_calibration/* tests/apps/data/metashape-frame.xml)
rtcal_add_fuzzer(surface_job SOURCE surface_job_fuzzer.cc FILE projects/ohio-state-1959/surface.yaml
  SEEDS calib/projects/*/surface.yaml)
rtcal_add_fuzzer(panel_layout SOURCE panel_layout_fuzzer.cc FILE fuzz/panel-layout.yaml
  SEEDS tests/fuzz/seeds/panel_layout/*)
rtcal_add_fuzzer(elevation_series SOURCE elevation_series_fuzzer.cc FILE elevation-series.yaml
  SEEDS tests/fuzz/seeds/elevation_series/*)
rtcal_add_fuzzer(points SOURCE points_fuzzer.cc
  FILE projects/ohio-state-1959/table2_model_coordinates.tsv
  SEEDS calib/projects/*/*.tsv calib/ohio40/control.csv)
rtcal_add_fuzzer(points_list SOURCE points_list_fuzzer.cc FILE fuzz/points-list.txt
  SEEDS tests/fuzz/seeds/points_list/*)
rtcal_add_fuzzer(colmap SOURCE colmap_fuzzer.cc SEEDS tests/fuzz/seeds/colmap/*)
rtcal_add_fuzzer(scenario SOURCE scenario_fuzzer.cc FILE ohio40.yaml
  SEEDS calib/ohio40.yaml calib/studies/*.yaml tests/sim/data/*.yaml)
rtcal_add_fuzzer(epoch_set SOURCE epoch_set_fuzzer.cc FILE wing/epochs.yaml
  SEEDS calib/wing/epochs.yaml tests/fuzz/seeds/epoch_set/*)
rtcal_add_fuzzer(wing_scenario SOURCE wing_scenario_fuzzer.cc FILE wing.yaml
  SEEDS calib/wing.yaml)
# The range job, on range.yaml and on a theodolite's and a camera's tables.
rtcal_add_fuzzer(range SOURCE range_fuzzer.cc FILE range/range.yaml SEEDS calib/range/range.yaml)
rtcal_add_fuzzer(range_station SOURCE range_fuzzer.cc FILE range/T1.csv
  ENTRY fuzz/range-theodolite.yaml
  SEEDS calib/range/T?.csv calib/range/radar.csv)
rtcal_add_fuzzer(range_camera SOURCE range_fuzzer.cc FILE range/C1.csv
  ENTRY fuzz/range-camera.yaml
  SEEDS calib/range/C?.csv calib/range/C?-control.csv tests/fuzz/seeds/range_camera/*)
rtcal_add_fuzzer(range_scenario SOURCE range_scenario_fuzzer.cc FILE range.yaml
  SEEDS calib/range.yaml)
rtcal_add_fuzzer(target_field SOURCE target_field_fuzzer.cc FILE targets/board-10x7-30mm.yaml
  SEEDS calib/targets/*.yaml tests/fuzz/seeds/target_field/*)
rtcal_add_fuzzer(bal SOURCE bal_fuzzer.cc FILE fuzz/problem.txt SEEDS tests/fuzz/seeds/bal/*)
rtcal_add_fuzzer(exposure_log SOURCE exposure_log_fuzzer.cc FILE range/C1-exposures.tsv
  SEEDS calib/range/*-exposures.tsv calib/wing/exposures.tsv)
rtcal_add_fuzzer(trigger_calibration SOURCE trigger_calibration_fuzzer.cc
  FILE fuzz/trigger-calibration.txt SEEDS tests/fuzz/seeds/trigger_calibration/*)
rtcal_add_fuzzer(relay_protocol SOURCE relay_protocol_fuzzer.cc
  SEEDS tests/fuzz/seeds/relay_protocol/*)
rtcal_add_fuzzer(tag_detector SOURCE tag_detector_fuzzer.cc SEEDS tests/fuzz/seeds/tag_detector/*
  LIBS Eigen3::Eigen)
target_include_directories(fuzz_tag_detector PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../targets")
rtcal_add_fuzzer(dot_detector SOURCE dot_detector_fuzzer.cc SEEDS tests/fuzz/seeds/dot_detector/*
  LIBS Eigen3::Eigen)
# The calibrate command's inputs besides the photographs: board files and rig files.
rtcal_add_fuzzer(calibration_board SOURCE calibration_board_fuzzer.cc
  SEEDS calib/targets/opencv-stereo-board.yaml tests/fuzz/seeds/calibration_board/*)
rtcal_add_fuzzer(rig_file SOURCE rig_file_fuzzer.cc SEEDS tests/fuzz/seeds/rig_file/*)
