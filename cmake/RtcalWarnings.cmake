# rtcal_target_warnings(<target>): the strict warning set for rtcal's own code.
# Third-party headers come in as SYSTEM includes through their imported targets, so they stay quiet.
function(rtcal_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(RTCAL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
