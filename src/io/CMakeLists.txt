target_sources(rtcal PRIVATE points_file.cc surface_job.cc)
target_link_libraries(rtcal PRIVATE yaml-cpp)
