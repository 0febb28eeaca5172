# rtcal_ba deflection-sim regenerates calib/wing exactly, rtcal_ba deflection writes the report
# and refuses a malformed epoch file.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${SOURCE}/calib/wing.yaml DESTINATION ${WORK})
# The scenario names its camera relative to itself: give the copy the same neighbourhood.
file(COPY ${SOURCE}/calib/cameras DESTINATION ${WORK})
# By default the simulation writes the folder named after the scenario: ${WORK}/wing.
execute_process(COMMAND ${BA} deflection-sim ${WORK}/wing.yaml RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rtcal_ba deflection-sim exited with ${rc}")
endif()
foreach(file epochs.yaml exposures.tsv ref/project.yaml ref/I01.csv ref/control.csv ref/truth.json
        P3/I02.csv T05/I02.csv T05/truth.json)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/wing/${file}
                          ${SOURCE}/calib/wing/${file} RESULT_VARIABLE different)
  if(different)
    message(FATAL_ERROR "calib/wing/${file} differs from what the scenario regenerates")
  endif()
endforeach()
# The simulation again: its folder exists, so it is refused without --force and kept; --force
# replaces it whole; onto the folder holding the scenario it is refused, --force or not.
execute_process(COMMAND ${BA} deflection-sim ${WORK}/wing.yaml
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 3 OR NOT err MATCHES "not empty; use --force" OR NOT EXISTS ${WORK}/wing/epochs.yaml)
  message(FATAL_ERROR "a second deflection-sim over its folder gave exit ${rc}: ${err}")
endif()
file(WRITE ${WORK}/wing/stale.txt "from an earlier run")
execute_process(COMMAND ${BA} deflection-sim ${WORK}/wing.yaml --force
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR EXISTS ${WORK}/wing/stale.txt OR NOT EXISTS ${WORK}/wing/epochs.yaml)
  message(FATAL_ERROR "deflection-sim --force did not replace its folder whole (exit ${rc}): ${err}")
endif()
execute_process(COMMAND ${BA} deflection-sim ${WORK}/wing.yaml --output ${WORK} --force
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 3 OR NOT EXISTS ${WORK}/wing.yaml OR NOT EXISTS ${WORK}/cameras)
  message(FATAL_ERROR "deflection-sim onto the scenario's own folder gave exit ${rc}: ${err}")
endif()
execute_process(COMMAND ${BA} deflection ${WORK}/wing/epochs.yaml --output ${WORK}/report --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rtcal_ba deflection exited with ${rc}: ${out}")
endif()
foreach(file report.md displacements.csv deflection-curve.svg time-series.svg
        displacements-P3.svg)
  if(NOT EXISTS ${WORK}/report/${file})
    message(FATAL_ERROR "rtcal_ba deflection did not write ${file}")
  endif()
endforeach()
file(READ ${WORK}/report/report.md report)
if(NOT report MATCHES "## Plug heights" OR NOT report MATCHES "Simultaneity")
  message(FATAL_ERROR "report.md lacks its plug or simultaneity section")
endif()
# A malformed epoch file: bad input (exit 3), the message naming the field.
file(WRITE ${WORK}/bad.yaml "rtcal_epochs: 1\nname: bad\nreference: ref\nepochs: 3\n")
execute_process(COMMAND ${BA} deflection ${WORK}/bad.yaml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT err MATCHES "field epochs")
  message(FATAL_ERROR "a malformed epoch file gave exit ${rc}: ${err}")
endif()
# The report written again: refused without --force, replaced whole with it.
file(WRITE ${WORK}/report/stale.txt "from an earlier run")
execute_process(COMMAND ${BA} deflection ${WORK}/wing/epochs.yaml --output ${WORK}/report --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 3 OR NOT err MATCHES "not empty; use --force" OR NOT EXISTS ${WORK}/report/stale.txt)
  message(FATAL_ERROR "a second run over the report gave exit ${rc}: ${err}")
endif()
execute_process(COMMAND ${BA} deflection ${WORK}/wing/epochs.yaml --output ${WORK}/report --quiet
                        --force
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR EXISTS ${WORK}/report/stale.txt OR NOT EXISTS ${WORK}/report/report.md)
  message(FATAL_ERROR "--force did not replace the report whole (exit ${rc}): ${err}")
endif()
# Never onto the directory holding the epochs, --force or not: refused before any work, the
# epoch files left as they are.
file(SHA256 ${WORK}/wing/T01/I02.csv before)
execute_process(COMMAND ${BA} deflection ${WORK}/wing/epochs.yaml --output ${WORK}/wing --force
                        --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
file(SHA256 ${WORK}/wing/T01/I02.csv after)
if(NOT rc EQUAL 3 OR NOT err MATCHES "an input of this run" OR NOT before STREQUAL after)
  message(FATAL_ERROR "--force onto the epochs' directory gave exit ${rc}: ${err}")
endif()
