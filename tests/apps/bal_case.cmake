# cmake -DBA=<rtcal_ba> -DCOST=<rtcal_test_bal_cost> -DINPUT=<BAL file> -DWORK=<scratch dir>
#       -DCASE=<name> [-DOUTPUT=<file name>] -P bal_case.cmake
# One case of `rtcal_ba bal`, run at 2 threads in WORK (emptied first):
#   solve           INPUT solved into WORK/OUTPUT (no --output when OUTPUT is empty: the default
#                   name in the working directory). Exit 0; the printed initial and final costs
#                   are, to the last digit, BalCost of INPUT and of the file written (read back by
#                   rtcal_test_bal_cost); progress on stderr, no library log.
#   missing_file, corrupt_text, corrupt_bzip2
#                   exit 3 with the reader's message naming the file, and nothing written;
#   output_is_input refused (exit 3) before any work, the input unchanged;
#   iteration_limit a solve stopped by --max-iterations short of convergence: exit 4, nothing
#                   written;
#   keep_at_limit   the same with --keep-at-limit: exit 0, the last point written, the printed
#                   final cost its BalCost.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run_bal)
  execute_process(COMMAND "${BA}" bal --threads 2 ${ARGN}
    WORKING_DIRECTORY "${WORK}"
    RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  set(code "${code}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(expect_exit expected)
  if(NOT code STREQUAL "${expected}")
    message(FATAL_ERROR "${CASE}: exit '${code}', expected ${expected}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
endfunction()

function(expect_stderr regex)
  if(NOT err MATCHES "${regex}")
    message(FATAL_ERROR "${CASE}: stderr does not match '${regex}':\n${err}")
  endif()
endfunction()

# BalCost of `file` as rtcal_test_bal_cost prints it, into `result`.
function(bal_cost file result)
  execute_process(COMMAND "${COST}" "${file}" RESULT_VARIABLE code OUTPUT_VARIABLE cost
                  ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${CASE}: ${file} does not read back (${code}): ${err}")
  endif()
  set(${result} "${cost}" PARENT_SCOPE)
endfunction()

# Fails when WORK holds anything but `kept` (a list of file names): a failed run writes nothing,
# not even a temporary.
function(expect_only_in_work)
  file(GLOB entries RELATIVE "${WORK}" "${WORK}/*")
  list(REMOVE_ITEM entries ${ARGN})
  if(entries)
    message(FATAL_ERROR "${CASE}: the failed run left ${entries} in ${WORK}\nstdout:\n${out}")
  endif()
endfunction()

if(CASE STREQUAL "solve")
  if(OUTPUT STREQUAL "")
    get_filename_component(name "${INPUT}" NAME)
    string(REGEX REPLACE "\\.bz2$" "" name "${name}")
    string(REGEX REPLACE "\\.[^.]*$" "" name "${name}")
    set(written "${name}-adjusted.txt")
    run_bal("${INPUT}")
  else()
    set(written "${OUTPUT}")
    run_bal("${INPUT}" --output "${WORK}/${OUTPUT}")
  endif()
  expect_exit(0)
  if(NOT out MATCHES "initial cost +([^ ]+) px²")
    message(FATAL_ERROR "${CASE}: no initial cost in:\n${out}")
  endif()
  set(printed_initial "${CMAKE_MATCH_1}")
  if(NOT out MATCHES "final cost +([^ ]+) px²")
    message(FATAL_ERROR "${CASE}: no final cost in:\n${out}")
  endif()
  set(printed_final "${CMAKE_MATCH_1}")
  if(NOT out MATCHES "wrote +([^\n]*${written})\n")
    message(FATAL_ERROR "${CASE}: does not say it wrote ${written}:\n${out}")
  endif()
  if(NOT EXISTS "${WORK}/${written}")
    message(FATAL_ERROR "${CASE}: ${WORK}/${written} was not written:\n${out}")
  endif()
  bal_cost("${INPUT}" initial)
  bal_cost("${WORK}/${written}" final)
  if(NOT printed_initial STREQUAL initial OR NOT printed_final STREQUAL final)
    message(FATAL_ERROR "${CASE}: printed costs ${printed_initial} → ${printed_final}, BalCost of "
                        "the input and the output ${initial} → ${final}:\n${out}")
  endif()
  if(NOT final LESS initial)
    message(FATAL_ERROR "${CASE}: the cost did not fall (${initial} → ${final})")
  endif()
  expect_stderr("bundle adjustment [0-9]+/100: cost")
  # No line of a library's log (glog): the library never prints.
  if(err MATCHES "(^|\n)[IWEF][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9] [0-9:.]+ +[0-9]+ [^ ]+:[0-9]+\\]")
    message(FATAL_ERROR "${CASE}: a library printed its log to stderr:\n${err}")
  endif()
  message(STATUS "${out}")
elseif(CASE STREQUAL "missing_file")
  run_bal("${WORK}/no-such-problem.txt.bz2")
  expect_exit(3)
  expect_stderr("input error: cannot open the BAL file: no such file .*no-such-problem\\.txt\\.bz2")
  expect_only_in_work()
elseif(CASE STREQUAL "corrupt_text")
  file(WRITE "${WORK}/corrupt.txt" "2 3 5\n0 0 x 1\n")
  run_bal(corrupt.txt)
  expect_exit(3)
  expect_stderr("'x' is not a finite number.*corrupt\\.txt: line 2, column 5, field observations\\[0\\]\\.x")
  expect_only_in_work(corrupt.txt)
elseif(CASE STREQUAL "corrupt_bzip2")
  # The magic of bzip2, then anything but its data.
  file(WRITE "${WORK}/corrupt.txt.bz2" "BZh91AY&SY not bzip2 data at all")
  run_bal(corrupt.txt.bz2)
  expect_exit(3)
  expect_stderr("input error: bzip2 data is .*corrupt\\.txt\\.bz2")
  expect_only_in_work(corrupt.txt.bz2)
elseif(CASE STREQUAL "output_is_input")
  file(COPY "${INPUT}" DESTINATION "${WORK}")
  get_filename_component(name "${INPUT}" NAME)
  file(SHA256 "${WORK}/${name}" before)
  # By another spelling of the same path, and through a link to it.
  file(CREATE_LINK "${name}" "${WORK}/link.bz2" SYMBOLIC)
  foreach(output "${WORK}/./${name}" "${WORK}/link.bz2")
    run_bal("${WORK}/${name}" --output "${output}")
    expect_exit(3)
    expect_stderr("the output file is the input file; name another with --output")
    if(err MATCHES "bundle adjustment")
      message(FATAL_ERROR "${CASE}: refused only after the solve:\n${err}")
    endif()
  endforeach()
  file(SHA256 "${WORK}/${name}" after)
  if(NOT before STREQUAL after)
    message(FATAL_ERROR "${CASE}: the input changed")
  endif()
  expect_only_in_work("${name}" link.bz2)
elseif(CASE STREQUAL "iteration_limit")
  run_bal("${INPUT}" --max-iterations 1 --output "${WORK}/adjusted.txt")
  expect_exit(4)
  expect_stderr("solve error: the bundle adjustment did not converge")
  expect_only_in_work()
elseif(CASE STREQUAL "keep_at_limit")
  # Ceres' behaviour, for comparing solvers at equal iterations (its bundle_adjuster example's
  # tolerances): the last point reached is written, said to be unconverged, its cost the file's.
  run_bal("${INPUT}" --max-iterations 2 --keep-at-limit --function-tolerance 1e-16
          --gradient-tolerance 1e-16 --parameter-tolerance 1e-8 --output "${WORK}/adjusted.txt")
  expect_exit(0)
  if(NOT out MATCHES "iterations +2\n +termination +Maximum number of iterations reached[^\n]*not converged")
    message(FATAL_ERROR "${CASE}: not two iterations, said to be unconverged:\n${out}")
  endif()
  if(NOT out MATCHES "final cost +([^ ]+) px²")
    message(FATAL_ERROR "${CASE}: no final cost in:\n${out}")
  endif()
  set(printed_final "${CMAKE_MATCH_1}")
  bal_cost("${WORK}/adjusted.txt" final)
  bal_cost("${INPUT}" initial)
  if(NOT printed_final STREQUAL final OR NOT final LESS initial)
    message(FATAL_ERROR "${CASE}: printed final cost ${printed_final}, BalCost of the input and "
                        "the output ${initial} → ${final}")
  endif()
else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
file(REMOVE_RECURSE "${WORK}")
