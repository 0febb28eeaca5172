# rtcal_expect_not_needed(<file> <regex>…): fails unless <file> (an executable or shared library)
# has DT_NEEDED entries and none of them matches one of the regexes; prints them otherwise.
# Included by tests/consumer/run_consumer.cmake; in script mode
#   cmake -DFILE=<file> -DUNWANTED=<regex|regex…> -P needed_libraries.cmake
# checks FILE against the regexes of UNWANTED (joined by |).
function(rtcal_expect_not_needed file)
  find_program(READELF readelf REQUIRED)
  execute_process(COMMAND ${READELF} -d ${file} RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "readelf -d ${file} failed (${status}): ${err}")
  endif()
  string(REGEX MATCHALL "\\[lib[^]]*\\]" needed "${out}")
  if(NOT needed)
    message(FATAL_ERROR "no DT_NEEDED entries in ${file}:\n${out}")
  endif()
  foreach(unwanted ${ARGN})
    if(needed MATCHES "${unwanted}")
      message(FATAL_ERROR "${file} needs '${unwanted}': ${needed}")
    endif()
  endforeach()
  message(STATUS "${file} needs: ${needed}")
endfunction()

if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  string(REPLACE "|" ";" unwanted "${UNWANTED}")
  rtcal_expect_not_needed("${FILE}" ${unwanted})
endif()
