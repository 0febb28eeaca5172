target_sources(rtcal PRIVATE
  analysis.cc
  data_snooping.cc
  paper_quadric.cc
  paraboloid.cc
  quadric.cc
  quadric_fit.cc
  small_solve.cc)
target_link_libraries(rtcal PRIVATE Ceres::ceres)
