add_subdirectory(rtcal_ba)
