# cmake -DCOMMAND=<arguments joined by |> -DEXPECTED_EXIT=<n> [-DEXPECTED_OUTPUT=<regex>] [-DEXPECTED_ERROR=<regex>]
#       -P expect_exit.cmake
# Runs COMMAND and fails unless it exits with EXPECTED_EXIT and its stdout / stderr match the regexes.
string(REPLACE "|" ";" COMMAND "${COMMAND}")
execute_process(COMMAND ${COMMAND}
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  TIMEOUT 120)
if(NOT exit_code STREQUAL EXPECTED_EXIT)
  message(FATAL_ERROR "'${COMMAND}' exited with '${exit_code}', expected ${EXPECTED_EXIT}\n"
                      "stdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED EXPECTED_OUTPUT AND NOT out MATCHES "${EXPECTED_OUTPUT}")
  message(FATAL_ERROR "stdout of '${COMMAND}' does not match '${EXPECTED_OUTPUT}':\n${out}")
endif()
if(DEFINED EXPECTED_ERROR AND NOT err MATCHES "${EXPECTED_ERROR}")
  message(FATAL_ERROR "stderr of '${COMMAND}' does not match '${EXPECTED_ERROR}':\n${err}")
endif()
