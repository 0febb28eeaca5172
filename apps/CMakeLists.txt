add_subdirectory(common)
add_subdirectory(rtcal_ba)
add_subdirectory(rtcal_capture)
