target_sources(rtcal PRIVATE points_file.cc)
