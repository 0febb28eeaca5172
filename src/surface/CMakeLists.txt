target_sources(rtcal PRIVATE analysis.cc paper_quadric.cc paraboloid.cc quadric.cc data_snooping.cc)
target_link_libraries(rtcal PRIVATE Ceres::ceres)
