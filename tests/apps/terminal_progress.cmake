# Progress on a terminal is one updating line per stage; in a file, lines. Runs the bundled project
# under script(1) (a pseudo-terminal; util-linux, in every Debian) and with stderr to a file.
#   -DBA=<rtcal_ba> -DSOURCE=<checkout> -DWORK=<scratch directory>
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(run "${BA} ${SOURCE}/calib/ohio40/project.yaml --output ${WORK}/out --force")
execute_process(COMMAND script -qec "${run}" /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE terminal ERROR_VARIABLE terminal)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rtcal_ba on a terminal exited with ${rc}: ${terminal}")
endif()
string(ASCII 13 27 rewrite)
string(APPEND rewrite "[K")  # "\r\033[K": back to column 1, erase the line; starts each rewrite
# Iterations shown as rewrites of one line (counted literally: the bytes are no regex).
string(REPLACE "${rewrite}" "" plain "${terminal}")
string(LENGTH "${terminal}" with)
string(LENGTH "${plain}" without)
string(LENGTH "${rewrite}" size)
math(EXPR count "(${with} - ${without}) / ${size}")
if(count LESS 3 OR NOT plain MATCHES "bundle adjustment 0/100: [^\n]+bundle adjustment 1/100: ")
  message(FATAL_ERROR "on a terminal the iterations did not rewrite one line: ${terminal}")
endif()
if(NOT terminal MATCHES "bundle adjustment [0-9]+/100: cost ½Σ\\(v/σ\\)² [0-9.e+-]+, RMS v/σ")
  message(FATAL_ERROR "the iteration line lacks its figures: ${terminal}")
endif()

execute_process(COMMAND ${BA} ${SOURCE}/calib/ohio40/project.yaml --output ${WORK}/out --force
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE log)
string(FIND "${log}" "${rewrite}" found)
if(NOT rc EQUAL 0 OR NOT found EQUAL -1)
  message(FATAL_ERROR "into a file, progress must be plain lines (exit ${rc}): ${log}")
endif()
if(NOT log MATCHES "bundle adjustment 0/100: .*\n.*bundle adjustment [1-9][0-9]*/100: ")
  message(FATAL_ERROR "into a file, a stage's first and last reports must show: ${log}")
endif()
file(REMOVE_RECURSE ${WORK})
