add_subdirectory(common)
add_subdirectory(rtcal_ba)
